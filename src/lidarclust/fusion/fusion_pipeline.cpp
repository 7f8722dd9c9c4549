#include "lidarclust/fusion/fusion_pipeline.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "lidarclust/core/dbscan.hpp"
#include "lidarclust/core/euclidean_clustering.hpp"
#include "lidarclust/core/ground_regionwise.hpp"
#include "lidarclust/core/kmeans.hpp"
#include "lidarclust/core/oriented_box.hpp"
#include "lidarclust/core/plane_fit.hpp"
#include "lidarclust/pipeline/ground_step.hpp"
#include "lidarclust/pipeline/stage_clock.hpp"

namespace lidarclust::fusion {
namespace {

constexpr std::array<std::pair<FusionMethod, std::string_view>, 5> kMethodNames{{
    {FusionMethod::kSeededKMeans, "seeded-kmeans"},
    {FusionMethod::kDbscan, "dbscan"},
    {FusionMethod::kEuclidean, "euclidean"},
    {FusionMethod::kKMeansRandom, "kmeans-random"},
    {FusionMethod::kKMeansPlusPlus, "kmeans++"},
}};

/// A baseline's own clusters over the frustum points (ids >= 0, or kUnassigned).
Labels BaselineClusters(const PointCloud& cloud, const Frustums& f, std::size_t k,
                        const FusionParams& params) {
  const PointCloud points = SelectPoints(cloud, f.points);
  const Indices all = AllIndices(points.size());
  switch (params.method) {
    case FusionMethod::kDbscan:
      return Dbscan(points, all, params.dbscan);
    case FusionMethod::kEuclidean:
      return EuclideanClusters(points, all, params.euclidean);
    case FusionMethod::kKMeansRandom:
    case FusionMethod::kKMeansPlusPlus: {
      k = std::min(k, points.size());
      if (k == 0) return Labels(points.size(), kUnassigned);
      KMeansParams kp = params.kmeans;
      kp.num_clusters = static_cast<int>(k);
      kp.init = params.method == FusionMethod::kKMeansRandom ? KMeansInit::kRandom
                                                             : KMeansInit::kKMeansPlusPlus;
      return KMeans(points.points, kp).labels;
    }
    case FusionMethod::kSeededKMeans:
      break;
  }
  return Labels(points.size(), kUnassigned);
}

}  // namespace

std::string_view FusionMethodName(FusionMethod method) {
  for (const auto& [m, name] : kMethodNames) {
    if (m == method) return name;
  }
  return "unknown";
}

FusionMethod ParseFusionMethod(std::string_view name) {
  std::string known;
  for (const auto& [m, n] : kMethodNames) {
    if (n == name) return m;
    known += (known.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("fusion method '" + std::string(name) +
                              "' is unknown (known: " + known + ")");
}

std::vector<FusionMethod> AllFusionMethods() {
  std::vector<FusionMethod> out;
  out.reserve(kMethodNames.size());
  for (const auto& entry : kMethodNames) out.push_back(entry.first);
  return out;
}

void FusionParams::Validate() const {
  roi.Validate();
  if (ground == GroundMethod::kRangeImage) {
    throw std::invalid_argument("FusionParams.ground: range-image is not offered by the fusion");
  }
  if (ground == GroundMethod::kMsac || ground == GroundMethod::kRansac) plane.Validate();
  if (ground == GroundMethod::kRegionwise) regionwise.Validate();
  frustum.Validate();
  switch (method) {
    case FusionMethod::kSeededKMeans:
      seeded.Validate();
      break;
    case FusionMethod::kDbscan:
      dbscan.Validate();
      break;
    case FusionMethod::kEuclidean:
      euclidean.Validate();
      break;
    case FusionMethod::kKMeansRandom:
    case FusionMethod::kKMeansPlusPlus:
      kmeans.Validate();
      break;
  }
}

FrustumScene PrepareFrustums(const PointCloud& cloud, const std::vector<Detection>& detections,
                             const CameraModel& camera, const FusionParams& params) {
  params.Validate();
  FrustumScene scene;
  StageClock clock(&scene.stages);
  const Indices roi = CropToRoi(cloud, params.roi);
  clock.Lap("roi", roi.size());
  GroundSegmentation ground =
      SegmentGround(cloud, roi, params.ground, GroundModels{params.plane, params.regionwise, {}})
          .segmentation;
  scene.ground = std::move(ground.ground);
  clock.Lap("ground", ground.non_ground.size());
  std::vector<Eigen::Vector4f> boxes;
  boxes.reserve(detections.size());
  for (const Detection& d : detections) boxes.push_back(d.box);
  scene.frustums = ComputeFrustums(cloud, ground.non_ground, camera, boxes, params.frustum);
  clock.Lap("frustum", scene.frustums.points.size());
  return scene;
}

Labels AssignClustersToDetections(const Frustums& f, const Labels& clusters) {
  const std::size_t n = f.points.size();
  if (clusters.size() != n) {
    throw std::invalid_argument("AssignClustersToDetections: " + std::to_string(clusters.size()) +
                                " labels for " + std::to_string(n) + " frustum points");
  }
  const std::size_t k_count = f.boxes.size();
  std::int32_t c_count = 0;
  for (const auto c : clusters) c_count = std::max(c_count, c + 1);
  // Points of cluster c inside box k: a dense table, clusters x detections are few.
  std::vector<std::uint32_t> inside(static_cast<std::size_t>(c_count) * k_count, 0);
  for (std::size_t j = 0; j < n; ++j) {
    if (clusters[j] < 0) continue;
    for (std::uint32_t e = f.box_offsets[j]; e < f.box_offsets[j + 1]; ++e) {
      ++inside[static_cast<std::size_t>(clusters[j]) * k_count + f.box_ids[e]];
    }
  }
  struct Pair {
    std::uint32_t count, k, c;
  };
  std::vector<Pair> pairs;
  for (std::size_t c = 0; c < static_cast<std::size_t>(c_count); ++c) {
    for (std::size_t k = 0; k < k_count; ++k) {
      const std::uint32_t v = inside[c * k_count + k];
      if (v > 0) pairs.push_back({v, static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(c)});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.count != b.count ? a.count > b.count : a.k != b.k ? a.k < b.k : a.c < b.c;
  });
  std::vector<std::int32_t> detection_of(static_cast<std::size_t>(c_count), -1);
  std::vector<bool> taken(k_count, false);
  for (const Pair& p : pairs) {
    if (taken[p.k] || detection_of[p.c] >= 0) continue;
    taken[p.k] = true;
    detection_of[p.c] = static_cast<std::int32_t>(p.k);
  }
  Labels out(n, kUnassigned);
  for (std::size_t j = 0; j < n; ++j) {
    if (clusters[j] < 0) continue;
    const std::int32_t k = detection_of[static_cast<std::size_t>(clusters[j])];
    if (k < 0) continue;
    for (std::uint32_t e = f.box_offsets[j]; e < f.box_offsets[j + 1]; ++e) {
      if (f.box_ids[e] == static_cast<std::uint32_t>(k)) out[j] = k;
    }
  }
  return out;
}

Labels ClusterFrustums(const PointCloud& cloud, const Frustums& frustums,
                       const std::vector<Detection>& detections, const FusionParams& params,
                       std::vector<StageTiming>* stages) {
  params.Validate();
  StageClock clock(stages);
  if (params.method == FusionMethod::kSeededKMeans) {
    Labels labels = SeededKMeans(cloud, frustums, detections, params.seeded).labels;
    clock.Lap("cluster", frustums.points.size());
    return labels;
  }
  const Labels clusters = BaselineClusters(cloud, frustums, detections.size(), params);
  clock.Lap("cluster", frustums.points.size());
  Labels labels = AssignClustersToDetections(frustums, clusters);
  clock.Lap("assign", frustums.points.size());
  return labels;
}

Labels CloudLabels(std::size_t cloud_size, const FrustumScene& scene,
                   const Labels& frustum_labels) {
  Labels labels(cloud_size, kUnassigned);
  for (const auto i : scene.ground) labels[i] = kGround;
  for (std::size_t j = 0; j < frustum_labels.size(); ++j) {
    labels[scene.frustums.points[j]] = frustum_labels[j];
  }
  return labels;
}

std::vector<FusedObject> SummarizeObjects(const PointCloud& cloud,
                                          const std::vector<Detection>& detections,
                                          const Labels& labels) {
  std::vector<std::vector<Point3f>> points(detections.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0 && static_cast<std::size_t>(labels[i]) < detections.size()) {
      points[static_cast<std::size_t>(labels[i])].push_back(cloud.points[i]);
    }
  }
  std::vector<FusedObject> out;
  for (std::size_t k = 0; k < detections.size(); ++k) {
    FusedObject o{k, detections[k], {}};
    o.cluster.id = static_cast<std::int32_t>(k);
    const std::vector<Point3f>& p = points[k];
    o.cluster.num_points = p.size();
    if (!p.empty()) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      o.cluster.aabb = {p.front(), p.front()};
      for (const Point3f& q : p) {
        sum += q.cast<double>();
        o.cluster.aabb.min_m = o.cluster.aabb.min_m.cwiseMin(q);
        o.cluster.aabb.max_m = o.cluster.aabb.max_m.cwiseMax(q);
      }
      o.cluster.centroid_m = (sum / static_cast<double>(p.size())).cast<float>();
      o.cluster.obb = FitOrientedBox(p);
      o.cluster.distance_m = o.cluster.centroid_m.norm();
    }
    out.push_back(std::move(o));
  }
  return out;
}

FusionResult RunFusion(const PointCloud& cloud, const std::vector<Detection>& detections,
                       const CameraModel& camera, const FusionParams& params) {
  FusionResult r;
  FrustumScene scene = PrepareFrustums(cloud, detections, camera, params);
  r.stages = scene.stages;
  const Labels frustum_labels =
      ClusterFrustums(cloud, scene.frustums, detections, params, &r.stages);
  StageClock clock(&r.stages);
  r.labels = CloudLabels(cloud.size(), scene, frustum_labels);
  r.objects = SummarizeObjects(cloud, detections, r.labels);
  clock.Lap("boxes", r.objects.size());
  return r;
}

}  // namespace lidarclust::fusion
