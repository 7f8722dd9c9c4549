// The command line end to end: bad input gives one clear line and a non-zero exit with no
// output files left; the sample run writes every output with the expected content.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/io/pred.hpp"
#include "run_cli.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;

using CommandOutput = testing::CliOutput;

CommandOutput RunCli(const std::string& args) { return testing::RunLidarclust(args); }

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lidarclust_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::size_t CountLines(const std::string& text) {
  std::size_t lines = 0;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

TEST_F(CliTest, HelpShowsExamples) {
  const auto top = RunCli("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("Examples:"), std::string::npos);
  for (const std::string command : {"run", "metrics", "config"}) {
    const auto help = RunCli(command + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.out.find("Examples:"), std::string::npos) << command;
  }
}

TEST_F(CliTest, MissingScanIsOneLineAndNoOutputs) {
  const auto out_dir = dir_ / "out";
  const auto run = RunCli("run " + (dir_ / "missing.bin").string() + " --out " + out_dir.string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(CountLines(run.out), 1U) << run.out;
  EXPECT_NE(run.out.find("missing.bin"), std::string::npos) << run.out;
  EXPECT_FALSE(fs::exists(out_dir) && !fs::is_empty(out_dir));
}

TEST_F(CliTest, OddSizedScanIsOneLineAndNoOutputs) {
  const auto scan = dir_ / "odd.bin";
  io::WriteTextAtomically(scan, std::string(16 * 10 + 3, '\0'));
  const auto out_dir = dir_ / "out";
  const auto r = RunCli("run " + scan.string() + " --out " + out_dir.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(CountLines(r.out), 1U) << r.out;
  EXPECT_NE(r.out.find("not a multiple of 16"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out_dir) && !fs::is_empty(out_dir));
}

TEST_F(CliTest, EmptyScanIsAnError) {
  const auto scan = dir_ / "empty.bin";
  io::WriteTextAtomically(scan, "");
  const auto r = RunCli("run " + scan.string() + " --out " + (dir_ / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(CountLines(r.out), 1U) << r.out;
}

TEST_F(CliTest, MoreClustersThanPointsIsAnError) {
  const auto scan = dir_ / "tiny.bin";
  std::string bytes;
  for (int i = 0; i < 5; ++i) {
    const std::array<float, 4> p = {static_cast<float>(i), 1.0F, 0.0F, 0.0F};
    bytes.append(reinterpret_cast<const char*>(p.data()), sizeof(p));
  }
  io::WriteTextAtomically(scan, bytes);
  const auto out_dir = dir_ / "out";
  const auto r = RunCli("run " + scan.string() + " --preset study --ground none -k 50 --out " +
                        out_dir.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(CountLines(r.out), 1U) << r.out;
  EXPECT_NE(r.out.find("more clusters"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out_dir) && !fs::is_empty(out_dir));
}

TEST_F(CliTest, UnknownConfigKeyNamesIt) {
  const auto r = RunCli("run --set kmeans.no_such_key=3 --out " + (dir_ / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("kmeans.no_such_key"), std::string::npos) << r.out;
}

TEST_F(CliTest, MalformedConfigFileIsAnError) {
  const auto config = dir_ / "bad.yaml";
  io::WriteTextAtomically(config, "kmeans: [1, 2\n");
  const auto r = RunCli("run --config " + config.string() + " --out " + (dir_ / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(CountLines(r.out), 1U) << r.out;
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
}

TEST_F(CliTest, StudyRunOnTheSampleWritesEveryOutput) {
  const auto out_dir = dir_ / "out";
  const auto r = RunCli("run --preset study --out " + out_dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const auto* name : {"000008.pred", "clusters.csv", "clusters.json", "metrics.json",
                           "clusters.ply", "clusters.pcd"}) {
    EXPECT_TRUE(fs::exists(out_dir / name)) << name;
  }
  // The PLY and the PCD hold the same points, labels and colours.
  const io::LoadedCloud ply = io::ReadCloud(out_dir / "clusters.ply");
  const io::LoadedCloud pcd = io::ReadCloud(out_dir / "clusters.pcd");
  ASSERT_EQ(pcd.cloud.size(), ply.cloud.size());
  EXPECT_EQ(pcd.labels, ply.labels);
  EXPECT_EQ(pcd.cloud.points, ply.cloud.points);
  const auto scan = testing::SampleDir() / "kitti/velodyne/000008.bin";
  const std::size_t points = fs::file_size(scan) / 16;
  const Labels labels = io::ReadPred(out_dir / "000008.pred", points);
  const auto metrics = nlohmann::json::parse(io::ReadWholeFile(out_dir / "metrics.json"));
  const int clusters = metrics.at("clusters").get<int>();
  EXPECT_GT(clusters, 100);
  EXPECT_LE(clusters, 200);
  std::size_t ground = 0;
  for (const auto label : labels) {
    ASSERT_GE(label, -2);
    ASSERT_LT(label, clusters);
    ground += label == -2 ? 1 : 0;
  }
  EXPECT_EQ(ground, metrics.at("points").at("ground").get<std::size_t>());
  // The KITTI HDL-64E sits 1.73 m above the road: the plane must be near z = -1.73.
  const auto plane = metrics.at("ground_plane").at("coefficients");
  const double height = -plane[3].get<double>() / plane[2].get<double>();
  EXPECT_NEAR(height, -1.73, 0.15);
  EXPECT_GT(plane[2].get<double>(), 0.97);
  EXPECT_NE(r.out.find("Silhouette"), std::string::npos);
}

TEST_F(CliTest, DefaultRunReportsTheRegionwiseRoadPlane) {
  const auto out_dir = dir_ / "out";
  const auto r = RunCli("run --set indices_enabled=false --out " + out_dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto metrics = nlohmann::json::parse(io::ReadWholeFile(out_dir / "metrics.json"));
  const auto& model = metrics.at("ground_model").at("regionwise");
  EXPECT_GT(model.at("ground_bins").get<int>(), 50);
  EXPECT_LE(model.at("ground_bins").get<int>(), model.at("bins").get<int>());
  EXPECT_NEAR(model.at("sensor_height_m").get<double>(), 1.73, 0.15);
  const auto plane = metrics.at("ground_plane").at("coefficients");
  EXPECT_NEAR(-plane[3].get<double>() / plane[2].get<double>(), -1.73, 0.15);
  EXPECT_GT(plane[2].get<double>(), 0.99);
  EXPECT_EQ(metrics.at("ground_plane").at("source").get<std::string>(), "regionwise road plane");
  EXPECT_NE(r.out.find("road plane"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lidarclust
