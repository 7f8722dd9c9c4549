// --max-memory on run, batch, eval and fuse: a cloud whose estimated peak is above the limit is
// refused before it is loaded (one line, non-zero exit, no output), one below it runs, and the
// estimate is an upper bound of the peak memory the run really had.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_command.hpp"
#include "lidarclust/io/cloud_size.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/pipeline/config.hpp"
#include "lidarclust/pipeline/memory_estimate.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;
using testing::Cli;

fs::path SampleScan() { return testing::SampleDir() / "kitti/velodyne/000008.bin"; }

class MaxMemory : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per process: ctest runs the tests of this fixture in parallel.
    dir_ = fs::temp_directory_path() / ("lidarclust_max_memory_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scans");
    big_ = dir_ / "scans" / "000001.bin";
    WriteDenseScan(big_, 8);
    fs::copy_file(SampleScan(), dir_ / "scans" / "000000.bin");
  }

  /// The sample `copies` times, each shifted by 1 cm: a denser scan of copies x 122,000 points.
  static void WriteDenseScan(const fs::path& path, int copies) {
    const PointCloud sample = io::ReadKittiBin(SampleScan()).cloud;
    PointCloud big;
    for (int copy = 0; copy < copies; ++copy) {
      for (std::size_t i = 0; i < sample.size(); ++i) {
        big.points.push_back(sample.points[i] + Point3f(0.01F * copy, 0.003F * copy, 0.0F));
        big.intensity.push_back(sample.intensity[i]);
      }
    }
    io::WriteKittiBin(path, big);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The estimate for `scan` under the default preset without the indices (--no-indices),
  /// bytes.
  static std::uint64_t Estimate(const fs::path& scan) {
    PipelineConfig config = PresetConfig("default");
    config.indices_enabled = false;
    return EstimatePeakBytes(io::PeekCloudFileSize(scan), PipelineBytesPerPoint(config));
  }

  fs::path dir_;
  fs::path big_;
};

TEST_F(MaxMemory, RunRefusesBeforeLoadingAndRunsWithinTheEstimate) {
  // 9.8 million points: the per-point figures, not the program's base, make the estimate.
  const fs::path huge = dir_ / "huge.bin";
  WriteDenseScan(huge, 80);
  const std::uint64_t estimate = Estimate(huge);
  // The estimate grows with the points: the scan of 8x the points needs several times more.
  EXPECT_GT(estimate - kBaseBytes, 6 * (Estimate(big_) - kBaseBytes));

  const fs::path out = dir_ / "refused";
  const auto refused = Cli({"run", huge.string(), "--out", out.string(), "--no-indices",
                            "--max-memory", std::to_string(estimate - 1)});
  EXPECT_EQ(refused.exit_code, 1) << refused.out;
  EXPECT_EQ(testing::Lines(refused.out), 1U) << refused.out;
  EXPECT_NE(refused.out.find(huge.string() + ": needs about "), std::string::npos) << refused.out;
  EXPECT_NE(refused.out.find("above --max-memory"), std::string::npos) << refused.out;
  EXPECT_FALSE(fs::exists(out));

  const fs::path ran = dir_ / "ran";
  const auto ok = Cli({"run", huge.string(), "--out", ran.string(), "--no-indices", "--quiet",
                       "--max-memory", std::to_string(estimate)});
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(ran / "clusters.csv"));
  // The estimate is an upper bound of what the run used.
  EXPECT_LE(ok.peak_rss_bytes, static_cast<long long>(estimate));
  // The refusal read the header alone: it peaked below the run by more than the file's size.
  EXPECT_LT(refused.peak_rss_bytes,
            ok.peak_rss_bytes - static_cast<long long>(fs::file_size(huge)));
  std::printf("points %llu: estimate %llu bytes, peak %lld bytes\n",
              static_cast<unsigned long long>(io::PeekCloudFileSize(huge).points),
              static_cast<unsigned long long>(estimate), ok.peak_rss_bytes);
}

TEST_F(MaxMemory, SizesWithUnitsAndBadSizes) {
  const fs::path out = dir_ / "units";
  const auto tiny = Cli({"run", big_.string(), "--out", out.string(), "--max-memory", "64M"});
  EXPECT_EQ(tiny.exit_code, 1) << tiny.out;
  EXPECT_NE(tiny.out.find("above --max-memory 64.0 MiB"), std::string::npos) << tiny.out;
  const auto plenty = Cli({"run", SampleScan().string(), "--out", out.string(), "--quiet",
                           "--no-indices", "--max-memory", "64G"});
  EXPECT_EQ(plenty.exit_code, 0) << plenty.out;
  fs::remove_all(out);
  const auto bad = Cli({"run", big_.string(), "--out", out.string(), "--max-memory", "4X"});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.out.find("--max-memory"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(MaxMemory, BatchCountsTheFramesHeldAtOnce) {
  // Two frames on two threads need twice the larger frame's estimate; on one thread, once.
  const std::uint64_t one = Estimate(big_);
  const std::string limit = std::to_string(one + one / 2);
  const fs::path out = dir_ / "batch";
  const auto refused =
      Cli({"batch", (dir_ / "scans").string(), "--out", out.string(), "--no-progress",
           "--no-indices", "--threads", "2", "--max-memory", limit});
  EXPECT_EQ(refused.exit_code, 1) << refused.out;
  EXPECT_NE(refused.out.find("2 frames at once"), std::string::npos) << refused.out;
  EXPECT_FALSE(fs::exists(out));
  const auto ok = Cli({"batch", (dir_ / "scans").string(), "--out", out.string(), "--no-progress",
                       "--no-indices", "--threads", "1", "--max-memory", limit});
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(out / "000001.done"));
}

TEST_F(MaxMemory, EvalAndFuseRefuseTooLargeScans) {
  const fs::path kitti = testing::SharedDataDir() / "kitti_object";
  const fs::path json = dir_ / "eval.json";
  const auto eval = Cli({"eval", kitti.string(), "--frames", "8", "--method", "default", "--json",
                         json.string(), "--max-memory", "50M"});
  EXPECT_EQ(eval.exit_code, 1) << eval.out;
  EXPECT_NE(eval.out.find("000008.bin: needs about"), std::string::npos) << eval.out;
  EXPECT_FALSE(fs::exists(json));
  const auto eval_ok = Cli({"eval", kitti.string(), "--frames", "8", "--method", "default",
                            "--no-indices", "--max-memory", "4G"});
  EXPECT_EQ(eval_ok.exit_code, 0) << eval_ok.out;

  const fs::path out = dir_ / "fuse";
  const auto fuse = Cli(
      {"fuse", (kitti / "velodyne/000008.bin").string(), (kitti / "image_2/000008.png").string(),
       (kitti / "calib/000008.txt").string(), "--oracle", (kitti / "label_2/000008.txt").string(),
       "--out", out.string(), "--max-memory", "50M"});
  EXPECT_EQ(fuse.exit_code, 1) << fuse.out;
  EXPECT_NE(fuse.out.find("needs about"), std::string::npos) << fuse.out;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace lidarclust
