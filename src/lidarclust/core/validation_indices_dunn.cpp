// The two exact parts of the Dunn index: the closest pair of points in different clusters and
// the largest cluster diameter, both with k-d trees of bounding boxes. Squared distances are
// always ((dx^2 + dy^2) + dz^2) of double differences of the float points, and box bounds are
// built the same way from the extreme coordinates, so a bound can never cut off a pair whose
// computed distance would change the answer.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/validation_indices_detail.hpp"

namespace lidarclust::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kLeafSize = 16;
constexpr std::int32_t kMixed = -1;

double Square(double v) { return v * v; }

double SquaredDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Square(a.x() - b.x()) + Square(a.y() - b.y()) + Square(a.z() - b.z());
}

// A k-d tree (median splits on the widest axis) over points carrying a cluster, each node with
// its bounding box and its cluster when all its points share one.
class BoxTree {
 public:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    std::uint32_t begin = 0, end = 0, left = 0, right = 0;  // left == 0: a leaf
    std::int32_t cluster = kMixed;
  };

  BoxTree(std::vector<Eigen::Vector3d> points, std::vector<std::int32_t> clusters)
      : points_(std::move(points)), clusters_(std::move(clusters)) {
    order_.resize(points_.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    nodes_.reserve(2 * points_.size() / kLeafSize + 2);
    Build(0, static_cast<std::uint32_t>(points_.size()));
    std::vector<Eigen::Vector3d> sorted(points_.size());
    std::vector<std::int32_t> sorted_clusters(points_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) {
      sorted[i] = points_[order_[i]];
      sorted_clusters[i] = clusters_[order_[i]];
    }
    points_.swap(sorted);
    clusters_.swap(sorted_clusters);
  }

  [[nodiscard]] const std::vector<Node>& Nodes() const { return nodes_; }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& Points() const { return points_; }
  [[nodiscard]] const std::vector<std::int32_t>& Clusters() const { return clusters_; }

  // Shrinks best2 to the squared distance from q to the nearest point of another cluster.
  void NearestOther(const Eigen::Vector3d& q, std::int32_t own, std::uint32_t id,
                    double& best2) const {
    const Node& node = nodes_[id];
    if (node.cluster == own || !(MinDistance2(q, node) < best2)) return;
    if (node.left == 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        if (clusters_[i] != own) best2 = std::min(best2, SquaredDistance(q, points_[i]));
      }
      return;
    }
    const bool left_first =
        MinDistance2(q, nodes_[node.left]) <= MinDistance2(q, nodes_[node.right]);
    NearestOther(q, own, left_first ? node.left : node.right, best2);
    NearestOther(q, own, left_first ? node.right : node.left, best2);
  }

  // Grows best2 to the largest squared distance between a point of node a and one of node b.
  void Farthest(std::uint32_t a, std::uint32_t b, double& best2) const {
    const Node& na = nodes_[a];
    const Node& nb = nodes_[b];
    if (!(MaxDistance2(na, nb) > best2)) return;
    if (na.left == 0 && nb.left == 0) {
      for (std::uint32_t i = na.begin; i < na.end; ++i) {
        for (std::uint32_t j = a == b ? i + 1 : nb.begin; j < nb.end; ++j) {
          best2 = std::max(best2, SquaredDistance(points_[i], points_[j]));
        }
      }
    } else if (a == b) {
      Farthest(na.left, na.right, best2);
      Farthest(na.left, na.left, best2);
      Farthest(na.right, na.right, best2);
    } else {
      // Split the larger box; visit the more promising pair first so best2 grows early.
      const bool split_a = nb.left == 0 || (na.left != 0 && (na.hi - na.lo).squaredNorm() >=
                                                                (nb.hi - nb.lo).squaredNorm());
      const std::uint32_t c1 = split_a ? na.left : nb.left;
      const std::uint32_t c2 = split_a ? na.right : nb.right;
      const std::uint32_t other = split_a ? b : a;
      const bool first =
          MaxDistance2(nodes_[c1], nodes_[other]) >= MaxDistance2(nodes_[c2], nodes_[other]);
      Farthest(first ? c1 : c2, other, best2);
      Farthest(first ? c2 : c1, other, best2);
    }
  }

 private:
  static double MinDistance2(const Eigen::Vector3d& q, const Node& n) {
    double sum = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double gap = std::max({n.lo[axis] - q[axis], q[axis] - n.hi[axis], 0.0});
      sum += Square(gap);
    }
    return sum;
  }
  static double MaxDistance2(const Node& a, const Node& b) {
    double sum = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      sum += Square(std::max(a.hi[axis] - b.lo[axis], b.hi[axis] - a.lo[axis]));
    }
    return sum;
  }

  std::uint32_t Build(std::uint32_t begin, std::uint32_t end) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    Node node;
    node.begin = begin;
    node.end = end;
    node.lo = node.hi = points_[order_[begin]];
    node.cluster = clusters_[order_[begin]];
    for (std::uint32_t i = begin; i < end; ++i) {
      node.lo = node.lo.cwiseMin(points_[order_[i]]);
      node.hi = node.hi.cwiseMax(points_[order_[i]]);
      if (clusters_[order_[i]] != node.cluster) node.cluster = kMixed;
    }
    if (end - begin > kLeafSize) {
      Eigen::Index axis = 0;
      (node.hi - node.lo).maxCoeff(&axis);
      const std::uint32_t mid = begin + (end - begin) / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                       [&](std::uint32_t a, std::uint32_t b) {
                         return points_[a][axis] < points_[b][axis] ||
                                (points_[a][axis] == points_[b][axis] && a < b);
                       });
      node.left = Build(begin, mid);
      node.right = Build(mid, end);
    }
    nodes_[id] = node;
    return id;
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::int32_t> clusters_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace

double MinInterClusterDistance(const GroupedPoints& groups) {
  std::vector<std::int32_t> clusters(groups.points.size());
  for (std::size_t c = 0; c < groups.NumClusters(); ++c) {
    std::fill(clusters.begin() + static_cast<std::ptrdiff_t>(groups.start[c]),
              clusters.begin() + static_cast<std::ptrdiff_t>(groups.start[c + 1]),
              static_cast<std::int32_t>(c));
  }
  const BoxTree tree(groups.points, std::move(clusters));
  // Queries share the best distance found so far as their search radius; the minimum itself is
  // exact whatever order the queries run in.
  std::atomic<double> global_best2{kInf};
  parallel::ParallelForEach(0, tree.Points().size(), [&](std::size_t i) {
    double best2 = global_best2.load(std::memory_order_relaxed);
    const double before = best2;
    tree.NearestOther(tree.Points()[i], tree.Clusters()[i], 0, best2);
    if (best2 < before) {
      double seen = global_best2.load(std::memory_order_relaxed);
      while (best2 < seen && !global_best2.compare_exchange_weak(seen, best2)) {
      }
    }
  });
  return std::sqrt(global_best2.load());
}

double MaxClusterDiameter(const GroupedPoints& groups) {
  // Clusters by decreasing box diagonal: a cluster whose diagonal cannot beat the largest
  // diameter found so far is skipped without looking at its pairs.
  const std::size_t k = groups.NumClusters();
  std::vector<double> diagonal2(k);
  std::vector<std::size_t> order(k);
  for (std::size_t c = 0; c < k; ++c) {
    Eigen::Vector3d lo = groups.points[groups.start[c]], hi = lo;
    for (std::size_t i = groups.start[c]; i < groups.start[c + 1]; ++i) {
      lo = lo.cwiseMin(groups.points[i]);
      hi = hi.cwiseMax(groups.points[i]);
    }
    diagonal2[c] = Square(hi.x() - lo.x()) + Square(hi.y() - lo.y()) + Square(hi.z() - lo.z());
    order[c] = c;
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return diagonal2[a] > diagonal2[b]; });
  double best2 = 0.0;
  for (const std::size_t c : order) {
    if (!(diagonal2[c] > best2)) break;
    const auto first = groups.points.begin() + static_cast<std::ptrdiff_t>(groups.start[c]);
    const auto last = groups.points.begin() + static_cast<std::ptrdiff_t>(groups.start[c + 1]);
    std::vector<Eigen::Vector3d> members(first, last);
    // A good first guess: the point farthest from the first point, then the one farthest from it.
    std::size_t far = 0;
    for (std::size_t i = 1; i < members.size(); ++i) {
      if (SquaredDistance(members[i], members[0]) > SquaredDistance(members[far], members[0])) {
        far = i;
      }
    }
    for (const auto& p : members) best2 = std::max(best2, SquaredDistance(p, members[far]));
    const BoxTree tree(std::move(members), std::vector<std::int32_t>(last - first, 0));
    tree.Farthest(0, 0, best2);
  }
  return std::sqrt(best2);
}

}  // namespace lidarclust::detail
