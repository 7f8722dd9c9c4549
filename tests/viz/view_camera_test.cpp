#include "lidarclust/viz/view_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lidarclust::viz {
namespace {

TEST(LookAtCamera, TargetLandsAtTheImageCentreAndDepthIsTheDistance) {
  const ViewCamera camera =
      LookAtCamera({-10, 0, 0}, {0, 0, 0}, Eigen::Vector3f::UnitZ(), 90.0F, 641, 481);
  const auto p = Project(camera, Point3f(0, 0, 0));
  ASSERT_TRUE(p);
  EXPECT_FLOAT_EQ(p->u_px, 320.0F);
  EXPECT_FLOAT_EQ(p->v_px, 240.0F);
  EXPECT_FLOAT_EQ(p->depth_m, 10.0F);
  // 90 degrees vertical: focal = half the height; +z (up) goes up the image, +y (left) left.
  EXPECT_FLOAT_EQ(camera.focal_px, 240.5F);
  const auto up = Project(camera, Point3f(0, 0, 5));
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->v_px, 240.0F - 240.5F * 0.5F, 1e-3F);
  EXPECT_NEAR(up->u_px, 320.0F, 1e-3F);
  const auto left = Project(camera, Point3f(0, 2, 0));
  ASSERT_TRUE(left);
  EXPECT_NEAR(left->u_px, 320.0F - 240.5F * 0.2F, 1e-3F);
}

TEST(LookAtCamera, PointsBehindOrNearerThanTheNearPlaneDoNotProject) {
  const ViewCamera camera =
      LookAtCamera({0, 0, 0}, {1, 0, 0}, Eigen::Vector3f::UnitZ(), 60.0F, 100, 100);
  EXPECT_FALSE(Project(camera, Point3f(-1, 0, 0)));
  EXPECT_FALSE(Project(camera, Point3f(0.05F, 0, 0)));
  EXPECT_TRUE(Project(camera, Point3f(0.2F, 0, 0)));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(Project(camera, Point3f(nan, 0, 0)));
}

TEST(LookAtCamera, RejectsDegenerateSettings) {
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  EXPECT_THROW((void)LookAtCamera({1, 1, 1}, {1, 1, 1}, up, 60, 10, 10), std::invalid_argument);
  EXPECT_THROW((void)LookAtCamera({0, 0, 5}, {0, 0, 0}, up, 60, 10, 10), std::invalid_argument);
  EXPECT_THROW((void)LookAtCamera({0, 0, 0}, {1, 0, 0}, up, 0, 10, 10), std::invalid_argument);
  EXPECT_THROW((void)LookAtCamera({0, 0, 0}, {1, 0, 0}, up, 180, 10, 10), std::invalid_argument);
  EXPECT_THROW((void)LookAtCamera({0, 0, 0}, {1, 0, 0}, up, 60, 0, 10), std::invalid_argument);
  EXPECT_THROW((void)LookAtCamera({0, 0, 0}, {1, 0, 0}, up, 60, 10, 20000), std::invalid_argument);
}

TEST(BirdsEyeCamera, ForwardIsUpAndLeftIsLeft) {
  const ViewCamera camera = BirdsEyeCamera({0, 0}, 10.0F, 201, 101);
  const auto origin = Project(camera, Point3f(0, 0, 0));
  ASSERT_TRUE(origin);
  EXPECT_FLOAT_EQ(origin->u_px, 100.0F);
  EXPECT_FLOAT_EQ(origin->v_px, 50.0F);
  const auto ahead = Project(camera, Point3f(3, 0, 0));  // 3 m forward: 30 px up
  EXPECT_FLOAT_EQ(ahead->u_px, 100.0F);
  EXPECT_FLOAT_EQ(ahead->v_px, 20.0F);
  const auto left = Project(camera, Point3f(0, 2, 0));  // 2 m left: 20 px left
  EXPECT_FLOAT_EQ(left->u_px, 80.0F);
  EXPECT_FLOAT_EQ(left->v_px, 50.0F);
  // Higher points are nearer the (overhead) camera; points below the camera still project.
  EXPECT_LT(Project(camera, Point3f(0, 0, 1))->depth_m, origin->depth_m);
  EXPECT_TRUE(Project(camera, Point3f(0, 0, 500)));
}

TEST(FitBirdsEye, ShowsTheRectangleWholeWithItsMargin) {
  // 40 m deep (x) and 20 m wide (y) into 220 x 420 pixels with a 10 pixel margin: 10 px/m.
  const ViewCamera camera = FitBirdsEye({0, -10}, {40, 10}, 220, 420, 10);
  EXPECT_FLOAT_EQ(camera.px_per_m, 10.0F);
  const auto far_left = Project(camera, Point3f(40, 10, 0));
  EXPECT_NEAR(far_left->u_px, 10.0F - 0.5F, 1e-3F);
  EXPECT_NEAR(far_left->v_px, 10.0F - 0.5F, 1e-3F);
  EXPECT_THROW((void)FitBirdsEye({0, 0}, {0, 1}, 100, 100, 0), std::invalid_argument);
  EXPECT_THROW((void)FitBirdsEye({0, 0}, {1, 1}, 100, 100, 50), std::invalid_argument);
}

TEST(ViewCamera, ValidateNamesTheField) {
  ViewCamera camera;
  camera.focal_px = -1;
  try {
    camera.Validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("focal_px"), std::string::npos);
  }
}

}  // namespace
}  // namespace lidarclust::viz
