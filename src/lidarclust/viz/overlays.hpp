#pragma once
/// Two-dimensional furniture of a render: title, colour legend, scale bar and a greedy placer
/// that keeps labels from overlapping.

#include <string>
#include <vector>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/viz/canvas.hpp"
#include "lidarclust/viz/point_colors.hpp"

namespace lidarclust::viz {

/// Writes the title (and a smaller caption line under it) at the top left; returns the area used.
cv::Rect DrawTitle(Canvas& canvas, const std::string& title, const std::string& caption,
                   double text_scale);

/// What the legend explains.
struct LegendContent {
  /// The colour mode of the points.
  ColorBy color_by = ColorBy::kCluster;
  /// The value range of a colour-mapped mode (metres for height).
  ValueRange range;
  /// The clusters (the first few are listed with their colour in kCluster mode).
  const std::vector<ClusterInfo>* clusters = nullptr;
  /// Rows listing clusters in kCluster mode.
  std::size_t cluster_rows = 8;
  /// Ground points are shown (adds a swatch).
  bool ground = false;
  /// The colour ground points are drawn in.
  Rgb ground_color = {150, 150, 150};
};

/// Draws the legend in a translucent panel at the top right; returns the panel.
cv::Rect DrawLegend(Canvas& canvas, const LegendContent& content, double text_scale);

/// Draws a scale bar at the bottom right, `px_per_m` pixels per metre, labelled with its length
/// (1, 2 or 5 times a power of ten metres, about a sixth of the image wide) and `suffix`;
/// returns its panel (empty when nothing was drawn).
cv::Rect DrawScaleBar(Canvas& canvas, double px_per_m, const std::string& suffix,
                      double text_scale);

/// Accepts label rectangles that do not overlap the ones accepted before.
class LabelPlacer {
 public:
  /// True (and remembered) when `rect` lies inside the image and clear of earlier labels.
  bool TryPlace(const cv::Rect& rect, const cv::Size& image);
  /// Keeps later labels out of `rect` (a legend, a title).
  void Reserve(const cv::Rect& rect) { placed_.push_back(rect); }

 private:
  std::vector<cv::Rect> placed_;
};

}  // namespace lidarclust::viz
