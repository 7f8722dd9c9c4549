#include "lidarclust/viz/overlays.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lidarclust::viz {
namespace {

constexpr Rgb kTextColor = {235, 235, 235};
constexpr Rgb kMutedTextColor = {170, 175, 185};

/// Darkens a rectangle of the image (a translucent panel behind text).
void DarkenPanel(Canvas& canvas, cv::Rect rect) {
  rect &= cv::Rect(0, 0, canvas.image.cols, canvas.image.rows);
  if (rect.empty()) return;
  cv::Mat roi = canvas.image(rect);
  roi.convertTo(roi, -1, 0.35, 0.0);
}

int LineHeight(double text_scale) { return static_cast<int>(std::lround(30.0 * text_scale)) + 6; }

void Swatch(Canvas& canvas, cv::Point top_left, int size, const Rgb& color) {
  cv::rectangle(canvas.image, cv::Rect(top_left, cv::Size(size, size)), ToScalar(color),
                cv::FILLED);
}

/// A vertical colour bar of the mode's map, high values at the top.
void ColorBar(Canvas& canvas, cv::Rect bar, ColorBy mode) {
  for (int y = 0; y < bar.height; ++y) {
    const float t = 1.0F - static_cast<float>(y) / static_cast<float>(std::max(1, bar.height - 1));
    const Rgb c = mode == ColorBy::kHeight ? TurboColor(t) : ViridisColor(t);
    cv::line(canvas.image, {bar.x, bar.y + y}, {bar.x + bar.width - 1, bar.y + y}, ToScalar(c));
  }
}

}  // namespace

cv::Rect DrawTitle(Canvas& canvas, const std::string& title, const std::string& caption,
                   double text_scale) {
  const double title_scale = text_scale * 1.35;
  int y = 12 + static_cast<int>(std::lround(22.0 * title_scale));
  if (!title.empty()) {
    DrawText(canvas, title, {12, y}, title_scale, kTextColor);
    y += LineHeight(text_scale);
  }
  int width = TextSize(title, title_scale).width;
  if (!caption.empty()) {
    DrawText(canvas, caption, {12, y}, text_scale, kMutedTextColor);
    width = std::max(width, TextSize(caption, text_scale).width);
    y += LineHeight(text_scale);
  }
  return title.empty() && caption.empty() ? cv::Rect() : cv::Rect(8, 8, width + 8, y - 8);
}

cv::Rect DrawLegend(Canvas& canvas, const LegendContent& content, double text_scale) {
  const int line = LineHeight(text_scale);
  const int swatch = line - 8;
  std::vector<std::pair<Rgb, std::string>> rows;
  std::string heading;
  bool bar = false;
  std::string bar_hi, bar_lo;
  switch (content.color_by) {
    case ColorBy::kCluster: {
      const std::size_t k = content.clusters ? content.clusters->size() : 0;
      heading = fmt::format("{} clusters (largest first)", k);
      for (std::size_t i = 0; i < std::min(k, content.cluster_rows); ++i) {
        const auto& c = (*content.clusters)[i];
        rows.emplace_back(ClusterColor(c.id), fmt::format("id {:<3} {:>5} pts {:>5.1f} m", c.id,
                                                          c.num_points, c.distance_m));
      }
      if (content.ground) rows.emplace_back(content.ground_color, "ground");
      break;
    }
    case ColorBy::kGround:
      heading = "ground segmentation";
      rows.emplace_back(kGroundColor, "ground");
      rows.emplace_back(kNonGroundColor, "non-ground");
      break;
    case ColorBy::kHeight:
    case ColorBy::kReflectance:
      heading = content.color_by == ColorBy::kHeight ? "height z" : "reflectance";
      bar = true;
      bar_hi = content.color_by == ColorBy::kHeight ? fmt::format("{:.1f} m", content.range.hi)
                                                    : fmt::format("{:.2f}", content.range.hi);
      bar_lo = content.color_by == ColorBy::kHeight ? fmt::format("{:.1f} m", content.range.lo)
                                                    : fmt::format("{:.2f}", content.range.lo);
      if (content.ground) rows.emplace_back(content.ground_color, "ground");
      break;
  }
  int width = TextSize(heading, text_scale).width;
  for (const auto& row : rows) {
    width = std::max(width, swatch + 8 + TextSize(row.second, text_scale).width);
  }
  const int bar_height = bar ? 6 * line : 0;
  if (bar) width = std::max(width, 24 + TextSize(bar_lo, text_scale).width + 16);
  const int height = line * (1 + static_cast<int>(rows.size())) + bar_height + 12;
  const int x0 = canvas.image.cols - width - 24;
  const int y0 = 12;
  const cv::Rect panel(x0 - 10, y0, width + 20, height);
  DarkenPanel(canvas, panel);
  int y = y0 + line;
  DrawText(canvas, heading, {x0, y - 6}, text_scale, kTextColor);
  if (bar) {
    const cv::Rect bar_rect(x0, y, 16, bar_height - 8);
    ColorBar(canvas, bar_rect, content.color_by);
    DrawText(canvas, bar_hi, {x0 + 24, y + line / 2}, text_scale, kTextColor);
    DrawText(canvas, bar_lo, {x0 + 24, y + bar_rect.height}, text_scale, kTextColor);
    y += bar_height;
  }
  for (const auto& [color, text] : rows) {
    Swatch(canvas, {x0, y}, swatch, color);
    DrawText(canvas, text, {x0 + swatch + 8, y + swatch - 2}, text_scale, kTextColor);
    y += line;
  }
  return panel;
}

cv::Rect DrawScaleBar(Canvas& canvas, double px_per_m, const std::string& suffix,
                      double text_scale) {
  if (!(px_per_m > 0.0) || !std::isfinite(px_per_m)) return {};
  const double target_m = canvas.image.cols / 6.0 / px_per_m;
  const double decade = std::pow(10.0, std::floor(std::log10(target_m)));
  double length_m = decade;
  for (const double step : {2.0, 5.0, 10.0}) {
    if (step * decade <= target_m) length_m = step * decade;
  }
  const int length_px = static_cast<int>(std::lround(length_m * px_per_m));
  if (length_px < 2) return {};
  const std::string text = fmt::format("{:g} m{}", length_m, suffix);
  const cv::Size text_size = TextSize(text, text_scale);
  const int x1 = canvas.image.cols - 24;
  const int x0 = x1 - length_px;
  const int y = canvas.image.rows - 20;
  const int panel_w = std::max(length_px, text_size.width) + 20;
  const cv::Rect panel(x1 - panel_w + 10, y - text_size.height - 20, panel_w,
                       text_size.height + 30);
  DarkenPanel(canvas, panel);
  const cv::Scalar white = ToScalar(kTextColor);
  cv::rectangle(canvas.image, cv::Rect(x0, y - 3, length_px, 5), white, cv::FILLED);
  cv::line(canvas.image, {x0, y - 8}, {x0, y + 2}, white, 2);
  cv::line(canvas.image, {x1, y - 8}, {x1, y + 2}, white, 2);
  DrawText(canvas, text, {x1 - text_size.width + 3, y - 17}, text_scale, kTextColor);
  return panel;
}

bool LabelPlacer::TryPlace(const cv::Rect& rect, const cv::Size& image) {
  if (rect.x < 0 || rect.y < 0 || rect.x + rect.width > image.width ||
      rect.y + rect.height > image.height) {
    return false;
  }
  for (const auto& other : placed_) {
    if ((rect & other).area() > 0) return false;
  }
  placed_.push_back(rect);
  return true;
}

}  // namespace lidarclust::viz
