#pragma once
/// Per-point colours for renders and the HTML viewer: by cluster (the stable palette of
/// pipeline/palette.hpp), by height or reflectance (a colour map over a value range), or ground
/// against non-ground.

#include <optional>
#include <vector>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/pipeline/palette.hpp"

namespace lidarclust::viz {

/// What a point's colour shows.
enum class ColorBy {
  kCluster,      ///< ClusterColor(label): a stable hue per cluster id, grey ground
  kHeight,       ///< z through the Turbo colour map (low blue, high red)
  kReflectance,  ///< reflectance through the Viridis colour map (points without: grey)
  kGround,       ///< ground (label kGround) against everything else
};

/// A closed value range [lo, hi] that a colour map spans.
struct ValueRange {
  /// Value at the low end of the map.
  float lo = 0.0F;
  /// Value at the high end of the map.
  float hi = 1.0F;
};

/// Colour of a ground point in ColorBy::kGround.
inline constexpr Rgb kGroundColor = {168, 132, 92};
/// Colour of a non-ground point in ColorBy::kGround.
inline constexpr Rgb kNonGroundColor = {96, 200, 255};

/// The `lo_percent` and `hi_percent` percentiles (0..100, nearest rank) of the finite values;
/// a range of width 1 about the value when all are equal; {0, 1} when none is finite. Throws
/// std::invalid_argument unless 0 <= lo_percent <= hi_percent <= 100.
[[nodiscard]] ValueRange PercentileRange(const std::vector<float>& values, float lo_percent,
                                         float hi_percent);

/// The Turbo colour map (OpenCV COLORMAP_TURBO) at t in [0, 1] (clamped; NaN gives t = 0).
[[nodiscard]] Rgb TurboColor(float t);
/// The Viridis colour map (OpenCV COLORMAP_VIRIDIS) at t in [0, 1] (clamped; NaN gives t = 0).
[[nodiscard]] Rgb ViridisColor(float t);

/// How PointColors maps values to colours.
struct ColorSettings {
  /// Height range of the Turbo map, metres; unset: the 2nd to 98th percentile of z.
  std::optional<ValueRange> height_range_m;
  /// Reflectance range of the Viridis map; unset: the 1st to 99th percentile.
  std::optional<ValueRange> reflectance_range;
};

/// The range PointColors uses for a value-coloured mode (kHeight or kReflectance), from the
/// settings or the percentiles of the cloud; {0, 1} for the other modes.
[[nodiscard]] ValueRange ColorRangeFor(const PointCloud& cloud, ColorBy mode,
                                       const ColorSettings& settings);

/// One colour per point of the cloud. `labels` must hold one label per point for kCluster and
/// kGround (else std::invalid_argument naming labels); it is not read for the other modes.
[[nodiscard]] std::vector<Rgb> PointColors(const PointCloud& cloud, const Labels& labels,
                                           ColorBy mode, const ColorSettings& settings = {});

}  // namespace lidarclust::viz
