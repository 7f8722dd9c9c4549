#include "lidarclust/core/nearest_tree.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/radix_sort.hpp"

namespace lidarclust::detail {
namespace {

constexpr int kLeaf = 16;
constexpr int kMortonBits = 21;  // per axis: a 63-bit code
constexpr std::size_t kGrainLeaves = 32;
constexpr float kInf = std::numeric_limits<float>::infinity();

using Lanes = Eigen::Array<float, kLeaf, 1>;

struct Box {
  std::array<float, 3> lo{kInf, kInf, kInf};
  std::array<float, 3> hi{-kInf, -kInf, -kInf};
};

// Squared distance between two boxes (0 when they overlap).
float BoxDistance2(const Box& a, const Box& b) {
  float d2 = 0.0F;
  for (int k = 0; k < 3; ++k) {
    const float gap = std::max(std::max(b.lo[k] - a.hi[k], a.lo[k] - b.hi[k]), 0.0F);
    d2 += gap * gap;
  }
  return d2;
}

// A node of the tree: its points are [begin, end) of the tree's arrays; a leaf has no children.
struct Node {
  Box box;
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
  std::int32_t left = -1;
  std::int32_t right = -1;
};

// The subset's points reordered so that every node's points are contiguous (structure of
// arrays); position maps them back to the subset. nodes[0] is the root.
struct RadixTree {
  std::array<std::vector<float>, 3> xyz;
  std::vector<std::uint32_t> position;
  std::vector<Node> nodes;
  std::vector<std::uint32_t> leaves;  // node index of every leaf, in point order
};

// Spreads the low 21 bits of v to every third bit (bit i goes to bit 3i).
std::uint64_t Spread3(std::uint64_t v) {
  v &= 0x1FFFFF;
  v = (v | (v << 32)) & 0x1F00000000FFFFULL;
  v = (v | (v << 16)) & 0x1F0000FF0000FFULL;
  v = (v | (v << 8)) & 0x100F00F00F00F00FULL;
  v = (v | (v << 4)) & 0x10C30C30C30C30C3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

// Morton codes (21 bits per axis, cubic cells over the subset's bounds), sorted with the
// subset positions they came from.
std::vector<detail::KeyValue> SortedMortonCodes(const PointCloud& cloud, const Indices& subset) {
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (const auto index : subset) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<double>(cloud.points[index][a]));
      hi[a] = std::max(hi[a], static_cast<double>(cloud.points[index][a]));
    }
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = extent > 0.0 ? ((1 << kMortonBits) - 1) / extent : 0.0;
  std::vector<detail::KeyValue> items(subset.size());
  for (std::size_t i = 0; i < subset.size(); ++i) {
    const Point3f& p = cloud.points[subset[i]];
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      code |= Spread3(static_cast<std::uint64_t>((p[a] - lo[a]) * scale)) << a;
    }
    items[i] = {code, static_cast<std::uint32_t>(i)};
  }
  detail::RadixSortByKey(items, 3 * kMortonBits);
  return items;
}

// A binary radix tree over the sorted codes (Karras 2012): a node splits where the highest
// differing bit of its codes flips, i.e. at a cell boundary of the implicit octree, found by
// binary search; equal codes are split by count. Boxes are then tightened bottom-up.
RadixTree BuildTree(const PointCloud& cloud, const Indices& subset) {
  const std::vector<detail::KeyValue> items = SortedMortonCodes(cloud, subset);
  const auto n = static_cast<std::uint32_t>(items.size());
  RadixTree t;
  for (auto& coordinate : t.xyz) coordinate.resize(n);
  t.position.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const Point3f& p = cloud.points[subset[items[k].value]];
    for (int a = 0; a < 3; ++a) t.xyz[a][k] = p[a];
    t.position[k] = items[k].value;
  }
  t.nodes.reserve(2 * (n / kLeaf + 1));
  t.nodes.push_back({Box{}, 0, n, -1, -1});
  std::vector<std::uint32_t> pending{0};
  while (!pending.empty()) {
    const std::uint32_t id = pending.back();
    pending.pop_back();
    const std::uint32_t begin = t.nodes[id].begin;
    const std::uint32_t end = t.nodes[id].end;
    if (end - begin <= static_cast<std::uint32_t>(kLeaf)) {
      t.leaves.push_back(id);
      continue;
    }
    const std::uint64_t differ = items[begin].key ^ items[end - 1].key;
    std::uint32_t middle = begin + (end - begin) / 2;
    if (differ != 0) {
      const std::uint64_t bit = std::uint64_t{1} << (63 - std::countl_zero(differ));
      middle = static_cast<std::uint32_t>(
          std::partition_point(
              items.begin() + begin, items.begin() + end,
              [bit](const detail::KeyValue& item) { return (item.key & bit) == 0; }) -
          items.begin());
    }
    const auto left = static_cast<std::int32_t>(t.nodes.size());
    t.nodes.push_back({Box{}, begin, middle, -1, -1});
    t.nodes.push_back({Box{}, middle, end, -1, -1});
    t.nodes[id].left = left;
    t.nodes[id].right = left + 1;
    pending.push_back(static_cast<std::uint32_t>(left + 1));
    pending.push_back(static_cast<std::uint32_t>(left));
  }
  // Children come after their parent, so one backward pass tightens every box.
  for (std::size_t id = t.nodes.size(); id-- > 0;) {
    Node& node = t.nodes[id];
    if (node.left < 0) {
      for (std::uint32_t k = node.begin; k < node.end; ++k) {
        for (int a = 0; a < 3; ++a) {
          node.box.lo[a] = std::min(node.box.lo[a], t.xyz[a][k]);
          node.box.hi[a] = std::max(node.box.hi[a], t.xyz[a][k]);
        }
      }
    } else {
      const Box& l = t.nodes[static_cast<std::size_t>(node.left)].box;
      const Box& r = t.nodes[static_cast<std::size_t>(node.right)].box;
      for (int a = 0; a < 3; ++a) {
        node.box.lo[a] = std::min(l.lo[a], r.lo[a]);
        node.box.hi[a] = std::max(l.hi[a], r.hi[a]);
      }
    }
  }
  return t;
}

// The points of one leaf in lanes; unused lanes hold +inf.
struct Query {
  std::array<Lanes, 3> xyz;
  int count = 0;
};

// Lowers best (squared distances of the query's points) by the points of a node, every query
// lane at once; in the query's own leaf, a point is not its own neighbour.
void Scan(const RadixTree& t, const Query& q, const Node& node, bool own, Lanes& best) {
  for (std::uint32_t c = node.begin; c < node.end; ++c) {
    Lanes d2 = (q.xyz[0] - t.xyz[0][c]).square() + (q.xyz[1] - t.xyz[1][c]).square() +
               (q.xyz[2] - t.xyz[2][c]).square();
    if (own) d2[static_cast<Eigen::Index>(c - node.begin)] = kInf;
    best = best.min(d2);
  }
}

// True when some point of the query may have a nearer neighbour in the box than its best.
bool AnyLaneCloser(const Query& q, const Box& box, const Lanes& best) {
  Lanes gap2 = Lanes::Zero();
  for (int a = 0; a < 3; ++a) {
    gap2 += (box.lo[a] - q.xyz[a]).max(q.xyz[a] - box.hi[a]).max(0.0F).square();
  }
  return (gap2 < best).any();
}

// Squared nearest-other distances of the points of one leaf.
Lanes SearchLeaf(const RadixTree& t, std::uint32_t leaf_id) {
  const Node& leaf = t.nodes[leaf_id];
  Query q;
  q.count = static_cast<int>(leaf.end - leaf.begin);
  for (int a = 0; a < 3; ++a) {
    q.xyz[a] = Lanes::Constant(kInf);
    for (int k = 0; k < q.count; ++k)
      q.xyz[a][k] = t.xyz[a][leaf.begin + static_cast<std::uint32_t>(k)];
  }
  Lanes best = Lanes::Constant(kInf);
  Scan(t, q, leaf, true, best);
  float bound = best.head(q.count).maxCoeff();
  struct Entry {
    std::uint32_t node;
    float distance2;
  };
  // Depth-first with at most one pending sibling per level: the depth is at most 63 code bits
  // plus 32 count splits of equal codes.
  std::array<Entry, 128> stack{};
  std::size_t top = 0;
  stack[top++] = {0, 0.0F};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.distance2 >= bound || e.node == leaf_id) continue;
    const Node& node = t.nodes[e.node];
    if (node.left < 0) {
      if (!AnyLaneCloser(q, node.box, best)) continue;
      Scan(t, q, node, false, best);
      bound = best.head(q.count).maxCoeff();
      continue;
    }
    // Push the farther child first, so that the nearer one is searched first.
    Entry near{static_cast<std::uint32_t>(node.left),
               BoxDistance2(leaf.box, t.nodes[node.left].box)};
    Entry far{static_cast<std::uint32_t>(node.right),
              BoxDistance2(leaf.box, t.nodes[node.right].box)};
    if (far.distance2 < near.distance2) std::swap(near, far);
    if (far.distance2 < bound) stack[top++] = far;
    if (near.distance2 < bound) stack[top++] = near;
  }
  return best;
}

}  // namespace

std::vector<float> AllNearestDistances(const PointCloud& cloud, const Indices& subset) {
  const std::size_t n = subset.size();
  std::vector<float> distances(n, kInf);
  if (n < 2) return distances;
  const RadixTree tree = BuildTree(cloud, subset);
  // Each leaf writes only its own points, so the result does not depend on the partition.
  parallel::ParallelFor(0, tree.leaves.size(), kGrainLeaves, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k != hi; ++k) {
      const Node& leaf = tree.nodes[tree.leaves[k]];
      const Lanes best = SearchLeaf(tree, tree.leaves[k]);
      for (std::uint32_t i = leaf.begin; i < leaf.end; ++i) {
        distances[tree.position[i]] = std::sqrt(best[static_cast<Eigen::Index>(i - leaf.begin)]);
      }
    }
  });
  return distances;
}

}  // namespace lidarclust::detail
