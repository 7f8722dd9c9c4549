#include "lidarclust/pipeline/pipeline.hpp"

#include <algorithm>
#include <utility>

#include "lidarclust/core/dbscan.hpp"
#include "lidarclust/core/euclidean_clustering.hpp"
#include "lidarclust/core/ground_range_image.hpp"
#include "lidarclust/core/ground_regionwise.hpp"
#include "lidarclust/core/ground_remnants.hpp"
#include "lidarclust/core/kmeans.hpp"
#include "lidarclust/core/range_image_clustering.hpp"
#include "lidarclust/core/standardize.hpp"
#include "lidarclust/pipeline/ground_step.hpp"
#include "lidarclust/pipeline/stage_clock.hpp"

namespace lidarclust {
namespace {

GroundSegmentation SegmentGround(const PointCloud& cloud, const Indices& subset,
                                 const PipelineConfig& config, PipelineResult& result) {
  GroundStep step =
      SegmentGround(cloud, subset, config.ground,
                    GroundModels{config.plane, config.regionwise, config.range_image_ground});
  result.plane = std::move(step.plane);
  result.regionwise = step.regionwise;
  return std::move(step.segmentation);
}

/// Moves the non-ground points at or below `min_z_m` to the ground (the study's height crop).
GroundSegmentation ApplyHeightCrop(const PointCloud& cloud, GroundSegmentation ground,
                                   float min_z_m) {
  Indices kept;
  kept.reserve(ground.non_ground.size());
  for (const auto i : ground.non_ground) {
    (cloud.points[i].z() > min_z_m ? kept : ground.ground).push_back(i);
  }
  std::sort(ground.ground.begin(), ground.ground.end());
  ground.non_ground = std::move(kept);
  return ground;
}

/// K-means on the points of `subset`, optionally standardised; labels sized to the cloud.
Labels KMeansLabels(const PointCloud& cloud, const Indices& subset, const PipelineConfig& config,
                    PipelineResult& result) {
  Labels labels(cloud.size(), kUnassigned);
  if (subset.empty()) return labels;
  std::vector<Point3f> points = SelectPoints(cloud, subset).points;
  if (config.standardize) points = Standardizer::Fit(points).Transform(points);
  const KMeansResult fit = KMeans(points, config.kmeans);
  for (std::size_t i = 0; i < subset.size(); ++i) labels[subset[i]] = fit.labels[i];
  result.kmeans_inertia = fit.inertia;
  return labels;
}

Labels ClusterNonGround(const PointCloud& cloud, const Indices& subset,
                        const PipelineConfig& config, PipelineResult& result) {
  switch (config.cluster) {
    case ClusterMethod::kKMeans:
      return KMeansLabels(cloud, subset, config, result);
    case ClusterMethod::kEuclidean:
      return EuclideanClusters(cloud, subset, config.euclidean);
    case ClusterMethod::kDbscan:
      return Dbscan(cloud, subset, config.dbscan);
    case ClusterMethod::kRangeImage:
      return RangeImageClusters(cloud, subset, config.range_image_clusters);
  }
  return Labels(cloud.size(), kUnassigned);
}

/// Unassigns the clustered points the density filter drops.
void ApplyDensityFilter(const PointCloud& cloud, const DensityFilterParams& params,
                        Labels& labels) {
  Indices clustered;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) clustered.push_back(static_cast<std::uint32_t>(i));
  }
  if (clustered.size() < 2) return;
  const Indices kept = DensityFilter(cloud, clustered, params);
  std::vector<bool> keep(labels.size(), false);
  for (const auto i : kept) keep[i] = true;
  for (const auto i : clustered) {
    if (!keep[i]) labels[i] = kUnassigned;
  }
}

void ComputeIndices(const PointCloud& cloud, const PipelineConfig& config, PipelineResult& result) {
  std::vector<Point3f> points;
  Labels labels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (result.labels[i] < 0) continue;
    points.push_back(cloud.points[i]);
    labels.push_back(result.labels[i]);
  }
  if (result.clusters.size() < 2) {
    result.indices_note = "fewer than two clusters: the indices are undefined";
    return;
  }
  if (result.clusters.size() >= points.size()) {
    result.indices_note = "as many clusters as clustered points: the indices are undefined";
    return;
  }
  if (config.indices_standardized) points = Standardizer::Fit(points).Transform(points);
  result.indices = ComputeValidationIndices(points, labels, config.validation);
}

}  // namespace

PipelineResult RunPipeline(const PointCloud& cloud, const PipelineConfig& config) {
  config.Validate();
  PipelineResult result;
  StageClock clock(&result.stages);

  // The height crop of the study is applied after the ground model, to the points it left:
  // fitted before the crop, the ground plane is the road, not the largest horizontal surface
  // left above the crop (car roofs and bonnets). Points below the crop count as ground.
  RoiParams roi_params = config.roi;
  const std::optional<float> min_z_m = roi_params.min_z_m;
  roi_params.min_z_m.reset();
  const Indices roi = CropToRoi(cloud, roi_params);
  clock.Lap("roi", roi.size());

  // The cloud the stages work on: the region of interest, or its voxel centroids.
  VoxelGrid grid;
  const PointCloud* work = &cloud;
  Indices work_subset = roi;
  if (config.voxel_enabled) {
    grid = VoxelDownsample(cloud, roi, config.voxel);
    work = &grid.centroids;
    work_subset = AllIndices(grid.centroids.size());
    clock.Lap("voxel", grid.centroids.size());
  }

  GroundSegmentation ground = SegmentGround(*work, work_subset, config, result);
  if (min_z_m) ground = ApplyHeightCrop(*work, std::move(ground), *min_z_m);
  clock.Lap("ground", ground.non_ground.size());

  Labels work_labels = ClusterNonGround(*work, ground.non_ground, config, result);
  for (const auto i : ground.ground) work_labels[i] = kGround;
  clock.Lap("cluster", ground.non_ground.size());

  if (config.remnants_enabled) {
    AttachGroundRemnants(*work, config.remnants, work_labels);
    clock.Lap("remnants", ground.non_ground.size());
  }
  if (config.fragments_enabled) {
    AdoptFragments(*work, config.fragments, work_labels);
    clock.Lap("fragments", ground.non_ground.size());
  }

  if (config.outliers_enabled) {
    work_labels = RemoveClusterOutliers(*work, std::move(work_labels), config.outliers);
    clock.Lap("outliers", ground.non_ground.size());
  }
  if (config.density_enabled) {
    ApplyDensityFilter(*work, config.density, work_labels);
    clock.Lap("density", ground.non_ground.size());
  }

  Labels labels = config.voxel_enabled ? LabelsFromVoxels(grid, work_labels, roi, cloud.size())
                                       : std::move(work_labels);
  StableClusters stable = RelabelAndSummarize(cloud, labels);
  result.labels = std::move(stable.labels);
  result.clusters = std::move(stable.clusters);
  for (const auto label : result.labels) result.ground_points += label == kGround ? 1 : 0;
  clock.Lap("boxes", result.clusters.size());

  if (config.indices_enabled) {
    ComputeIndices(cloud, config, result);
    clock.Lap("indices", result.clusters.size());
  } else {
    result.indices_note = "disabled";
  }
  return result;
}

double TotalMs(const PipelineResult& result) {
  double total = 0.0;
  for (const auto& stage : result.stages) total += stage.ms;
  return total;
}

}  // namespace lidarclust
