// The region-wise ground model's report (issue 2 leftover): on every full KITTI object scan the
// road plane of the default preset must lie on the road. Known answer from the labels: the
// bottom of every labelled Car / Van / Truck box (its `location`, rectified camera frame) stands
// on the road, so it must lie near the plane; the plane must be level and about KITTI's 1.73 m
// below the sensor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/io/kitti_object.hpp"
#include "lidarclust/pipeline/pipeline.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

TEST(GroundSummary, RoadPlaneOfTheDefaultLiesUnderTheLabelledCarsOnEveryFullKittiScan) {
  const auto root = testing::SharedDataDir() / "kitti_object";
  PipelineConfig config = PresetConfig("default");
  config.indices_enabled = false;
  int boxes_checked = 0;
  for (int frame = 0; frame < 20; ++frame) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", frame);
    const auto loaded = io::ReadKittiBin(root / "velodyne" / (std::string(name) + ".bin"));
    const PipelineResult result = RunPipeline(loaded.cloud, config);
    ASSERT_TRUE(result.regionwise.has_value()) << name;
    const RegionGroundSummary& g = *result.regionwise;
    ASSERT_TRUE(g.road_plane_found) << name;
    EXPECT_GT(g.ground_bins, 50U) << name;
    EXPECT_LE(g.ground_bins, g.fitted_bins) << name;
    EXPECT_LE(g.fitted_bins, g.bins) << name;
    EXPECT_GE(g.road_plane_bins, 10U) << name;
    const Eigen::Vector4f plane = g.road_plane;
    EXPECT_NEAR(plane.head<3>().norm(), 1.0F, 1e-5F) << name;
    EXPECT_GT(plane.z(), std::cos(3.0F * static_cast<float>(M_PI) / 180.0F)) << name;
    EXPECT_NEAR(plane.w(), 1.73F, 0.15F) << name;  // the sensor's height above the road

    const auto calib = io::ReadKittiObjectCalib(root / "calib" / (std::string(name) + ".txt"));
    const Eigen::Matrix4d T_velo_cam = calib.T_cam_velo().inverse();
    for (const auto& object :
         io::ReadKittiLabels(root / "label_2" / (std::string(name) + ".txt"))) {
      if (object.type != "Car" && object.type != "Van" && object.type != "Truck") continue;
      const Eigen::Vector4d bottom_cam(object.location.x(), object.location.y(),
                                       object.location.z(), 1.0);
      const Eigen::Vector4d bottom = T_velo_cam * bottom_cam;
      if (bottom.head<2>().norm() > RegionGroundSummary::kRoadPlaneRangeM) continue;
      const double height = plane.head<3>().cast<double>().dot(bottom.head<3>()) + plane.w();
      EXPECT_NEAR(height, 0.0, 0.25)
          << name << " " << object.type << " at " << bottom.head<3>().transpose();
      ++boxes_checked;
    }
  }
  EXPECT_GT(boxes_checked, 10);
}

TEST(GroundSummary, OnlyTheRegionwiseModelReportsOne) {
  PointCloud cloud;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      cloud.points.emplace_back(3.0F + 0.25F * static_cast<float>(i),
                                -5.0F + 0.25F * static_cast<float>(j), -1.73F);
    }
  }
  PipelineConfig config = PresetConfig("default");
  config.indices_enabled = false;
  const PipelineResult regionwise = RunPipeline(cloud, config);
  ASSERT_TRUE(regionwise.regionwise.has_value());
  ASSERT_TRUE(regionwise.regionwise->road_plane_found);
  EXPECT_NEAR(regionwise.regionwise->road_plane.z(), 1.0F, 1e-4F);
  EXPECT_NEAR(regionwise.regionwise->road_plane.w(), 1.73F, 1e-3F);
  config.ground = GroundMethod::kMsac;
  EXPECT_FALSE(RunPipeline(cloud, config).regionwise.has_value());
}

}  // namespace
}  // namespace lidarclust
