#pragma once
/// The whole pipeline on one scan: region of interest, optional voxel grid, ground removal,
/// clustering, outlier and density filtering, stable ids, per-cluster boxes and distances,
/// internal validation indices; labels for every input point and milliseconds per stage.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/core/ground_regionwise.hpp"
#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/pipeline/config.hpp"

namespace lidarclust {

/// One stage's wall time and the number of points it handed on.
struct StageTiming {
  /// Stage name (roi, voxel, ground, standardize, cluster, outliers, density, boxes, indices).
  std::string name;
  /// Wall-clock milliseconds.
  double ms = 0.0;
  /// Processor milliseconds of the whole process (all threads) during the stage: with one
  /// thread, a timing that other load on the machine barely disturbs.
  double cpu_ms = 0.0;
  /// Points left after the stage (voxels for the voxel stage, clusters for boxes).
  std::size_t points_out = 0;
};

/// Everything the pipeline found in one scan.
struct PipelineResult {
  /// One label per input point: kGround, kUnassigned or the cluster id (index into clusters).
  Labels labels;
  /// Clusters in id order (by size, then position: the same ids run to run).
  std::vector<ClusterInfo> clusters;
  /// The ground plane when a RANSAC/MSAC ground model ran and found one.
  std::optional<PlaneFitResult> plane;
  /// What the region-wise ground model found (its road plane, bins), when it ran.
  std::optional<RegionGroundSummary> regionwise;
  /// Number of ground points.
  std::size_t ground_points = 0;
  /// Internal validation indices of the final clusters, when enabled and defined.
  std::optional<ValidationIndices> indices;
  /// Why the indices are missing when they are (fewer than two clusters, disabled).
  std::string indices_note;
  /// Stages in the order they ran.
  std::vector<StageTiming> stages;
  /// K-means inertia (sum of squared distances, in the space K-means ran in), if K-means ran.
  std::optional<double> kmeans_inertia;
};

/// Runs the configured pipeline; throws std::invalid_argument for invalid settings (for example
/// more clusters than points) naming the field.
[[nodiscard]] PipelineResult RunPipeline(const PointCloud& cloud, const PipelineConfig& config);

/// Total milliseconds over all stages.
[[nodiscard]] double TotalMs(const PipelineResult& result);

}  // namespace lidarclust
