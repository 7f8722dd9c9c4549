#pragma once
/// Oriented boxes with a vertical axis: the minimum-area rectangle of the points' 2D convex hull
/// (Freeman & Shapira 1975: it has a side on a hull edge), found by rotating calipers
/// (Toussaint 1983), extended over the points' height.

#include <span>
#include <vector>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// A box rotated about the vertical (z) axis of the sensor frame.
struct OrientedBox {
  /// Centre of the box, metres, sensor frame.
  Point3f center_m = Point3f::Zero();
  /// Length (along yaw_rad), width (across it, horizontal) and height (along z), metres;
  /// length >= width.
  Point3f size_m = Point3f::Zero();
  /// Direction of the length side, radians from +x towards +y, in [-pi/2, pi/2) (a box is the
  /// same under a half turn; float rounding aside). For a square footprint the choice between the
  /// two sides is the first minimum found, so yaw is then defined only modulo pi/2.
  float yaw_rad = 0.0F;
};

/// The minimum-area footprint rectangle of the points, from their lowest to their highest z.
/// One point gives a box of size 0; collinear points (in x, y) a box of width 0 along their
/// line. Computed in double about the points' mean. Throws std::invalid_argument for no points
/// or a non-finite point.
[[nodiscard]] OrientedBox FitOrientedBox(const std::vector<Point3f>& points);

namespace detail {

/// FitOrientedBox of non-empty finite points, given their mean (summed in double in point order,
/// divided by the count) and their lowest and highest z: the unchecked core, for callers that
/// checked the points and have these already (SummarizeClusters).
[[nodiscard]] OrientedBox FitOrientedBoxAbout(std::span<const Point3f> points,
                                              const Eigen::Vector3d& mean, double z_min,
                                              double z_max);

/// The convex hull of the points' (x, y) minus mean_xy, in double: counter-clockwise, without
/// collinear or repeated vertices, from the lowest (x, y); one or two vertices when the points
/// are one or collinear. The points must be finite and not empty.
[[nodiscard]] std::vector<Eigen::Vector2d> FootprintHull(std::span<const Point3f> points,
                                                         const Eigen::Vector2d& mean_xy);

}  // namespace detail

}  // namespace lidarclust
