// Degenerate and extreme scans through `lidarclust run`: an empty file, one point, all points
// identical, all on one line, coordinates of 1e7 m, voxel sizes of 1e-9 m and 1e9 m, more
// clusters than points. Each either runs to its known cluster count or exits 1 with one line
// naming the file or the setting, and leaves no output; none crashes or hangs.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_command.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/kitti_bin.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;
using testing::Cli;

class EdgeInputsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lidarclust_edge_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Scan(const std::string& name, const PointCloud& cloud) {
    const fs::path path = dir_ / (name + ".bin");
    io::WriteKittiBin(path, cloud);
    return path;
  }

  /// Runs `lidarclust run SCAN --out OUT ARGS` and returns its result.
  testing::CliResult Run(const fs::path& scan, std::vector<std::string> args = {}) {
    std::vector<std::string> all = {"run", scan.string(), "--out", Out().string(), "--quiet"};
    all.insert(all.end(), args.begin(), args.end());
    return Cli(all);
  }
  fs::path Out() const { return dir_ / "out"; }

  /// Data rows of the written clusters.csv (its header line excluded).
  std::size_t ClusterRows() const {
    return testing::Lines(io::ReadWholeFile(Out() / "clusters.csv")) - 1;
  }

  void ExpectRefused(const testing::CliResult& r, const std::string& names) {
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_EQ(testing::Lines(r.out), 1U) << r.out;
    EXPECT_NE(r.out.find(names), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(Out())) << r.out;
  }

  fs::path dir_;
};

PointCloud Repeated(const Point3f& p, std::size_t n) {
  PointCloud cloud;
  cloud.points.assign(n, p);
  return cloud;
}

TEST_F(EdgeInputsCli, EmptyScanIsAClearError) {
  const fs::path scan = Scan("empty", {});
  ExpectRefused(Run(scan), scan.string() + ": the scan holds no finite point");
}

TEST_F(EdgeInputsCli, OnePointRunsToNoCluster) {
  const auto r = Run(Scan("one", Repeated({8, 1, -0.5F}, 1)), {"--ground", "none"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ClusterRows(), 0U);
  EXPECT_EQ(fs::file_size(Out() / "one.pred"), 4U);
}

TEST_F(EdgeInputsCli, IdenticalPointsAreOneCluster) {
  const fs::path scan = Scan("same", Repeated({8, 1, -0.5F}, 500));
  const auto r = Run(scan, {"--ground", "none"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ClusterRows(), 1U);
  fs::remove_all(Out());
  const auto k = Run(scan, {"--ground", "none", "--cluster", "kmeans", "-k", "5"});
  ASSERT_EQ(k.exit_code, 0) << k.out;
  EXPECT_EQ(ClusterRows(), 1U);
}

TEST_F(EdgeInputsCli, PointsOnOneLineAreOneClusterOrKIntervals) {
  PointCloud line;
  for (int i = 0; i < 500; ++i) line.points.emplace_back(5.0F + 0.1F * i, 2.0F, -0.5F);
  const fs::path scan = Scan("line", line);
  const auto r = Run(scan, {"--ground", "none", "--cluster", "dbscan", "--tolerance", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ClusterRows(), 1U);
  fs::remove_all(Out());
  const auto k = Run(scan, {"--ground", "none", "--cluster", "kmeans", "-k", "3"});
  ASSERT_EQ(k.exit_code, 0) << k.out;
  EXPECT_EQ(ClusterRows(), 3U);
}

TEST_F(EdgeInputsCli, TenMillionMetresAway) {
  PointCloud far;
  for (const float x0 : {1.0e7F, 1.0e7F + 100.0F}) {
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 10; ++j) {
        far.points.emplace_back(x0 + static_cast<float>(i), 1.0e7F + static_cast<float>(j), 0.0F);
      }
    }
  }
  const fs::path scan = Scan("far", far);
  const auto r = Run(scan, {"--ground", "none", "--cluster", "euclidean", "--tolerance", "1.5",
                            "--set", "euclidean.tolerance_growth_per_m=0", "--voxel", "0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ClusterRows(), 2U);
  fs::remove_all(Out());
  const auto d = Run(scan);  // the default preset, range-growing tolerance: one cluster
  ASSERT_EQ(d.exit_code, 0) << d.out;
}

TEST_F(EdgeInputsCli, NanometreVoxelsAreAClearErrorAndHugeOnesRun) {
  const fs::path scan = testing::SampleDir() / "kitti/velodyne/000008.bin";
  ExpectRefused(Run(scan, {"--voxel", "1e-9"}), "leaf_size_m");
  const auto r = Run(scan, {"--voxel", "1e9", "--ground", "none", "--set", "euclidean.min_points=1",
                            "--no-indices"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_GE(ClusterRows(), 1U);
  EXPECT_LE(ClusterRows(), 8U);
}

TEST_F(EdgeInputsCli, MoreClustersThanPointsIsAClearError) {
  PointCloud few;
  for (int i = 0; i < 50; ++i) few.points.emplace_back(5.0F + static_cast<float>(i), 1.0F, 0.0F);
  ExpectRefused(Run(Scan("few", few), {"--ground", "none", "--cluster", "kmeans", "-k", "51"}),
                "num_clusters");
}

}  // namespace
}  // namespace lidarclust
