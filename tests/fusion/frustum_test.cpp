// Projection through the KITTI calibration against a hand computation, frustum membership
// against a brute-force test on a real scan, shrinking and bad parameters.
#include "lidarclust/fusion/frustum.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "fusion_test_scene.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

std::filesystem::path KittiDir() { return lidarclust::testing::SharedDataDir() / "kitti_object"; }

TEST(Frustum, KittiProjectionIsP2TimesR0TimesTr) {
  const auto calib = io::ReadKittiObjectCalib(KittiDir() / "calib" / "000008.txt");
  const CameraModel p = CameraFromKittiObject(calib, {1242, 375});
  // By hand, step by step, for a point 10 m ahead and 2 m to the left of the sensor.
  const Eigen::Vector3d velo(10.0, 2.0, -0.5);
  const Eigen::Vector3d cam0 =
      calib.Tr_velo_to_cam.leftCols<3>() * velo + calib.Tr_velo_to_cam.col(3);
  const Eigen::Vector3d rect = calib.R0_rect * cam0;
  const Eigen::Vector3d uvw = calib.P2.leftCols<3>() * rect + calib.P2.col(3);
  const Eigen::Vector3d mine = p.LidarToPixel() * velo.homogeneous();
  EXPECT_NEAR((mine - uvw).norm(), 0.0, 1e-9);
  // The point is left of the image centre, below the horizon, about 10 m deep.
  EXPECT_LT(uvw.x() / uvw.z(), calib.P2(0, 2));
  EXPECT_GT(uvw.y() / uvw.z(), calib.P2(1, 2));
  EXPECT_NEAR(uvw.z(), 10.0, 0.5);
}

TEST(Frustum, MembershipMatchesBruteForceOnARealScan) {
  const auto calib = io::ReadKittiObjectCalib(KittiDir() / "calib" / "000008.txt");
  const PointCloud cloud = io::ReadKittiBin(KittiDir() / "velodyne" / "000008.bin").cloud;
  const CameraModel p = CameraFromKittiObject(calib, {1242, 375});
  const std::vector<Eigen::Vector4f> boxes = {
      {334.85F, 178.94F, 624.50F, 372.04F},
      {597.59F, 176.18F, 720.90F, 261.14F},
      {600.0F, 170.0F, 700.0F, 200.0F}};  // overlaps the second
  FrustumParams params;
  params.shrink_x = 0.1F;
  const Frustums f = ComputeFrustums(cloud, AllIndices(cloud.size()), p, boxes, params);
  std::vector<std::uint32_t> counts(boxes.size(), 0);
  std::size_t j = 0;
  std::size_t in_two = 0;
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d uvw = p.LidarToPixel() * cloud.points[i].cast<double>().homogeneous();
    const double u = uvw.x() / uvw.z(), v = uvw.y() / uvw.z();
    std::vector<std::uint32_t> in;
    for (std::uint32_t b = 0; b < boxes.size(); ++b) {
      const Eigen::Vector4f r = ShrinkBox(boxes[b], 0.1F, 0.0F);
      if (uvw.z() >= 0.5 && u >= -0.5 && u < 1241.5 && v >= -0.5 && v < 374.5 && u >= r[0] - 1e-3 &&
          u <= r[2] + 1e-3 && v >= r[1] - 1e-3 && v <= r[3] + 1e-3) {
        in.push_back(b);
      }
    }
    if (in.empty()) continue;
    // Points within 1e-3 px of an edge may fall either way in float: skip the comparison there.
    ASSERT_LT(j, f.points.size());
    if (f.points[j] != i) continue;
    const std::vector<std::uint32_t> got(f.box_ids.begin() + f.box_offsets[j],
                                         f.box_ids.begin() + f.box_offsets[j + 1]);
    EXPECT_EQ(got, in) << "point " << i;
    EXPECT_NEAR(f.depth_m[j], uvw.z(), 1e-3);
    EXPECT_NEAR(f.pixel[j].x(), u, 1e-2);
    for (const auto b : got) ++counts[b];
    in_two += got.size() > 1;
    ++j;
  }
  EXPECT_EQ(j, f.points.size());
  EXPECT_EQ(std::vector<std::uint32_t>(f.box_points.begin(), f.box_points.end()), counts);
  EXPECT_GT(counts[0], 1000U);  // a near car: thousands of points
  EXPECT_GT(in_two, 0U);
  EXPECT_EQ(f.boxes[0], ShrinkBox(boxes[0], 0.1F, 0.0F));
  EXPECT_TRUE(std::is_sorted(f.points.begin(), f.points.end()));
}

TEST(Frustum, SyntheticCameraShrinkDepthAndEdgeCases) {
  PointCloud cloud;
  cloud.points = {{10, 0, 0},      // u 100, v 50
                  {10, 0.45F, 0},  // u 95.5
                  {0.2F, 0, 0},    // too near
                  {-5, 0, 0},      // behind
                  {10, 20, 0},     // outside the image (u -100)
                  {NAN, 0, 0}};
  const CameraModel cam = testing::ForwardCamera();
  const std::vector<Eigen::Vector4f> box = {{90, 40, 110, 60}};
  const Frustums f = ComputeFrustums(cloud, AllIndices(cloud.size()), cam, box, {});
  EXPECT_EQ(f.points, (Indices{0, 1}));
  EXPECT_NEAR(f.pixel[1].x(), 95.5F, 1e-4F);
  EXPECT_FLOAT_EQ(f.depth_m[0], 10.0F);
  EXPECT_EQ(f.box_offsets, (std::vector<std::uint32_t>{0, 1, 2}));
  FrustumParams shrink;
  shrink.shrink_x = 0.3F;  // keeps u in [96, 104]
  EXPECT_EQ(ComputeFrustums(cloud, AllIndices(cloud.size()), cam, box, shrink).points,
            (Indices{0}));
  EXPECT_EQ(PointsInImage(cloud, AllIndices(cloud.size()), cam, 0.5F), (Indices{0, 1}));
  // No boxes, no points.
  EXPECT_TRUE(ComputeFrustums(cloud, AllIndices(cloud.size()), cam, {}, {}).points.empty());
  const Frustums none = ComputeFrustums(cloud, {}, cam, box, {});
  EXPECT_TRUE(none.points.empty());
  EXPECT_EQ(none.box_points, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(none.box_offsets.size(), 1U);
  FrustumParams bad;
  bad.shrink_y = 0.5F;
  EXPECT_THROW((void)ComputeFrustums(cloud, {}, cam, box, bad), std::invalid_argument);
  bad = {};
  bad.min_depth_m = 0.0F;
  EXPECT_THROW((void)ComputeFrustums(cloud, {}, cam, box, bad), std::invalid_argument);
  EXPECT_THROW((void)ComputeFrustums(cloud, {99}, cam, box, {}), std::invalid_argument);
}

TEST(Frustum, DistortedCameraUsesTheDistortedPixel) {
  // Barrel distortion (k1 = -0.5) pulls a point 10 m ahead and 3 m to the left towards the
  // centre: x' = -0.3, r^2 = 0.09, x'' = -0.3 * (1 - 0.045) = -0.2865, so u = 71.35 instead of
  // the undistorted 70. A box [71, 73] holds it only when the distortion is applied.
  CameraModel cam = testing::ForwardCamera();
  cam.distortion(0) = -0.5;
  PointCloud cloud;
  cloud.points = {{10, 3, 0}};
  const std::vector<Eigen::Vector4f> box = {{71, 40, 73, 60}};
  const Frustums f = ComputeFrustums(cloud, AllIndices(cloud.size()), cam, box, {});
  ASSERT_EQ(f.points, (Indices{0}));
  EXPECT_NEAR(f.pixel[0].x(), 71.35, 1e-3);
  EXPECT_NEAR(f.pixel[0].y(), 50.0, 1e-4);
  cam.distortion.setZero();
  EXPECT_TRUE(ComputeFrustums(cloud, AllIndices(cloud.size()), cam, box, {}).points.empty());
}

}  // namespace
}  // namespace lidarclust::fusion
