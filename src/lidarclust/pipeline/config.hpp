#pragma once
/// The whole pipeline's settings: one struct of the stages' settings structs, filled from
/// defaults, a named preset, a YAML/JSON config file and `--set key=value` overrides.

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "lidarclust/core/dbscan.hpp"
#include "lidarclust/core/euclidean_clustering.hpp"
#include "lidarclust/core/fragment_adoption.hpp"
#include "lidarclust/core/ground_range_image.hpp"
#include "lidarclust/core/ground_regionwise.hpp"
#include "lidarclust/core/ground_remnants.hpp"
#include "lidarclust/core/kmeans.hpp"
#include "lidarclust/core/nearest_neighbors.hpp"
#include "lidarclust/core/outlier_filter.hpp"
#include "lidarclust/core/plane_fit.hpp"
#include "lidarclust/core/range_image_clustering.hpp"
#include "lidarclust/core/roi.hpp"
#include "lidarclust/core/validation_indices.hpp"
#include "lidarclust/core/voxel_grid.hpp"

namespace lidarclust {

/// How ground points are found.
enum class GroundMethod { kNone, kRansac, kMsac, kRegionwise, kRangeImage };
/// How the non-ground points are clustered.
enum class ClusterMethod { kKMeans, kEuclidean, kDbscan, kRangeImage };

/// Every setting of RunPipeline; each stage's struct documents its own fields.
struct PipelineConfig {
  /// Region of interest (box, range, the study's height crop).
  RoiParams roi;
  /// Downsample with a voxel grid before ground removal (labels are mapped back to every point).
  bool voxel_enabled = false;
  /// Voxel grid settings.
  VoxelGridParams voxel;
  /// Ground model.
  GroundMethod ground = GroundMethod::kMsac;
  /// RANSAC / MSAC plane settings (ground = kRansac or kMsac; the cost field is set from it).
  PlaneFitParams plane;
  /// Region-wise ground settings (ground = kRegionwise).
  RegionGroundParams regionwise;
  /// Range-image ground settings (ground = kRangeImage).
  RangeImageGroundParams range_image_ground;
  /// Clustering method.
  ClusterMethod cluster = ClusterMethod::kKMeans;
  /// Standardise x, y, z (like scikit-learn's StandardScaler) before K-means.
  bool standardize = true;
  /// K-means settings.
  KMeansParams kmeans;
  /// Euclidean clustering settings.
  EuclideanParams euclidean;
  /// DBSCAN settings.
  DbscanParams dbscan;
  /// Range-image clustering settings.
  RangeImageClusteringParams range_image_clusters;
  /// Give the clusters the ground points touching them (tyres, sills inside the ground band).
  bool remnants_enabled = false;
  /// Ground remnant settings.
  GroundRemnantParams remnants;
  /// Give the points left out of every cluster (fragments below the minimum cluster size) to
  /// the nearest cluster within a reach growing with range.
  bool fragments_enabled = false;
  /// Fragment adoption settings.
  FragmentAdoptionParams fragments;
  /// Unassign points far from their cluster centre and clusters that are too small.
  bool outliers_enabled = true;
  /// Per-cluster outlier settings.
  ClusterOutlierParams outliers;
  /// Unassign the sparsest clustered points (nearest-neighbour distance percentile).
  bool density_enabled = true;
  /// Density filter settings.
  DensityFilterParams density;
  /// Compute the internal validation indices of the final clusters.
  bool indices_enabled = true;
  /// Compute the indices on standardised coordinates instead of metres.
  bool indices_standardized = false;
  /// Validation index settings.
  ValidationParams validation;

  /// Checks every stage's settings; throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Names of the built-in presets, the first being the default of `lidarclust run`.
[[nodiscard]] std::vector<std::string> PresetNames();
/// A named preset ("default", "study", ...); std::invalid_argument for an unknown name.
[[nodiscard]] PipelineConfig PresetConfig(std::string_view name);

/// The config as JSON (every field, for metrics.json and `lidarclust config --dump`).
[[nodiscard]] nlohmann::json ConfigToJson(const PipelineConfig& config);
/// Applies a JSON object of overrides onto `base`; an unknown key or a value of the wrong type
/// is a std::invalid_argument naming the key path (e.g. "kmeans.num_clusters").
[[nodiscard]] PipelineConfig ApplyConfigJson(const PipelineConfig& base, const nlohmann::json& j);
/// Applies one `key.path=value` override (value parsed as JSON, else taken as a string).
[[nodiscard]] PipelineConfig ApplyConfigOverride(const PipelineConfig& base,
                                                 std::string_view assignment);

}  // namespace lidarclust
