// `lidarclust fuse` and `lidarclust eval --fusion` end to end on KITTI frame 000008.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "lidarclust/fusion/camera_model.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/camera_yaml.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/io/pred.hpp"
#include "run_cli.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;

using Output = testing::CliOutput;

Output RunCli(const std::string& args) { return testing::RunLidarclust(args); }

fs::path Kitti() { return testing::SharedDataDir() / "kitti_object"; }

std::string Frame8() {
  return (Kitti() / "velodyne" / "000008.bin").string() + " " +
         (Kitti() / "image_2" / "000008.png").string() + " " +
         (Kitti() / "calib" / "000008.txt").string();
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("lidarclust_fuse_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(FuseCli, OracleBoxesGiveSixCarsWithDistancesAndTheThreeFiles) {
  const fs::path out = TempDir("oracle");
  const Output r = RunCli("fuse " + Frame8() + " --oracle " +
                          (Kitti() / "label_2" / "000008.txt").string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("6 detections"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("distance_m"), std::string::npos);
  const auto objects = nlohmann::json::parse(io::ReadWholeFile(out / "objects.json"));
  ASSERT_EQ(objects["objects"].size(), 6U);
  for (const auto& o : objects["objects"]) {
    EXPECT_EQ(o["class"], "Car");
    EXPECT_GT(o["points"].get<int>(), 40);
    EXPECT_GT(o["distance_m"].get<double>(), 3.0);
    EXPECT_LT(o["distance_m"].get<double>(), 40.0);
  }
  const std::size_t points = io::ReadKittiBin(Kitti() / "velodyne" / "000008.bin").cloud.size();
  const Labels pred = io::ReadPred(out / "000008.pred", points);
  std::array<std::size_t, 6> per_object{};
  for (const auto l : pred) {
    ASSERT_GE(l, kGround);
    ASSERT_LT(l, 6);
    if (l >= 0) ++per_object[static_cast<std::size_t>(l)];
  }
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(per_object[k], objects["objects"][k]["points"].get<std::size_t>());
  }
  std::istringstream label(io::ReadWholeFile(out / "000008.txt"));
  std::string line;
  int lines = 0;
  while (std::getline(label, line)) lines += line.rfind("Car ", 0) == 0;
  EXPECT_EQ(lines, 6);
  // The overlay: a picture of the image's size, changed where the objects are drawn.
  const cv::Mat overlay = cv::imread((out / "000008_overlay.png").string(), cv::IMREAD_COLOR);
  const cv::Mat image = cv::imread((Kitti() / "image_2" / "000008.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(overlay.size(), image.size());
  cv::Mat diff;
  cv::absdiff(overlay, image, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 1000);
  fs::remove_all(out);
}

TEST(FuseCli, RealDetectorPrintsTheCarsItFound) {
  const fs::path out = TempDir("yolox");
  const Output r =
      RunCli("fuse " + Frame8() + " --detector " +
             (testing::SharedDataDir() / "models" / "yolox_nano" / "yolox_nano.onnx").string() +
             " --threads 1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(" car "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("detector"), std::string::npos);
  const auto objects = nlohmann::json::parse(io::ReadWholeFile(out / "objects.json"));
  EXPECT_GE(objects["objects"].size(), 6U);
  fs::remove_all(out);
}

TEST(FuseCli, CameraYamlGivesTheSameObjectsAsTheKittiCalib) {
  // The camera of calib/000008.txt written as lidarclust's camera YAML: the same projection, so
  // the same objects and labels; a YAML of another image size is refused.
  const fs::path out_kitti = TempDir("yaml_kitti");
  const fs::path out_yaml = TempDir("yaml_yaml");
  const fs::path yaml = TempDir("yaml_file").string() + ".yaml";
  const std::string oracle = " --oracle " + (Kitti() / "label_2" / "000008.txt").string();
  const auto calib = io::ReadKittiObjectCalib(Kitti() / "calib" / "000008.txt");
  io::WriteCameraYaml(yaml,
                      fusion::CameraToYaml(fusion::CameraFromKittiObject(calib, {1242, 375})));
  const std::string scan_image = (Kitti() / "velodyne" / "000008.bin").string() + " " +
                                 (Kitti() / "image_2" / "000008.png").string() + " ";
  const Output a = RunCli("fuse " + Frame8() + oracle + " --out " + out_kitti.string());
  const Output b =
      RunCli("fuse " + scan_image + yaml.string() + oracle + " --out " + out_yaml.string());
  ASSERT_EQ(a.exit_code, 0) << a.out;
  ASSERT_EQ(b.exit_code, 0) << b.out;
  EXPECT_EQ(io::ReadWholeFile(out_kitti / "000008.pred"),
            io::ReadWholeFile(out_yaml / "000008.pred"));
  EXPECT_EQ(io::ReadWholeFile(out_kitti / "000008.txt"),
            io::ReadWholeFile(out_yaml / "000008.txt"));
  io::WriteCameraYaml(yaml, fusion::CameraToYaml(fusion::CameraFromKittiObject(calib, {640, 480})));
  const fs::path out_bad = TempDir("yaml_bad");
  const Output c =
      RunCli("fuse " + scan_image + yaml.string() + oracle + " --out " + out_bad.string());
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.out.find("image_size 640x480 is not the image's 1242x375"), std::string::npos)
      << c.out;
  EXPECT_FALSE(fs::exists(out_bad));
  fs::remove_all(out_kitti);
  fs::remove_all(out_yaml);
  fs::remove(yaml);
}

TEST(FuseCli, BadInputIsOneLineAndExitOne) {
  const Output none = RunCli("fuse " + Frame8() + " --out " + TempDir("none").string());
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.out.find("exactly one of --detector, --detections, --oracle"), std::string::npos)
      << none.out;
  const Output missing = RunCli("fuse " + Frame8() + " --detections /nonexistent.json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("/nonexistent.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(TempDir("none")));
}

TEST(FuseCli, EvalFusionModePrintsTheSectionFourTable) {
  const Output r = RunCli("eval " + Kitti().string() + " --fusion --oracle --frames 8");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // Frame 000008: six counted cars, all six correct with the seeded K-means.
  EXPECT_NE(r.out.find("oracle   seeded-kmeans  all            6     0       0       6       6"
                       "    1.000"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("euclidean"), std::string::npos);
  EXPECT_NE(r.out.find("kmeans++"), std::string::npos);
}

}  // namespace
}  // namespace lidarclust
