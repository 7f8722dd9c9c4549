#include "lidarclust/viz/point_colors.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lidarclust::viz {
namespace {

/// The 256 entries of an OpenCV colour map, as RGB (OpenCV works in BGR).
std::array<Rgb, 256> ColormapTable(int colormap) {
  cv::Mat gray(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) gray.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat bgr;
  cv::applyColorMap(gray, bgr, colormap);
  std::array<Rgb, 256> table{};
  for (int i = 0; i < 256; ++i) {
    const auto& c = bgr.at<cv::Vec3b>(0, i);
    table[static_cast<std::size_t>(i)] = {c[2], c[1], c[0]};
  }
  return table;
}

const std::array<Rgb, 256>& TurboTable() {
  static const std::array<Rgb, 256> table = ColormapTable(cv::COLORMAP_TURBO);
  return table;
}

const std::array<Rgb, 256>& ViridisTable() {
  static const std::array<Rgb, 256> table = ColormapTable(cv::COLORMAP_VIRIDIS);
  return table;
}

std::size_t TableIndex(float t) {
  if (!(t > 0.0F)) return 0;  // also NaN
  if (t >= 1.0F) return 255;
  return static_cast<std::size_t>(std::lround(t * 255.0F));
}

float Normalized(float value, const ValueRange& range) {
  const float width = range.hi - range.lo;
  return width > 0.0F ? (value - range.lo) / width : 0.5F;
}

}  // namespace

ValueRange PercentileRange(const std::vector<float>& values, float lo_percent, float hi_percent) {
  if (!(lo_percent >= 0.0F && lo_percent <= hi_percent && hi_percent <= 100.0F)) {
    throw std::invalid_argument("PercentileRange: need 0 <= lo_percent <= hi_percent <= 100");
  }
  std::vector<float> finite;
  finite.reserve(values.size());
  for (const float v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return {0.0F, 1.0F};
  auto rank = [&](float percent) {
    const double last = static_cast<double>(finite.size() - 1);
    return static_cast<std::size_t>(std::lround(percent / 100.0 * last));
  };
  const std::size_t lo_rank = rank(lo_percent);
  const std::size_t hi_rank = rank(hi_percent);
  std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(lo_rank),
                   finite.end());
  const float lo = finite[lo_rank];
  std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(hi_rank),
                   finite.end());
  const float hi = finite[hi_rank];
  if (!(hi > lo)) return {lo - 0.5F, lo + 0.5F};
  return {lo, hi};
}

Rgb TurboColor(float t) { return TurboTable()[TableIndex(t)]; }

Rgb ViridisColor(float t) { return ViridisTable()[TableIndex(t)]; }

ValueRange ColorRangeFor(const PointCloud& cloud, ColorBy mode, const ColorSettings& settings) {
  if (mode == ColorBy::kHeight) {
    if (settings.height_range_m) return *settings.height_range_m;
    std::vector<float> z(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) z[i] = cloud.points[i].z();
    return PercentileRange(z, 2.0F, 98.0F);
  }
  if (mode == ColorBy::kReflectance) {
    if (settings.reflectance_range) return *settings.reflectance_range;
    return cloud.HasIntensity() ? PercentileRange(cloud.intensity, 1.0F, 99.0F) : ValueRange{};
  }
  return {};
}

std::vector<Rgb> PointColors(const PointCloud& cloud, const Labels& labels, ColorBy mode,
                             const ColorSettings& settings) {
  const bool needs_labels = mode == ColorBy::kCluster || mode == ColorBy::kGround;
  if (needs_labels && labels.size() != cloud.size()) {
    throw std::invalid_argument("PointColors: labels must hold one label per point (" +
                                std::to_string(cloud.size()) + "), got " +
                                std::to_string(labels.size()));
  }
  std::vector<Rgb> colors(cloud.size());
  const ValueRange range = ColorRangeFor(cloud, mode, settings);
  switch (mode) {
    case ColorBy::kCluster:
      for (std::size_t i = 0; i < cloud.size(); ++i) colors[i] = ClusterColor(labels[i]);
      break;
    case ColorBy::kGround:
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        colors[i] = labels[i] == kGround ? kGroundColor : kNonGroundColor;
      }
      break;
    case ColorBy::kHeight:
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        colors[i] = TurboColor(Normalized(cloud.points[i].z(), range));
      }
      break;
    case ColorBy::kReflectance:
      if (!cloud.HasIntensity()) {
        std::fill(colors.begin(), colors.end(), Rgb{160, 160, 160});
        break;
      }
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        colors[i] = ViridisColor(Normalized(cloud.intensity[i], range));
      }
      break;
  }
  return colors;
}

}  // namespace lidarclust::viz
