// Pictures of synthetic scenes checked pixel by pixel where the answer is known.
#include "lidarclust/viz/scene_render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lidarclust::viz {
namespace {

/// A style that draws only what a test asks for: no rings, legend, scale bar, title, sensor.
SceneStyle Bare() {
  SceneStyle style;
  style.range_rings = false;
  style.legend = false;
  style.scale_bar = false;
  style.sensor_marker = false;
  style.antialias = false;
  style.background = {0, 0, 0};
  style.splat.max_radius_px = 0.0F;  // one pixel per point
  return style;
}

cv::Vec3b Bgr(const Rgb& c) { return {c[2], c[1], c[0]}; }

ClusterInfo Cluster(std::int32_t id, const Point3f& lo, const Point3f& hi) {
  ClusterInfo c;
  c.id = id;
  c.num_points = 1;
  c.aabb = {lo, hi};
  c.centroid_m = 0.5F * (lo + hi);
  c.distance_m = c.centroid_m.norm();
  c.obb.center_m = c.centroid_m;
  c.obb.size_m = hi - lo;
  return c;
}

cv::Point Pixel(const ViewCamera& camera, const Point3f& p) {
  const auto q = Project(camera, p);
  EXPECT_TRUE(q);
  return {static_cast<int>(std::lround(q->u_px)), static_cast<int>(std::lround(q->v_px))};
}

/// True when the pixel or one of its 8 neighbours has exactly this colour.
bool NearColor(const cv::Mat3b& image, cv::Point p, const cv::Vec3b& color) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Point q(p.x + dx, p.y + dy);
      if (cv::Rect(0, 0, image.cols, image.rows).contains(q) && image(q) == color) return true;
    }
  }
  return false;
}

std::size_t CountNot(const cv::Mat3b& image, const cv::Vec3b& background) {
  std::size_t n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) n += image(y, x) != background ? 1 : 0;
  }
  return n;
}

TEST(RenderScene, ASinglePointLandsOnItsPixelInItsClusterColour) {
  PointCloud cloud;
  cloud.points = {{12.0F, -3.0F, 0.5F}};
  const Labels labels = {0};
  const std::vector<ClusterInfo> clusters = {Cluster(0, cloud.points[0], cloud.points[0])};
  for (const bool perspective : {false, true}) {
    const ViewCamera camera =
        perspective ? LookAtCamera({0, 0, 2}, {10, 0, 0}, Eigen::Vector3f::UnitZ(), 50, 321, 241)
                    : BirdsEyeCamera({10, 0}, 8.0F, 321, 241);
    const cv::Mat3b image = RenderScene(cloud, labels, clusters, camera, Bare());
    const cv::Point p = Pixel(camera, cloud.points[0]);
    ASSERT_TRUE(cv::Rect(0, 0, 321, 241).contains(p));
    EXPECT_EQ(image(p), Bgr(ClusterColor(0))) << "perspective " << perspective;
    EXPECT_EQ(CountNot(image, {0, 0, 0}), 1U);
  }
}

TEST(RenderScene, BirdsEyeKnownPixelsAndHeightColour) {
  // 10 px per metre, centre (0, 0) at pixel (50, 50): (2, 1) lands at column 40, row 30.
  PointCloud cloud;
  cloud.points = {{2.0F, 1.0F, 0.0F}, {-1.0F, -3.0F, 1.0F}};
  SceneStyle style = Bare();
  style.color_by = ColorBy::kHeight;
  style.colors.height_range_m = ValueRange{0.0F, 1.0F};
  const cv::Mat3b image = RenderScene(cloud, {kUnassigned, kUnassigned}, {},
                                      BirdsEyeCamera({0, 0}, 10, 101, 101), style);
  EXPECT_EQ(image(30, 40), Bgr(TurboColor(0.0F)));
  EXPECT_EQ(image(60, 80), Bgr(TurboColor(1.0F)));
  EXPECT_EQ(CountNot(image, {0, 0, 0}), 2U);
}

TEST(RenderScene, TheNearerPointWinsAPixelWhateverTheOrder) {
  // Two points on one line of sight from an overhead camera: the higher is nearer.
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {0, 0, 1}};
  const std::vector<ClusterInfo> clusters = {Cluster(0, {0, 0, 0}, {0, 0, 0}),
                                             Cluster(1, {0, 0, 1}, {0, 0, 1})};
  const ViewCamera camera = BirdsEyeCamera({0, 0}, 10, 21, 21);
  for (const Labels& labels : {Labels{0, 1}, Labels{1, 0}}) {
    const cv::Mat3b image = RenderScene(cloud, labels, clusters, camera, Bare());
    EXPECT_EQ(image(10, 10), Bgr(ClusterColor(labels[1])));
  }
}

TEST(RenderScene, DisksShrinkWithDepth) {
  PointCloud cloud;
  cloud.points = {{5, 2, 0}, {40, -8, 0}};
  SceneStyle style = Bare();
  style.splat.point_size_m = 0.2F;
  style.splat.max_radius_px = 20.0F;
  const ViewCamera camera =
      LookAtCamera({0, 0, 0}, {1, 0, 0}, Eigen::Vector3f::UnitZ(), 60, 401, 301);
  SceneStyle near_style = style;
  near_style.show_ground = false;
  const std::vector<ClusterInfo> one = {Cluster(0, Point3f::Zero(), Point3f::Zero())};
  const cv::Mat3b near_only = RenderScene(cloud, {0, kGround}, one, camera, near_style);
  SceneStyle far_style = style;
  far_style.show_clusters = false;
  const cv::Mat3b far_only = RenderScene(cloud, {0, kGround}, one, camera, far_style);
  // Radius = size/2 * focal / depth: 0.1 * 260.6 / 5 = 5.2 px and 0.1 * 260.6 / 40 = 0.65 px.
  const std::size_t near_pixels = CountNot(near_only, {0, 0, 0});
  const std::size_t far_pixels = CountNot(far_only, {0, 0, 0});
  EXPECT_GE(near_pixels, 69U);  // a disk of radius 5 holds 81 pixels, of 5.5 97
  EXPECT_LE(near_pixels, 97U);
  EXPECT_GE(far_pixels, 1U);
  EXPECT_LE(far_pixels, 5U);
}

TEST(RenderScene, BoxCornersLandWhereTheProjectionSays) {
  const ClusterInfo c = Cluster(0, {8, -1, -1.5F}, {12, 1.5F, 0.2F});
  const ViewCamera camera =
      LookAtCamera({-2, -6, 5}, {10, 0, -0.5F}, Eigen::Vector3f::UnitZ(), 55, 640, 480);
  PointCloud cloud;  // no points: only the wireframes
  SceneStyle style = Bare();
  style.aabb = true;
  const cv::Mat3b aabb = RenderScene(cloud, {}, {c}, camera, style);
  // The line rasteriser may end a line one pixel off its sub-pixel end point.
  for (const auto& corner : BoxCorners(c.aabb)) {
    EXPECT_TRUE(NearColor(aabb, Pixel(camera, corner), cv::Vec3b(200, 200, 200))) << corner;
  }
  // The middle of an edge is on the line; the box's centre is not.
  const auto mid = Pixel(camera, 0.5F * (BoxCorners(c.aabb)[0] + BoxCorners(c.aabb)[1]));
  EXPECT_EQ(aabb(mid), cv::Vec3b(200, 200, 200));
  EXPECT_EQ(aabb(Pixel(camera, c.centroid_m)), cv::Vec3b(0, 0, 0));

  ClusterInfo rotated = c;
  rotated.obb.yaw_rad = 0.6F;
  rotated.obb.size_m = {4.0F, 1.8F, 1.7F};
  style.aabb = false;
  style.obb = true;
  const cv::Mat3b obb = RenderScene(cloud, {}, {rotated}, camera, style);
  const Rgb base = ClusterColor(0);
  const cv::Vec3b lighter((base[2] + 255) / 2, (base[1] + 255) / 2, (base[0] + 255) / 2);
  const auto corners = BoxCorners(rotated.obb);
  for (const auto& corner : corners) EXPECT_TRUE(NearColor(obb, Pixel(camera, corner), lighter));
  // Corner 1 - corner 0 runs along the yaw (length), corner 2 - corner 0 across it (width).
  EXPECT_NEAR((corners[1] - corners[0]).norm(), 4.0F, 1e-4F);
  EXPECT_NEAR(std::atan2(corners[1].y() - corners[0].y(), corners[1].x() - corners[0].x()), 0.6F,
              1e-5F);
  EXPECT_NEAR((corners[2] - corners[0]).norm(), 1.8F, 1e-4F);
  EXPECT_NEAR((corners[4] - corners[0]).z(), 1.7F, 1e-5F);
}

TEST(RenderScene, DistanceLineRunsFromTheSensorToTheCentre) {
  const ClusterInfo c = Cluster(0, {19, 9, 0}, {21, 11, 0});
  const ViewCamera camera = BirdsEyeCamera({10, 5}, 10, 301, 301);
  SceneStyle style = Bare();
  style.distance_lines = true;
  style.distance_labels = 0;
  const cv::Mat3b image = RenderScene(PointCloud{}, {}, {c}, camera, style);
  const Rgb base = ClusterColor(0);
  auto line_color = [&](int i) {
    return static_cast<std::uint8_t>(std::lround(((base[i] + 255) / 2) * 0.8F));
  };
  const cv::Vec3b expected(line_color(2), line_color(1), line_color(0));
  for (const float t : {0.0F, 0.25F, 0.5F, 0.75F, 1.0F}) {
    EXPECT_EQ(image(Pixel(camera, t * c.centroid_m)), expected) << t;
  }
  EXPECT_EQ(image(Pixel(camera, Point3f(20, 0, 0))), cv::Vec3b(0, 0, 0));
}

TEST(RenderScene, SegmentsBehindTheCameraAreClippedNotWrapped) {
  // A line from behind the camera to a point ahead must stay on the ahead side of the image.
  const ViewCamera camera =
      LookAtCamera({0, 0, 0}, {1, 0, 0}, Eigen::Vector3f::UnitZ(), 60, 201, 201);
  Canvas canvas = MakeCanvas(camera, {0, 0, 0});
  DrawSegment(canvas, camera, {-5, 0, -1}, {10, 0, -1}, {{255, 255, 255}, 1, false});
  // Below the horizon only (the segment is 1 m under the eye).
  for (int y = 0; y <= 100; ++y) {
    for (int x = 0; x < 201; ++x) EXPECT_EQ(canvas.image(y, x), cv::Vec3b(0, 0, 0));
  }
  EXPECT_GT(CountNot(canvas.image, {0, 0, 0}), 50U);
  EXPECT_EQ(canvas.image(Pixel(camera, {10, 0, -1})), cv::Vec3b(255, 255, 255));
}

TEST(RenderScene, FocusDimsTheOtherPoints) {
  PointCloud cloud;
  cloud.points = {{1, 0, 0}, {-1, 0, 0}};
  const std::vector<ClusterInfo> clusters = {Cluster(0, {1, 0, 0}, {1, 0, 0}),
                                             Cluster(1, {-1, 0, 0}, {-1, 0, 0})};
  SceneStyle style = Bare();
  style.focus = {0};
  style.dim_factor = 0.5F;
  const ViewCamera camera = BirdsEyeCamera({0, 0}, 10, 41, 41);
  const cv::Mat3b image = RenderScene(cloud, {0, 1}, clusters, camera, style);
  EXPECT_EQ(image(Pixel(camera, cloud.points[0])), Bgr(ClusterColor(0)));
  const Rgb dim = ClusterColor(1);
  EXPECT_EQ(image(Pixel(camera, cloud.points[1])),
            cv::Vec3b(static_cast<std::uint8_t>(std::lround(dim[2] * 0.5F)),
                      static_cast<std::uint8_t>(std::lround(dim[1] * 0.5F)),
                      static_cast<std::uint8_t>(std::lround(dim[0] * 0.5F))));
  style.focus = {2};
  EXPECT_THROW((void)RenderScene(cloud, {0, 1}, clusters, camera, style), std::invalid_argument);
}

TEST(RenderScene, EmptyNanAndBadInputs) {
  const ViewCamera camera = BirdsEyeCamera({0, 0}, 10, 64, 48);
  const cv::Mat3b empty = RenderScene(PointCloud{}, {}, {}, camera, Bare());
  EXPECT_EQ(CountNot(empty, {0, 0, 0}), 0U);
  // Everything on: still deterministic, and furniture only.
  SceneStyle full;
  full.title = "title";
  full.caption = "caption";
  const cv::Mat3b a = RenderScene(PointCloud{}, {}, {}, camera, full);
  const cv::Mat3b b = RenderScene(PointCloud{}, {}, {}, camera, full);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);

  PointCloud nan;
  const float q = std::numeric_limits<float>::quiet_NaN();
  nan.points = {{q, 0, 0}, {0, 0, 0}};
  const cv::Mat3b with_nan = RenderScene(nan, {kUnassigned, kUnassigned}, {}, camera, Bare());
  EXPECT_EQ(CountNot(with_nan, {0, 0, 0}), 1U);

  EXPECT_THROW((void)RenderScene(nan, {0}, {}, camera, Bare()), std::invalid_argument);
  std::vector<ClusterInfo> misnumbered = {Cluster(1, Point3f::Zero(), Point3f::Zero())};
  EXPECT_THROW((void)RenderScene(PointCloud{}, {}, misnumbered, camera, Bare()),
               std::invalid_argument);
  SceneStyle bad = Bare();
  bad.splat.max_radius_px = 100.0F;
  EXPECT_THROW((void)RenderScene(PointCloud{}, {}, {}, camera, bad), std::invalid_argument);
  bad = Bare();
  bad.ring_step_m = 0.0F;
  bad.range_rings = true;
  EXPECT_THROW((void)RenderScene(PointCloud{}, {}, {}, camera, bad), std::invalid_argument);
}

}  // namespace
}  // namespace lidarclust::viz
