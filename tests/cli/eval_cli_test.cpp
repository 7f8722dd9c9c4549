// `lidarclust eval` end to end through the built executable.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

#include "lidarclust/io/atomic_file.hpp"
#include "run_cli.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;

using CliRun = testing::CliOutput;

CliRun RunCli(const std::string& args) { return testing::RunLidarclustSplit("eval " + args); }

TEST(CliEval, GroundTruthOnKittiObjectPrintsTheCeilingAndWritesJson) {
  const fs::path json = fs::temp_directory_path() / "lidarclust_eval_cli.json";
  fs::remove(json);
  const CliRun r =
      RunCli((testing::SharedDataDir() / "kitti_object").string() +
             " --method ground-truth --frames 0-19 --per-frame --json " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Instances from KITTI 3D boxes"), std::string::npos);
  EXPECT_NE(r.out.find("0.673"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(io::ReadWholeFile(json));
  EXPECT_EQ(j.at("layout"), "kitti-object");
  EXPECT_EQ(j.at("frames").size(), 20U);
  const auto& method = j.at("methods").at(0);
  EXPECT_EQ(method.at("method"), "ground-truth");
  const auto& all = method.at("aggregate").at("instances").at(0);
  EXPECT_EQ(all.at("group"), "all");
  EXPECT_EQ(all.at("f1"), 1.0);
  EXPECT_EQ(all.at("counts").at("tp"), 41);
  EXPECT_NEAR(all.at("mean_best_box_iou").get<double>(), 0.6729, 1e-4);
  EXPECT_TRUE(method.at("aggregate").at("instances").at(3).at("f1").is_null());  // no cyclist
  EXPECT_EQ(method.at("frames").size(), 20U);
  EXPECT_EQ(method.at("frames").at(8).at("frame"), "000008");
  EXPECT_EQ(method.at("frames").at(8).at("instances").size(), 6U);
}

TEST(CliEval, PredFolderOnSemanticKitti) {
  // A .pred folder where every point is ground: recall 1, and no instance found.
  const fs::path dir = fs::temp_directory_path() / "lidarclust_eval_cli_pred";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* frame : {"000000", "000001"}) {
    const auto points = fs::file_size(testing::SharedDataDir() / "semantickitti/00/velodyne" /
                                      (std::string(frame) + ".bin")) /
                        16;
    std::string bytes;
    for (std::uintmax_t i = 0; i < points; ++i) bytes += std::string("\xFE\xFF\xFF\xFF", 4);
    io::WriteTextAtomically(dir / (std::string(frame) + ".pred"), bytes);
  }
  const CliRun r = RunCli((testing::SharedDataDir() / "semantickitti/00").string() +
                          " --pred allground=" + dir.string() + " --frames 0-1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("allground                     2   0.706   1.000"), std::string::npos)
      << r.out;
}

TEST(CliEval, PipelineRowsFromAPresetAndAConfigFileSideBySide) {
  const fs::path config = fs::temp_directory_path() / "lidarclust_eval_euclid.yaml";
  io::WriteTextAtomically(config, "cluster: euclidean\nground: regionwise\n");
  const CliRun r = RunCli((testing::SharedDataDir() / "kitti_object").string() +
                          " --frames 8,10 --method default --config " + config.string() +
                          " --no-indices --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\ndefault                  all "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nlidarclust_eval_euclid   all "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lidarclust_eval_euclid   load"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lidarclust_eval_euclid   total"), std::string::npos) << r.out;
}

TEST(CliEval, ExplainWritesEveryInstanceAndPrintsTheMisses) {
  // The ground truth as a prediction misses nothing; a pipeline that puts every point in one
  // cluster (Euclidean at 1000 m, no ground model) merges every object.
  const fs::path csv = fs::temp_directory_path() / "lidarclust_eval_explain.csv";
  fs::remove(csv);
  const std::string ko = (testing::SharedDataDir() / "kitti_object").string();
  CliRun r = RunCli(ko + " --method ground-truth --frames 0-1 --explain " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Unmatched instances (0;"), std::string::npos) << r.out;
  std::string text = io::ReadWholeFile(csv);
  EXPECT_EQ(text.rfind("method,frame,instance,class,class_name,points,", 0), 0U) << text;
  EXPECT_NE(text.find("ground-truth,000000,0,5,Pedestrian,"), std::string::npos) << text;
  EXPECT_EQ(text.find(",merged,"), std::string::npos) << text;
  r = RunCli(ko + " --method default --set ground=none --set euclidean.tolerance_m=1000 " +
             "--set euclidean.tolerance_growth_per_m=0 --set remnants_enabled=false " +
             "--no-indices --frames 0 --explain " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Unmatched instances (1;"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": merged: cluster 0 holds "), std::string::npos) << r.out;
  text = io::ReadWholeFile(csv);
  EXPECT_NE(text.find("default,000000,0,5,Pedestrian,"), std::string::npos) << text;
  EXPECT_NE(text.find(",merged,"), std::string::npos) << text;
  fs::remove(csv);
}

TEST(CliEval, ErrorsAreOneLineAndNonZero) {
  const std::string ko = (testing::SharedDataDir() / "kitti_object").string();
  for (const std::string& args : {std::string("/nonexistent/dataset --method ground-truth"),
                                  ko + " --method nope", ko + " --method ground-truth --frames 9-2",
                                  ko + " --pred /nonexistent/preds", ko + " --frames 0",
                                  ko + " --method ground-truth --frames 0 --explain "
                                       "/nonexistent/dir/explain.csv",
                                  ko + " --fusion --oracle --frames 0 --explain x.csv"}) {
    const CliRun r = RunCli(args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(r.err.rfind("lidarclust: error: ", 0), 0U) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace lidarclust
