// The outputs of `lidarclust fuse`: the KITTI label line checked against the devkit's box
// convention (eval::BoxContains), objects.json, and the files written.
#include "lidarclust/fusion/fusion_outputs.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <Eigen/Geometry>

#include <fstream>
#include <numbers>

#include "lidarclust/eval/kitti_boxes.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/pred.hpp"
#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

FusedObject Object(float yaw) {
  FusedObject o;
  o.index = 0;
  o.detection = {Eigen::Vector4f(100, 150, 300, 250), 2, "car", 0.8F};
  o.cluster.num_points = 100;
  o.cluster.obb.center_m = {12.0F, 3.0F, -0.9F};
  o.cluster.obb.size_m = {4.0F, 1.8F, 1.5F};
  o.cluster.obb.yaw_rad = yaw;
  o.cluster.centroid_m = o.cluster.obb.center_m;
  o.cluster.distance_m = o.cluster.centroid_m.norm();
  return o;
}

TEST(FusionOutputs, KittiLabelLineDescribesTheOrientedBox) {
  const auto calib = io::ReadKittiObjectCalib(lidarclust::testing::SharedDataDir() /
                                              "kitti_object" / "calib" / "000008.txt");
  const Eigen::Matrix4d T = calib.T_cam_velo();
  for (const float yaw : {0.0F, 0.4F, -1.2F, 1.5F}) {
    const FusedObject o = Object(yaw);
    const auto path = std::filesystem::temp_directory_path() /
                      ("lidarclust_label_" + std::to_string(::getpid()) + ".txt");
    io::WriteTextAtomically(path, KittiLabelLine(o, T));
    const auto parsed = io::ReadKittiLabels(path);
    std::filesystem::remove(path);
    ASSERT_EQ(parsed.size(), 1U);
    const io::KittiObject& k = parsed[0];
    EXPECT_EQ(k.type, "Car");
    EXPECT_NEAR(k.l, 4.0F, 0.01F);
    EXPECT_NEAR(k.w, 1.8F, 0.01F);
    EXPECT_NEAR(k.h, 1.5F, 0.01F);
    EXPECT_EQ(k.box_2d, o.detection.box);
    ASSERT_TRUE(k.score.has_value());
    EXPECT_NEAR(*k.score, 0.8F, 1e-4F);
    // Every corner of the oriented box lies in the label's box (5 cm: the camera is tilted by
    // about 0.6 degrees from the sensor frame, which a box upright in camera y cannot follow,
    // plus rounding), and a point
    // 0.2 m outside its length does not.
    const auto& b = o.cluster.obb;
    const Eigen::Vector3f along(std::cos(yaw), std::sin(yaw), 0.0F);
    const Eigen::Vector3f across(-std::sin(yaw), std::cos(yaw), 0.0F);
    for (const float a : {-0.5F, 0.5F}) {
      for (const float c : {-0.5F, 0.5F}) {
        for (const float h : {-0.5F, 0.5F}) {
          const Eigen::Vector3f p = b.center_m + a * b.size_m.x() * along +
                                    c * b.size_m.y() * across +
                                    Eigen::Vector3f(0, 0, h * b.size_m.z());
          const Eigen::Vector3d p_cam = (T * p.cast<double>().homogeneous()).head<3>();
          EXPECT_TRUE(eval::BoxContains(k, p_cam, 0.05)) << yaw;
        }
      }
    }
    const Eigen::Vector3f out = b.center_m + (0.5F * b.size_m.x() + 0.2F) * along;
    EXPECT_FALSE(eval::BoxContains(k, (T * out.cast<double>().homogeneous()).head<3>(), 0.05));
    EXPECT_GE(k.alpha, -std::numbers::pi_v<float>);
    EXPECT_LE(k.alpha, std::numbers::pi_v<float>);
  }
}

TEST(FusionOutputs, TypesJsonAndFiles) {
  EXPECT_EQ(KittiTypeOfClass("person"), "Pedestrian");
  EXPECT_EQ(KittiTypeOfClass("bus"), "Truck");
  EXPECT_EQ(KittiTypeOfClass("Cyclist"), "Cyclist");
  EXPECT_EQ(KittiTypeOfClass("traffic light"), "Misc");
  FusionResult r;
  r.objects = {Object(0.0F), Object(0.0F)};
  r.objects[1].index = 1;
  r.objects[1].cluster = {};
  r.objects[1].cluster.id = 1;
  r.stages = {{"frustum", 0.25, 0.25, 10}};
  // Three points: ground, object 0, nothing; the file had a fourth, non-finite point.
  r.labels = {kGround, 0, kUnassigned};
  const nlohmann::ordered_json j = ObjectsJson("000042", r);
  EXPECT_EQ(j["frame"], "000042");
  ASSERT_EQ(j["objects"].size(), 2U);
  EXPECT_EQ(j["objects"][0]["class"], "car");
  EXPECT_EQ(j["objects"][0]["points"], 100);
  EXPECT_NEAR(j["objects"][0]["obb"]["size_m"][0].get<double>(), 4.0, 1e-6);
  EXPECT_TRUE(j["objects"][1]["distance_m"].is_null());
  EXPECT_TRUE(j["objects"][1]["obb"].is_null());
  EXPECT_DOUBLE_EQ(j["stages_ms"]["frustum"].get<double>(), 0.25);
  io::LoadedCloud loaded;
  loaded.cloud.points = {{0, 0, -1.7F}, {12, 3, -0.9F}, {50, 0, 0}};
  loaded.dropped_non_finite = 1;
  loaded.file_index = {0, 2, 3};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lidarclust_fuse_out_" + std::to_string(::getpid()));
  const auto written = WriteFusionOutputs(dir, "000042", loaded, r, Eigen::Matrix4d::Identity());
  ASSERT_EQ(written.size(), 3U);
  EXPECT_EQ(io::ReadPred(dir / "000042.pred", 4), (Labels{kGround, kUnassigned, 0, kUnassigned}));
  std::ifstream label(dir / "000042.txt");
  std::string line;
  int lines = 0;
  while (std::getline(label, line)) ++lines;
  EXPECT_EQ(lines, 1);  // the empty object has no 3D box
  EXPECT_TRUE(std::filesystem::exists(dir / "objects.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lidarclust::fusion
