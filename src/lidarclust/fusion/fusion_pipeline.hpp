#pragma once
/// Camera-constrained clustering of one scan (issue 5, section 4): region of interest and
/// ground removal with the pipeline's stages, the frustum of every 2D detection, then one 3D
/// cluster per detection by the detection-seeded K-means or by a baseline (DBSCAN, Euclidean
/// clustering, K-means with random or k-means++ initialisation, k = detections) run on the same
/// frustum points and assigned to the detections afterwards.

#include <cstddef>
#include <string_view>
#include <vector>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/fusion/detection.hpp"
#include "lidarclust/fusion/frustum.hpp"
#include "lidarclust/fusion/seeded_kmeans.hpp"
#include "lidarclust/pipeline/config.hpp"
#include "lidarclust/pipeline/pipeline.hpp"

namespace lidarclust::fusion {

/// How the frustum points become one cluster per detection.
enum class FusionMethod { kSeededKMeans, kDbscan, kEuclidean, kKMeansRandom, kKMeansPlusPlus };

/// The method's name as printed and parsed ("seeded-kmeans", "dbscan", "euclidean",
/// "kmeans-random", "kmeans++").
[[nodiscard]] std::string_view FusionMethodName(FusionMethod method);
/// The method of a name; std::invalid_argument listing the names for any other.
[[nodiscard]] FusionMethod ParseFusionMethod(std::string_view name);
/// Every method, the seeded K-means first.
[[nodiscard]] std::vector<FusionMethod> AllFusionMethods();

/// Settings of RunFusion. Defaults: KITTI HDL-64E scans and image_2.
struct FusionParams {
  /// Region of interest before the ground model (default: drop points within 2 m of the
  /// sensor, the ego vehicle).
  RoiParams roi = [] {
    RoiParams r;
    r.min_range_m = 2.0F;
    return r;
  }();
  /// Ground model: kRegionwise (default), kMsac, kRansac or kNone (kRangeImage is not offered).
  GroundMethod ground = GroundMethod::kRegionwise;
  /// Plane settings (ground = kMsac or kRansac).
  PlaneFitParams plane;
  /// Region-wise ground settings (ground = kRegionwise): those of the pipeline's "default"
  /// preset, so that `lidarclust fuse` and `lidarclust run` remove the same ground.
  RegionGroundParams regionwise = PresetConfig("default").regionwise;
  /// Frustum settings.
  FrustumParams frustum;
  /// The clustering of the frustum points.
  FusionMethod method = FusionMethod::kSeededKMeans;
  /// Detection-seeded K-means settings (method = kSeededKMeans).
  SeededKMeansParams seeded;
  /// DBSCAN baseline settings (0.5 m, 10 points).
  DbscanParams dbscan;
  /// Euclidean clustering baseline settings (0.5 m, 10 points).
  EuclideanParams euclidean;
  /// K-means baselines: max_iterations, tolerance and seed (k and init are set per frame).
  KMeansParams kmeans;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// The non-ground points in the region of interest and their frustums.
struct FrustumScene {
  /// Ground points of the region of interest (cloud indices, increasing).
  Indices ground;
  /// The frustum points of the detections' boxes among the non-ground points.
  Frustums frustums;
  /// Stages run: roi, ground, frustum.
  std::vector<StageTiming> stages;
};

/// Region of interest, ground model and frustums. Throws std::invalid_argument for bad params.
[[nodiscard]] FrustumScene PrepareFrustums(const PointCloud& cloud,
                                           const std::vector<Detection>& detections,
                                           const CameraModel& camera, const FusionParams& params);

/// One cluster per detection: per frustum point (parallel to frustums.points), the detection
/// index or kUnassigned, by `params.method`. Appends its stages (cluster, and assign for the
/// baselines) to `stages` when given.
[[nodiscard]] Labels ClusterFrustums(const PointCloud& cloud, const Frustums& frustums,
                                     const std::vector<Detection>& detections,
                                     const FusionParams& params,
                                     std::vector<StageTiming>* stages = nullptr);

/// A baseline's clusters (per frustum point, any ids >= 0 or negative) given to detections:
/// greedily by decreasing number of a cluster's points inside a detection's box (ties: lower
/// detection, then lower cluster), each cluster to at most one detection and each detection
/// at most one cluster; a detection keeps the points of its cluster inside its box.
[[nodiscard]] Labels AssignClustersToDetections(const Frustums& frustums, const Labels& clusters);

/// What one detection became.
struct FusedObject {
  /// Index of the detection (and the cluster id of its points in FusionResult::labels).
  std::size_t index = 0;
  /// The detection.
  Detection detection;
  /// Cluster summary (num_points 0 and zero boxes when its cluster is empty).
  ClusterInfo cluster;
};

/// Everything RunFusion found.
struct FusionResult {
  /// Per point of the cloud: kGround, kUnassigned, or i for the points of objects[i].
  Labels labels;
  /// One per detection, in detection order.
  std::vector<FusedObject> objects;
  /// Stages in the order they ran (roi, ground, frustum, cluster, [assign], boxes).
  std::vector<StageTiming> stages;
};

/// The whole method on one scan. Throws std::invalid_argument for bad params.
[[nodiscard]] FusionResult RunFusion(const PointCloud& cloud,
                                     const std::vector<Detection>& detections,
                                     const CameraModel& camera, const FusionParams& params);

/// The cloud labels of a clustering of the frustum points (kGround on scene.ground).
[[nodiscard]] Labels CloudLabels(std::size_t cloud_size, const FrustumScene& scene,
                                 const Labels& frustum_labels);

/// One summary per detection of the points labelled with its index.
[[nodiscard]] std::vector<FusedObject> SummarizeObjects(const PointCloud& cloud,
                                                        const std::vector<Detection>& detections,
                                                        const Labels& labels);

}  // namespace lidarclust::fusion
