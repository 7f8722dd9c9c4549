#include "lidarclust/viz/distance_plot.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "lidarclust/pipeline/palette.hpp"
#include "lidarclust/viz/canvas.hpp"

namespace lidarclust::viz {
namespace {

constexpr Rgb kBackground = {14, 15, 20};
constexpr Rgb kAxisColor = {200, 200, 205};
constexpr Rgb kGridColor = {44, 47, 58};
constexpr Rgb kTextColor = {225, 225, 230};
constexpr Rgb kMedianColor = {255, 255, 255};

/// 1, 2 or 5 times a power of ten, at least `value`.
double NiceCeil(double value) {
  if (!(value > 0.0)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(value)));
  for (const double step : {1.0, 2.0, 5.0, 10.0}) {
    if (step * decade >= value * (1.0 - 1e-9)) return step * decade;
  }
  return 10.0 * decade;
}

cv::Point Rounded(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

}  // namespace

void DistancePlotStyle::Validate() const {
  if (width_px < 200 || width_px > 16384 || height_px < 150 || height_px > 16384) {
    throw std::invalid_argument(
        "DistancePlotStyle.width_px must be in [200, 16384] and height_px in [150, 16384]");
  }
  if (!(bin_m >= 0.0F && std::isfinite(bin_m))) {
    throw std::invalid_argument("DistancePlotStyle.bin_m must be >= 0 and finite");
  }
  if (!(text_scale > 0.0 && text_scale <= 10.0)) {
    throw std::invalid_argument("DistancePlotStyle.text_scale must be in (0, 10]");
  }
}

cv::Point2d PlotAxes::ToPixel(double distance_m, double points) const {
  const double fx = distance_m / x_max_m;
  const double fy = log_y ? (std::log10(std::max(points, 1.0)) - std::log10(y_min)) /
                                (std::log10(y_max) - std::log10(y_min))
                          : (points - y_min) / (y_max - y_min);
  return {area.x + fx * (area.width - 1), area.y + (1.0 - fy) * (area.height - 1)};
}

PlotAxes PointsVsDistanceAxes(const std::vector<ClusterInfo>& clusters,
                              const DistancePlotStyle& style) {
  style.Validate();
  double max_distance = 0.0, max_points = 1.0;
  for (const auto& c : clusters) {
    if (std::isfinite(c.distance_m)) max_distance = std::max(max_distance, double(c.distance_m));
    max_points = std::max(max_points, static_cast<double>(c.num_points));
  }
  PlotAxes axes;
  axes.area = cv::Rect(80, 56, style.width_px - 80 - 28, style.height_px - 56 - 58);
  axes.x_max_m = std::max(10.0, std::ceil(max_distance / 10.0) * 10.0);
  axes.log_y = style.log_points;
  if (axes.log_y) {
    axes.y_min = 1.0;
    axes.y_max = std::pow(10.0, std::max(1.0, std::ceil(std::log10(max_points) - 1e-12)));
  } else {
    axes.y_min = 0.0;
    axes.y_max = NiceCeil(max_points);
  }
  return axes;
}

cv::Mat3b RenderPointsVsDistance(const std::vector<ClusterInfo>& clusters,
                                 const DistancePlotStyle& style) {
  const PlotAxes axes = PointsVsDistanceAxes(clusters, style);
  Canvas canvas =
      MakeCanvas(BirdsEyeCamera({0, 0}, 1.0F, style.width_px, style.height_px), kBackground);
  cv::Mat3b& image = canvas.image;
  const cv::Rect& a = axes.area;
  const double s = style.text_scale;
  // Grid and tick labels: every 10 m; every decade (log) or fifth of the range (linear).
  for (double x = 0.0; x <= axes.x_max_m + 1e-9; x += 10.0) {
    const cv::Point p = Rounded(axes.ToPixel(x, axes.y_min));
    cv::line(image, {p.x, a.y}, {p.x, a.y + a.height - 1}, ToScalar(kGridColor));
    const std::string text = fmt::format("{:g}", x);
    DrawText(canvas, text, {p.x - TextSize(text, s).width / 2 + 3, a.y + a.height + 22}, s,
             kTextColor);
  }
  std::vector<double> y_ticks;
  if (axes.log_y) {
    for (double y = axes.y_min; y <= axes.y_max * (1 + 1e-9); y *= 10.0) y_ticks.push_back(y);
  } else {
    for (int k = 0; k <= 5; ++k) y_ticks.push_back(axes.y_min + k * (axes.y_max - axes.y_min) / 5);
  }
  for (const double y : y_ticks) {
    const cv::Point p = Rounded(axes.ToPixel(0.0, y));
    cv::line(image, {a.x, p.y}, {a.x + a.width - 1, p.y}, ToScalar(kGridColor));
    const std::string text = fmt::format("{:g}", y);
    DrawText(canvas, text, {a.x - TextSize(text, s).width - 4, p.y + 5}, s, kTextColor);
  }
  cv::rectangle(image, a, ToScalar(kAxisColor), 1);
  DrawText(canvas, "distance from the sensor (m)", {a.x + a.width / 2 - 110, a.y + a.height + 48},
           s, kTextColor);
  DrawText(canvas, axes.log_y ? "points per cluster (log)" : "points per cluster", {8, a.y - 12}, s,
           kTextColor);
  if (!style.title.empty()) DrawText(canvas, style.title, {8, 26}, s * 1.35, kTextColor);

  // One dot per cluster, largest first so small clusters stay visible on top.
  for (const auto& c : clusters) {
    if (!std::isfinite(c.distance_m)) continue;
    const cv::Point p = Rounded(axes.ToPixel(c.distance_m, static_cast<double>(c.num_points)));
    cv::circle(image, p, 4, ToScalar(ClusterColor(c.id)), cv::FILLED, cv::LINE_AA);
  }
  // The median points per cluster of each distance bin, joined.
  if (style.bin_m > 0.0F && !clusters.empty()) {
    std::map<long, std::vector<double>> bins;
    for (const auto& c : clusters) {
      if (!std::isfinite(c.distance_m)) continue;
      bins[static_cast<long>(std::floor(c.distance_m / style.bin_m))].push_back(
          static_cast<double>(c.num_points));
    }
    std::vector<cv::Point> line;
    for (auto& [bin, counts] : bins) {
      std::sort(counts.begin(), counts.end());
      const std::size_t n = counts.size();
      const double median = n % 2 ? counts[n / 2] : 0.5 * (counts[n / 2 - 1] + counts[n / 2]);
      line.push_back(Rounded(axes.ToPixel((bin + 0.5) * style.bin_m, median)));
    }
    cv::polylines(image, line, false, ToScalar(kMedianColor), 2, cv::LINE_AA);
    for (const auto& p : line) cv::circle(image, p, 3, ToScalar(kMedianColor), cv::FILLED);
    const std::string legend = fmt::format("white: median per {:g} m bin", style.bin_m);
    DrawText(canvas, legend, {a.x + a.width - TextSize(legend, s).width - 6, a.y + 20}, s,
             kTextColor);
  }
  return image;
}

}  // namespace lidarclust::viz
