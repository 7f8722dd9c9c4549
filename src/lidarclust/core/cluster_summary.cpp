#include "lidarclust/core/cluster_summary.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include <emmintrin.h>

#include "lidarclust/core/input_checks.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/sse_point.hpp"

namespace lidarclust {
namespace {

// The points of each cluster id, contiguous: points[offset[id] .. offset[id + 1]) (a counting
// sort of the points by label, point order kept within a cluster), so that each cluster's
// passes read one contiguous run instead of gathering from the cloud.
struct ClusterPoints {
  std::vector<std::size_t> offset;
  std::vector<Point3f> points;

  [[nodiscard]] std::size_t NumIds() const { return offset.size() - 1; }
  [[nodiscard]] std::size_t Count(std::size_t id) const { return offset[id + 1] - offset[id]; }
  [[nodiscard]] std::span<const Point3f> Of(std::size_t id) const {
    return {points.data() + offset[id], Count(id)};
  }
};

// Throws the error detail::CheckLabels gives for these labels, which it rejects (it names the
// first bad one).
[[noreturn]] void RejectLabels(const PointCloud& cloud, const Labels& labels,
                               std::string_view caller) {
  (void)detail::CheckLabels(cloud, labels, caller);
  throw std::logic_error(std::string(caller) + ": labels rejected but not by CheckLabels");
}

// Groups the points by label, checking as detail::CheckLabels does that the ids are below the
// cloud size (in the counting pass). That the clustered points are finite is checked on their
// moments (CheckedMoments), which every caller computes anyway.
ClusterPoints GroupCheckedClusters(const PointCloud& cloud, const Labels& labels,
                                   std::string_view caller) {
  if (labels.size() != cloud.size()) RejectLabels(cloud, labels, caller);
  ClusterPoints groups;
  std::vector<std::size_t>& offset = groups.offset;  // the count of id at offset[id + 1]
  offset.assign(1, 0);
  for (const std::int32_t label : labels) {
    if (label < 0) continue;
    const auto id = static_cast<std::size_t>(label);
    if (id + 1 >= offset.size()) {  // a new largest id
      if (id >= cloud.size()) RejectLabels(cloud, labels, caller);
      offset.resize(id + 2, 0);
    }
    ++offset[id + 1];
  }
  const std::size_t num_ids = offset.size() - 1;
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  groups.points.resize(offset[num_ids]);
  std::vector<std::size_t> cursor(offset.begin(), offset.end() - 1);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0) continue;
    groups.points[cursor[static_cast<std::size_t>(labels[i])]++] = cloud.points[i];
  }
  return groups;
}

// The centroid (summed in double in point order) and the axis-aligned bounds of one cluster, in
// one pass over its points.
struct Moments {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Aabb aabb;
};

Moments MomentsOf(std::span<const Point3f> points) {
  // In SSE2: x and y summed in one double vector and z in another, each component's sum the
  // same sequence of additions as a scalar loop; the bounds as (x, y, z, z) vectors, with
  // _mm_min_ps(p, low) keeping low on a tie as std::min(low, p) does (and likewise for the
  // maximum), so that a -0 and a +0 give the same bound as the scalar code.
  const auto load = [](const Point3f& p) {
    return _mm_movelh_ps(detail::LoadXy(p), _mm_set1_ps(p.z()));
  };
  __m128d sum_xy = _mm_setzero_pd();
  __m128d sum_z = _mm_setzero_pd();
  __m128 low = load(points.front());
  __m128 high = low;
  for (const Point3f& p : points) {
    const __m128 v = load(p);
    sum_xy = _mm_add_pd(sum_xy, _mm_cvtps_pd(v));
    sum_z = _mm_add_sd(sum_z, _mm_cvtps_pd(_mm_movehl_ps(v, v)));
    low = _mm_min_ps(v, low);
    high = _mm_max_ps(v, high);
  }
  alignas(16) float low_at[4];
  alignas(16) float high_at[4];
  alignas(16) double sum_at[2];
  _mm_store_ps(low_at, low);
  _mm_store_ps(high_at, high);
  _mm_store_pd(sum_at, sum_xy);
  Moments m;
  m.aabb.min_m = Point3f(low_at[0], low_at[1], low_at[2]);
  m.aabb.max_m = Point3f(high_at[0], high_at[1], high_at[2]);
  const Eigen::Vector3d sum(sum_at[0], sum_at[1], _mm_cvtsd_f64(sum_z));
  m.centroid = sum / static_cast<double>(points.size());
  return m;
}

// The moments of every group with points (one task per group; empty groups keep the default),
// rejecting the labels when one is not finite: the sums of finite floats in double cannot
// overflow (at most 2^32 terms of at most 3.5e38), so a sum is finite exactly when every point
// summed is. (Checked before any centroid is sorted or any hull fitted.)
std::vector<Moments> CheckedMoments(const ClusterPoints& groups, const PointCloud& cloud,
                                    const Labels& labels, std::string_view caller) {
  std::vector<Moments> moments(groups.NumIds());
  parallel::ParallelForEach(0, moments.size(), [&](std::size_t id) {
    if (groups.Count(id) > 0) moments[id] = MomentsOf(groups.Of(id));
  });
  for (const Moments& m : moments) {
    if (!m.centroid.allFinite()) RejectLabels(cloud, labels, caller);
  }
  return moments;
}

// The stable order of the clusters: the old id of each new id (by decreasing point count, then
// increasing centroid, then old id).
std::vector<std::size_t> StableOrder(const ClusterPoints& groups,
                                     const std::vector<Moments>& moments) {
  std::vector<std::size_t> old_id;
  for (std::size_t id = 0; id < groups.NumIds(); ++id) {
    if (groups.Count(id) > 0) old_id.push_back(id);
  }
  std::sort(old_id.begin(), old_id.end(), [&](std::size_t a, std::size_t b) {
    if (groups.Count(a) != groups.Count(b)) return groups.Count(a) > groups.Count(b);
    for (int axis = 0; axis < 3; ++axis) {
      const double ca = moments[a].centroid[axis];
      const double cb = moments[b].centroid[axis];
      if (ca != cb) return ca < cb;
    }
    return a < b;
  });
  return old_id;
}

Labels Renumber(const Labels& labels, const std::vector<std::size_t>& old_id, std::size_t num_ids) {
  std::vector<std::int32_t> new_id(num_ids, kUnassigned);
  for (std::size_t rank = 0; rank < old_id.size(); ++rank) {
    new_id[old_id[rank]] = static_cast<std::int32_t>(rank);
  }
  Labels out(labels);
  for (auto& label : out) {
    if (label >= 0) label = new_id[static_cast<std::size_t>(label)];
  }
  return out;
}

// The summary of the cluster of `id` made of `points` (finite, checked by the caller), with
// their moments.
ClusterInfo Summarize(std::span<const Point3f> points, std::size_t id, const Moments& moments) {
  ClusterInfo info;
  info.id = static_cast<std::int32_t>(id);
  info.num_points = points.size();
  info.centroid_m = moments.centroid.cast<float>();
  info.distance_m = static_cast<float>(moments.centroid.norm());
  info.aabb = moments.aabb;
  info.obb = detail::FitOrientedBoxAbout(points, moments.centroid, moments.aabb.min_m.z(),
                                         moments.aabb.max_m.z());
  return info;
}

}  // namespace

Labels RelabelStable(const PointCloud& cloud, const Labels& labels) {
  const ClusterPoints groups = GroupCheckedClusters(cloud, labels, "RelabelStable");
  const std::vector<Moments> moments = CheckedMoments(groups, cloud, labels, "RelabelStable");
  return Renumber(labels, StableOrder(groups, moments), groups.NumIds());
}

std::vector<ClusterInfo> SummarizeClusters(const PointCloud& cloud, const Labels& labels) {
  const ClusterPoints groups = GroupCheckedClusters(cloud, labels, "SummarizeClusters");
  const std::size_t num_ids = groups.NumIds();
  for (std::size_t id = 0; id < num_ids; ++id) {
    if (groups.Count(id) == 0) {
      throw std::invalid_argument("SummarizeClusters: cluster id " + std::to_string(id) +
                                  " has no points (ids must be 0..K-1 without gaps; see "
                                  "RelabelStable)");
    }
  }
  const std::vector<Moments> moments = CheckedMoments(groups, cloud, labels, "SummarizeClusters");
  std::vector<ClusterInfo> infos(num_ids);
  // One task per cluster, each writing only its own entry: independent of the thread count.
  parallel::ParallelForEach(
      0, num_ids, [&](std::size_t id) { infos[id] = Summarize(groups.Of(id), id, moments[id]); });
  return infos;
}

StableClusters RelabelAndSummarize(const PointCloud& cloud, const Labels& labels) {
  const ClusterPoints groups = GroupCheckedClusters(cloud, labels, "RelabelStable");
  const std::vector<Moments> moments = CheckedMoments(groups, cloud, labels, "RelabelStable");
  const std::vector<std::size_t> old_id = StableOrder(groups, moments);
  StableClusters out;
  out.labels = Renumber(labels, old_id, groups.NumIds());
  // The points of new id r are those of old id old_id[r], in the same (cloud) order, so the
  // centroids and boxes are those SummarizeClusters computes from out.labels.
  out.clusters.resize(old_id.size());
  parallel::ParallelForEach(0, out.clusters.size(), [&](std::size_t id) {
    out.clusters[id] = Summarize(groups.Of(old_id[id]), id, moments[old_id[id]]);
  });
  return out;
}

}  // namespace lidarclust
