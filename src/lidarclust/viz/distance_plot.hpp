#pragma once
/// The study's observation as a chart: points per cluster against the cluster's distance from
/// the sensor (dense near the sensor, sparse far away), one dot per cluster in its colour, with
/// the median of every distance bin joined by a line.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/core/cluster_summary.hpp"

namespace lidarclust::viz {

/// Size and look of the chart.
struct DistancePlotStyle {
  /// Image width, pixels.
  int width_px = 960;
  /// Image height, pixels.
  int height_px = 560;
  /// Points per cluster on a log10 axis (else linear from 0).
  bool log_points = true;
  /// Width of the distance bins of the median line, metres (0: no line).
  float bin_m = 10.0F;
  /// Title above the chart; empty: none.
  std::string title = "points per cluster against distance from the sensor";
  /// Scale of text (cv::FONT_HERSHEY_SIMPLEX).
  double text_scale = 0.45;

  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Where the chart's axes put a value: the plotting area and the ranges it spans.
struct PlotAxes {
  /// The plotting area, pixels.
  cv::Rect area;
  /// Distance at the right edge, metres (the left edge is 0).
  double x_max_m = 1.0;
  /// Points at the bottom edge (1 on a log axis, 0 on a linear one).
  double y_min = 1.0;
  /// Points at the top edge.
  double y_max = 10.0;
  /// Logarithmic y axis.
  bool log_y = true;

  /// The pixel (sub-pixel column, row) of a cluster at `distance_m` with `points` points.
  [[nodiscard]] cv::Point2d ToPixel(double distance_m, double points) const;
};

/// The axes RenderPointsVsDistance uses for these clusters: x from 0 to the farthest distance
/// rounded up to 10 m, y up to the next power of ten (log) or nice step (linear).
[[nodiscard]] PlotAxes PointsVsDistanceAxes(const std::vector<ClusterInfo>& clusters,
                                            const DistancePlotStyle& style);

/// Draws the chart; with no cluster, empty axes.
[[nodiscard]] cv::Mat3b RenderPointsVsDistance(const std::vector<ClusterInfo>& clusters,
                                               const DistancePlotStyle& style = {});

}  // namespace lidarclust::viz
