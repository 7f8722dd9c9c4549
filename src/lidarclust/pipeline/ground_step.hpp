#pragma once
/// The ground stage shared by the pipeline and the camera-constrained clustering: one ground
/// model by name over a subset of a cloud, with what the model found.

#include <optional>

#include "lidarclust/core/ground.hpp"
#include "lidarclust/core/ground_range_image.hpp"
#include "lidarclust/core/ground_regionwise.hpp"
#include "lidarclust/core/plane_fit.hpp"
#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/pipeline/config.hpp"

namespace lidarclust {

/// The ground models' settings, each read only by its own method.
struct GroundModels {
  /// RANSAC / MSAC (the cost is set from the method).
  PlaneFitParams plane;
  /// Region-wise model.
  RegionGroundParams regionwise;
  /// Range-image model.
  RangeImageGroundParams range_image;
};

/// Ground and non-ground points of the subset, and the model's own findings.
struct GroundStep {
  /// The split of the subset (kNone: everything non-ground).
  GroundSegmentation segmentation;
  /// The plane, when RANSAC or MSAC ran.
  std::optional<PlaneFitResult> plane;
  /// The region-wise model's summary, when it ran.
  std::optional<RegionGroundSummary> regionwise;
};

/// Runs `method` on the subset (increasing indices into cloud). Throws what the model throws
/// (std::invalid_argument for invalid settings).
[[nodiscard]] GroundStep SegmentGround(const PointCloud& cloud, const Indices& subset,
                                       GroundMethod method, const GroundModels& models);

}  // namespace lidarclust
