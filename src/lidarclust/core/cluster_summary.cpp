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

}  // namespace

Labels RelabelStable(const PointCloud& cloud, const Labels& labels) {
  const std::size_t num_ids = detail::CheckLabels(cloud, labels, "RelabelStable");
  const ClusterMembers groups = GroupByCluster(labels, num_ids);
  struct Order {
    std::size_t count;
    Eigen::Vector3d centroid;
    std::size_t old_id;
  };
  std::vector<Order> order;
  for (std::size_t id = 0; id < num_ids; ++id) {
    if (groups.Count(id) > 0) order.push_back({groups.Count(id), Centroid(cloud, groups, id), id});
  }
  std::sort(order.begin(), order.end(), [](const Order& a, const Order& b) {
    if (a.count != b.count) return a.count > b.count;
    for (int axis = 0; axis < 3; ++axis) {
      if (a.centroid[axis] != b.centroid[axis]) return a.centroid[axis] < b.centroid[axis];
    }
    return a.old_id < b.old_id;
  });
  std::vector<std::int32_t> new_id(num_ids, kUnassigned);
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    new_id[order[rank].old_id] = static_cast<std::int32_t>(rank);
  }
  Labels out(labels);
  for (auto& label : out) {
    if (label >= 0) label = new_id[static_cast<std::size_t>(label)];
  }
  return out;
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
    ClusterInfo& info = infos[id];
    info.id = static_cast<std::int32_t>(id);
    info.num_points = groups.Count(id);
    std::vector<Point3f> points;
    points.reserve(info.num_points);
    for (std::size_t k = groups.offset[id]; k < groups.offset[id + 1]; ++k) {
      points.push_back(cloud.points[groups.members[k]]);
    }
    const Eigen::Vector3d centroid = Centroid(cloud, groups, id);
    info.centroid_m = centroid.cast<float>();
    info.distance_m = static_cast<float>(centroid.norm());
    info.aabb.min_m = points.front();
    info.aabb.max_m = points.front();
    for (const Point3f& p : points) {
      info.aabb.min_m = info.aabb.min_m.cwiseMin(p);
      info.aabb.max_m = info.aabb.max_m.cwiseMax(p);
    }
    info.obb = FitOrientedBox(points);
  });
  return infos;
}

}  // namespace lidarclust
