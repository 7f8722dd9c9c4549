#include "lidarclust/core/kmeans_init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "lidarclust/core/kmeans_random.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust::detail {
namespace {

// Points per leaf of the k-means++ tree.
constexpr std::uint32_t kLeafSize = 16;
// A box is searched when its nearest possible distance is below this many times its largest
// squared distance to a centre, so rounding never hides a point that a new centre would take.
constexpr double kReachMargin = 1.0 + 1e-12;

// A k-d tree over the points (median splits on the widest axis) whose nodes keep the sum and the
// maximum of their points' squared distance to the nearest centre so far. A candidate centre p
// can only lower the distance of a point x when d(p, x)^2 < closest(x) <= max of x's node, so the
// potential with p is found by visiting the few nodes near p; sampling proportional to the
// squared distance descends the sums. Sums are always recomputed as left + right (leaves in
// point order), so an unvisited subtree contributes exactly its stored sum.
class PlusPlusTree {
 public:
  explicit PlusPlusTree(const std::vector<Eigen::Vector3d>& points) : points_(points) {
    nodes_.reserve(2 * points.size() / kLeafSize + 2);
    Build(0, static_cast<std::uint32_t>(points.size()));
    closest_.assign(points.size(), 0.0);
    sum_.assign(nodes_.size(), 0.0);
    max_.assign(nodes_.size(), 0.0);
  }

  // Sets the first centre: every distance is to it.
  void Start(const Eigen::Vector3d& c) {
    for (std::size_t i = 0; i < points_.size(); ++i) closest_[i] = (points_[i] - c).squaredNorm();
    Refresh(0);
  }
  [[nodiscard]] double Potential() const { return sum_[0]; }
  [[nodiscard]] double PotentialWith(const Eigen::Vector3d& c, std::uint32_t id = 0) const {
    const Node& node = nodes_[id];
    if (!Reaches(c, id)) return sum_[id];
    if (node.left == 0) {
      double s = 0.0;
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        s += std::min(closest_[i], (points_[i] - c).squaredNorm());
      }
      return s;
    }
    return PotentialWith(c, node.left) + PotentialWith(c, node.right);
  }
  void Add(const Eigen::Vector3d& c, std::uint32_t id = 0) {
    const Node& node = nodes_[id];
    if (!Reaches(c, id)) return;
    if (node.left == 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        closest_[i] = std::min(closest_[i], (points_[i] - c).squaredNorm());
      }
    } else {
      Add(c, node.left);
      Add(c, node.right);
    }
    Summarise(id);
  }
  // The point at which the cumulative squared distance (in tree order) first exceeds r.
  [[nodiscard]] const Eigen::Vector3d& Sample(double r) const {
    std::uint32_t id = 0;
    while (nodes_[id].left != 0) {
      const std::uint32_t left = nodes_[id].left;
      if (r < sum_[left] || sum_[nodes_[id].right] == 0.0) {
        id = left;
      } else {
        r -= sum_[left];
        id = nodes_[id].right;
      }
    }
    const Node& leaf = nodes_[id];
    double acc = 0.0;
    for (std::uint32_t i = leaf.begin; i < leaf.end; ++i) {
      acc += closest_[i];
      if (r < acc) return points_[i];
    }
    return points_[leaf.end - 1];  // r at the rounded end of the leaf
  }

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    std::uint32_t begin = 0, end = 0;
    std::uint32_t left = 0, right = 0;  // 0: a leaf (the root is nobody's child)
  };

  // Reorders points_[begin, end) into a subtree (nth_element is deterministic for one input).
  std::uint32_t Build(std::uint32_t begin, std::uint32_t end) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
    Eigen::Vector3d hi = -lo;
    for (std::uint32_t i = begin; i < end; ++i) {
      lo = lo.cwiseMin(points_[i]);
      hi = hi.cwiseMax(points_[i]);
    }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    if (end - begin <= kLeafSize) return id;
    Eigen::Index axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
        [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
    const std::uint32_t left = Build(begin, mid);
    const std::uint32_t right = Build(mid, end);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  [[nodiscard]] bool Reaches(const Eigen::Vector3d& c, std::uint32_t id) const {
    const Node& node = nodes_[id];
    const Eigen::Vector3d gap =
        (node.lo - c).cwiseMax(c - node.hi).cwiseMax(Eigen::Vector3d::Zero());
    return gap.squaredNorm() < max_[id] * kReachMargin;
  }

  void Summarise(std::uint32_t id) {
    const Node& node = nodes_[id];
    if (node.left == 0) {
      double s = 0.0, m = 0.0;
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        s += closest_[i];
        m = std::max(m, closest_[i]);
      }
      sum_[id] = s;
      max_[id] = m;
    } else {
      sum_[id] = sum_[node.left] + sum_[node.right];
      max_[id] = std::max(max_[node.left], max_[node.right]);
    }
  }

  void Refresh(std::uint32_t id) {
    if (nodes_[id].left != 0) {
      Refresh(nodes_[id].left);
      Refresh(nodes_[id].right);
    }
    Summarise(id);
  }

  std::vector<Eigen::Vector3d> points_;  // in tree order
  std::vector<Node> nodes_;
  std::vector<double> closest_;  // squared distance to the nearest centre, tree order
  std::vector<double> sum_, max_;
};

}  // namespace

std::vector<Eigen::Vector3d> KMeansPlusPlusCenters(const std::vector<Eigen::Vector3d>& points,
                                                   std::size_t k, std::mt19937_64& rng) {
  PlusPlusTree tree(points);
  std::vector<Eigen::Vector3d> centers;
  centers.reserve(k);
  centers.push_back(points[UniformBelow(rng, points.size())]);
  tree.Start(centers.back());
  // scikit-learn's n_local_trials = 2 + int(np.log(n_clusters)).
  const std::size_t trials = 2 + static_cast<std::size_t>(std::log(k));
  std::vector<Eigen::Vector3d> candidates(trials);
  std::vector<double> potentials(trials);
  while (centers.size() < k) {
    const double total = tree.Potential();
    for (auto& c : candidates) c = tree.Sample(UniformUnit(rng) * total);
    // One task per candidate, each summing sequentially: the same for any thread count.
    parallel::ParallelForEach(
        0, trials, [&](std::size_t t) { potentials[t] = tree.PotentialWith(candidates[t]); });
    const auto best = std::min_element(potentials.begin(), potentials.end()) - potentials.begin();
    centers.push_back(candidates[static_cast<std::size_t>(best)]);
    tree.Add(centers.back());
  }
  return centers;
}

std::vector<Eigen::Vector3d> RandomCenters(const std::vector<Eigen::Vector3d>& points,
                                           std::size_t k, std::mt19937_64& rng) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0U);
  std::vector<Eigen::Vector3d> centers(k);
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + UniformBelow(rng, order.size() - i);
    std::swap(order[i], order[j]);
    centers[i] = points[order[i]];
  }
  return centers;
}

}  // namespace lidarclust::detail
