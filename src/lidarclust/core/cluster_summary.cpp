#include "lidarclust/core/cluster_summary.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "lidarclust/core/input_checks.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

// The points of each cluster id, contiguous: members[offset[id] .. offset[id + 1]) (a counting
// sort of the point indices by label, point order kept within a cluster).
struct ClusterMembers {
  std::vector<std::size_t> offset;
  Indices members;

  [[nodiscard]] std::size_t Count(std::size_t id) const { return offset[id + 1] - offset[id]; }
};

ClusterMembers GroupByCluster(const Labels& labels, std::size_t num_ids) {
  ClusterMembers groups;
  groups.offset.assign(num_ids + 1, 0);
  for (const auto label : labels) {
    if (label >= 0) ++groups.offset[static_cast<std::size_t>(label) + 1];
  }
  std::partial_sum(groups.offset.begin(), groups.offset.end(), groups.offset.begin());
  groups.members.resize(groups.offset[num_ids]);
  std::vector<std::size_t> cursor(groups.offset.begin(), groups.offset.end() - 1);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) {
      groups.members[cursor[static_cast<std::size_t>(labels[i])]++] = static_cast<std::uint32_t>(i);
    }
  }
  return groups;
}

Eigen::Vector3d Centroid(const PointCloud& cloud, const ClusterMembers& groups, std::size_t id) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = groups.offset[id]; k < groups.offset[id + 1]; ++k) {
    sum += cloud.points[groups.members[k]].cast<double>();
  }
  return sum / static_cast<double>(groups.Count(id));
}

// The stable order of the clusters: the old id of each new id, and the centroid of each old id.
struct Ranking {
  std::vector<std::size_t> old_id;
  std::vector<Eigen::Vector3d> centroid;
};

Ranking Rank(const PointCloud& cloud, const ClusterMembers& groups, std::size_t num_ids) {
  struct Order {
    std::size_t count;
    Eigen::Vector3d centroid;
    std::size_t old_id;
  };
  Ranking ranking;
  ranking.centroid.assign(num_ids, Eigen::Vector3d::Zero());
  std::vector<Order> order;
  for (std::size_t id = 0; id < num_ids; ++id) {
    if (groups.Count(id) == 0) continue;
    ranking.centroid[id] = Centroid(cloud, groups, id);
    order.push_back({groups.Count(id), ranking.centroid[id], id});
  }
  std::sort(order.begin(), order.end(), [](const Order& a, const Order& b) {
    if (a.count != b.count) return a.count > b.count;
    for (int axis = 0; axis < 3; ++axis) {
      if (a.centroid[axis] != b.centroid[axis]) return a.centroid[axis] < b.centroid[axis];
    }
    return a.old_id < b.old_id;
  });
  ranking.old_id.reserve(order.size());
  for (const Order& o : order) ranking.old_id.push_back(o.old_id);
  return ranking;
}

Labels Renumber(const Labels& labels, const Ranking& ranking, std::size_t num_ids) {
  std::vector<std::int32_t> new_id(num_ids, kUnassigned);
  for (std::size_t rank = 0; rank < ranking.old_id.size(); ++rank) {
    new_id[ranking.old_id[rank]] = static_cast<std::int32_t>(rank);
  }
  Labels out(labels);
  for (auto& label : out) {
    if (label >= 0) label = new_id[static_cast<std::size_t>(label)];
  }
  return out;
}

// The summary of the cluster of `id` made of the points of group `group`, about `centroid`.
ClusterInfo Summarize(const PointCloud& cloud, const ClusterMembers& groups, std::size_t group,
                      std::size_t id, const Eigen::Vector3d& centroid) {
  ClusterInfo info;
  info.id = static_cast<std::int32_t>(id);
  info.num_points = groups.Count(group);
  std::vector<Point3f> points;
  points.reserve(info.num_points);
  for (std::size_t k = groups.offset[group]; k < groups.offset[group + 1]; ++k) {
    points.push_back(cloud.points[groups.members[k]]);
  }
  info.centroid_m = centroid.cast<float>();
  info.distance_m = static_cast<float>(centroid.norm());
  info.aabb.min_m = points.front();
  info.aabb.max_m = points.front();
  for (const Point3f& p : points) {
    info.aabb.min_m = info.aabb.min_m.cwiseMin(p);
    info.aabb.max_m = info.aabb.max_m.cwiseMax(p);
  }
  info.obb = FitOrientedBox(points);
  return info;
}

}  // namespace

Labels RelabelStable(const PointCloud& cloud, const Labels& labels) {
  const std::size_t num_ids = detail::CheckLabels(cloud, labels, "RelabelStable");
  const ClusterMembers groups = GroupByCluster(labels, num_ids);
  return Renumber(labels, Rank(cloud, groups, num_ids), num_ids);
}

std::vector<ClusterInfo> SummarizeClusters(const PointCloud& cloud, const Labels& labels) {
  const std::size_t num_ids = detail::CheckLabels(cloud, labels, "SummarizeClusters");
  const ClusterMembers groups = GroupByCluster(labels, num_ids);
  for (std::size_t id = 0; id < num_ids; ++id) {
    if (groups.Count(id) == 0) {
      throw std::invalid_argument("SummarizeClusters: cluster id " + std::to_string(id) +
                                  " has no points (ids must be 0..K-1 without gaps; see "
                                  "RelabelStable)");
    }
  }
  std::vector<ClusterInfo> infos(num_ids);
  // One task per cluster, each writing only its own entry: independent of the thread count.
  parallel::ParallelForEach(0, num_ids, [&](std::size_t id) {
    infos[id] = Summarize(cloud, groups, id, id, Centroid(cloud, groups, id));
  });
  return infos;
}

StableClusters RelabelAndSummarize(const PointCloud& cloud, const Labels& labels) {
  const std::size_t num_ids = detail::CheckLabels(cloud, labels, "RelabelStable");
  const ClusterMembers groups = GroupByCluster(labels, num_ids);
  const Ranking ranking = Rank(cloud, groups, num_ids);
  StableClusters out;
  out.labels = Renumber(labels, ranking, num_ids);
  // The points of new id r are those of old id ranking.old_id[r], in the same (cloud) order,
  // so the centroids and boxes are those SummarizeClusters computes from out.labels.
  out.clusters.resize(ranking.old_id.size());
  parallel::ParallelForEach(0, out.clusters.size(), [&](std::size_t id) {
    const std::size_t group = ranking.old_id[id];
    out.clusters[id] = Summarize(cloud, groups, group, id, ranking.centroid[group]);
  });
  return out;
}

}  // namespace lidarclust
