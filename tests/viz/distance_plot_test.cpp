#include "lidarclust/viz/distance_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lidarclust/pipeline/palette.hpp"

namespace lidarclust::viz {
namespace {

ClusterInfo At(std::int32_t id, float distance_m, std::size_t points) {
  ClusterInfo c;
  c.id = id;
  c.distance_m = distance_m;
  c.num_points = points;
  return c;
}

TEST(PointsVsDistance, AxesRoundUpAndMapValuesToPixels) {
  const std::vector<ClusterInfo> clusters = {At(0, 4.0F, 1500), At(1, 33.0F, 20)};
  const DistancePlotStyle style;
  const PlotAxes axes = PointsVsDistanceAxes(clusters, style);
  EXPECT_DOUBLE_EQ(axes.x_max_m, 40.0);
  EXPECT_DOUBLE_EQ(axes.y_min, 1.0);
  EXPECT_DOUBLE_EQ(axes.y_max, 10000.0);
  const cv::Rect& a = axes.area;
  EXPECT_DOUBLE_EQ(axes.ToPixel(0.0, 1.0).x, a.x);
  EXPECT_DOUBLE_EQ(axes.ToPixel(0.0, 1.0).y, a.y + a.height - 1);
  EXPECT_DOUBLE_EQ(axes.ToPixel(40.0, 10000.0).x, a.x + a.width - 1);
  EXPECT_DOUBLE_EQ(axes.ToPixel(40.0, 10000.0).y, a.y);
  EXPECT_NEAR(axes.ToPixel(20.0, 100.0).y, a.y + 0.5 * (a.height - 1), 1e-9);  // log: midway

  DistancePlotStyle linear = style;
  linear.log_points = false;
  const PlotAxes lin = PointsVsDistanceAxes(clusters, linear);
  EXPECT_DOUBLE_EQ(lin.y_min, 0.0);
  EXPECT_DOUBLE_EQ(lin.y_max, 2000.0);
}

TEST(PointsVsDistance, EachClusterIsADotOfItsColourAtItsPlace) {
  const std::vector<ClusterInfo> clusters = {At(0, 4.0F, 1500), At(1, 27.0F, 90), At(2, 61.0F, 7)};
  DistancePlotStyle style;
  style.bin_m = 0.0F;  // no median line over the dots
  const cv::Mat3b image = RenderPointsVsDistance(clusters, style);
  ASSERT_EQ(image.cols, style.width_px);
  ASSERT_EQ(image.rows, style.height_px);
  const PlotAxes axes = PointsVsDistanceAxes(clusters, style);
  for (const auto& c : clusters) {
    const cv::Point2d p = axes.ToPixel(c.distance_m, static_cast<double>(c.num_points));
    const Rgb rgb = ClusterColor(c.id);
    EXPECT_EQ(image(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x))),
              cv::Vec3b(rgb[2], rgb[1], rgb[0]))
        << "cluster " << c.id;
  }
}

TEST(PointsVsDistance, EmptyAndBadSettings) {
  const cv::Mat3b empty = RenderPointsVsDistance({});
  EXPECT_EQ(empty.cols, 960);
  DistancePlotStyle bad;
  bad.width_px = 10;
  EXPECT_THROW((void)RenderPointsVsDistance({}, bad), std::invalid_argument);
  bad = {};
  bad.bin_m = -1.0F;
  EXPECT_THROW((void)RenderPointsVsDistance({}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace lidarclust::viz
