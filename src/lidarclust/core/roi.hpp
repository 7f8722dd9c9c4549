#pragma once
/// Stage 1: crop a scan to a region of interest (an axis-aligned box, a range band from the
/// sensor origin and the study's height crop).

#include <limits>
#include <optional>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// The region of interest. A point is kept when it satisfies every criterion; the defaults keep
/// every finite point. Points with a non-finite coordinate are never kept.
struct RoiParams {
  /// Lower corner of the box, metres, sensor frame (inclusive: keep x >= box_min_m.x(), ...).
  Point3f box_min_m{-std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()};
  /// Upper corner of the box, metres, sensor frame (inclusive: keep x <= box_max_m.x(), ...).
  Point3f box_max_m{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::infinity()};
  /// Minimum 3D distance from the sensor origin, metres (inclusive); drops the ego vehicle.
  float min_range_m = 0.0F;
  /// Maximum 3D distance from the sensor origin, metres (inclusive).
  float max_range_m = std::numeric_limits<float>::infinity();
  /// When set, keep only z > min_z_m (strict), metres: the study's height crop (-1.2 m).
  std::optional<float> min_z_m;

  /// Throws std::invalid_argument naming the field: a NaN bound, box_min_m above box_max_m on
  /// an axis, a negative min_range_m, max_range_m below min_range_m, a non-finite min_z_m.
  void Validate() const;
};

/// The indices of `subset` whose points lie in the region, in subset order. The range is the
/// 3D Euclidean distance from the sensor origin (compared in double, squared). Validates params;
/// throws std::invalid_argument for a subset index out of range.
[[nodiscard]] Indices CropToRoi(const PointCloud& cloud, const Indices& subset,
                                const RoiParams& params);
/// CropToRoi of every point of the cloud (the same as with AllIndices(cloud.size()), without
/// making and checking that subset).
[[nodiscard]] Indices CropToRoi(const PointCloud& cloud, const RoiParams& params);

}  // namespace lidarclust
