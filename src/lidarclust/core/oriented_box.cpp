#include "lidarclust/core/oriented_box.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <emmintrin.h>

#include "lidarclust/core/sse_point.hpp"

namespace lidarclust {
namespace {

using Vec2 = Eigen::Vector2d;

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The hull's sort runs on one uint64 per point, x's bits then y's, each float mapped to a
// uint32 of the same order (negative floats: all bits flipped; others: the sign bit set): a
// sort of integers instead of a comparator on pairs of doubles, about half of the work of
// the box fit before. The doubles are made from the floats after the sort.
std::uint32_t OrderKey(float f) {
  const auto bits = std::bit_cast<std::uint32_t>(f);
  return (bits & 0x80000000U) != 0 ? ~bits : bits | 0x80000000U;
}

float FromOrderKey(std::uint32_t key) {
  return std::bit_cast<float>((key & 0x80000000U) != 0 ? key & 0x7FFFFFFFU : ~key);
}

std::uint64_t PackKey(const Point3f& p) {
  return (static_cast<std::uint64_t>(OrderKey(p.x())) << 32U) | OrderKey(p.y());
}

Vec2 Centered(const Point3f& p, const Vec2& mean) { return p.head<2>().cast<double>() - mean; }

bool LessXY(const Vec2& a, const Vec2& b) {
  return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
}

// Buffers reused by the fits of one thread: no fresh allocation per cluster.
struct HullScratch {
  std::vector<std::uint64_t> keys;
  std::vector<std::uint64_t> buffer;
  std::vector<Vec2> sorted;
};

HullScratch& Scratch() {
  thread_local HullScratch scratch;
  return scratch;
}

// The sort keys of the points that may be hull vertices. Akl-Toussaint heuristic with eight
// directions: the points extreme in x, y, x + y and x - y (the first extreme in point order; x
// and y exact, the sums in float) make an octagon inside the hull, so a point strictly left of
// every edge of it is strictly inside the hull and cannot be a vertex. A dense cluster
// keeps only a few points for the sort; on KITTI 000008 (70,529 clustered points) about 5.8 times
// fewer keys reach the sort than with the quadrilateral of the x and y extremes (callgrind's
// counts of the radix sort's histogram loop).
void CandidateKeys(std::span<const Point3f> points, const Vec2& mean,
                   std::vector<std::uint64_t>& keys) {
  keys.clear();
  if (points.size() < 8) {
    for (const Point3f& p : points) keys.push_back(PackKey(p));
    return;
  }
  // Counter-clockwise: min x, min x + y, min y, max x - y, max x, max x + y, max y, min x - y.
  // Found in float on the points as they are: a corner only needs to be a point of the cluster
  // (a point strictly left of every edge of a closed polygon of cluster points winds inside it,
  // hence strictly inside the hull, whichever points are its corners), so the rounding of the
  // sums can pick a nearly extreme point but never makes the filter drop a vertex.
  // One SSE2 vector per point, (x, y, x + y, x - y) (x + 0 is x, x + -y is x - y), and its
  // running maximum and minimum with the index of the first point reaching each (strict
  // compares). The points are finite (the caller's check), so no NaN reaches a compare.
  const __m128 negate_lane_3 = _mm_castsi128_ps(_mm_set_epi32(INT32_MIN, 0, 0, 0));
  __m128 high = _mm_set1_ps(-std::numeric_limits<float>::infinity());
  __m128 low = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128i high_index = _mm_setzero_si128();
  __m128i low_index = _mm_setzero_si128();
  __m128i index = _mm_setzero_si128();
  const __m128i one = _mm_set1_epi32(1);
  const auto select = [](__m128 mask, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
  };
  for (const Point3f& p : points) {
    const __m128 xy = detail::LoadXy(p);
    const __m128 value =
        _mm_add_ps(_mm_shuffle_ps(xy, xy, _MM_SHUFFLE(0, 0, 1, 0)),
                   _mm_xor_ps(_mm_shuffle_ps(xy, xy, _MM_SHUFFLE(1, 1, 2, 2)), negate_lane_3));
    const __m128 above = _mm_cmpgt_ps(value, high);
    const __m128 below = _mm_cmplt_ps(value, low);
    high = select(above, value, high);
    low = select(below, value, low);
    high_index =
        _mm_castps_si128(select(above, _mm_castsi128_ps(index), _mm_castsi128_ps(high_index)));
    low_index =
        _mm_castps_si128(select(below, _mm_castsi128_ps(index), _mm_castsi128_ps(low_index)));
    index = _mm_add_epi32(index, one);
  }
  alignas(16) std::array<std::uint32_t, 4> high_at{};
  alignas(16) std::array<std::uint32_t, 4> low_at{};
  _mm_store_si128(reinterpret_cast<__m128i*>(high_at.data()), high_index);
  _mm_store_si128(reinterpret_cast<__m128i*>(low_at.data()), low_index);
  // Lanes 0 x, 1 y, 2 x + y, 3 x - y, in the octagon's order.
  const std::array<std::size_t, 8> extreme{low_at[0],  low_at[2],  low_at[1],  high_at[3],
                                           high_at[0], high_at[2], high_at[1], low_at[3]};
  std::array<Vec2, 8> corner;
  for (std::size_t k = 0; k < 8; ++k) corner[k] = Centered(points[extreme[k]], mean);
  // The octagon's corners without repeats (several directions often share one point): a
  // zero-length edge would hold every point on its line.
  std::array<Vec2, 8> vertex;
  std::size_t m = 0;
  for (std::size_t k = 0; k < 8; ++k) {
    if (m == 0 || corner[k] != vertex[m - 1]) vertex[m++] = corner[k];
  }
  while (m > 1 && vertex[m - 1] == vertex[0]) --m;
  if (m < 3) {
    for (const Point3f& p : points) keys.push_back(PackKey(p));
    return;
  }
  // Each edge as a half-plane normal . p > offset (the normal: the edge turned +90 degrees),
  // with a margin above the rounding error of the test (a few ulps of its terms): a point within
  // the margin is kept, which can only keep a non-vertex, never drop a vertex. Tested two points
  // at a time in SSE2 doubles (two products, a sum and a compare per edge, every edge: no branch
  // per edge); an odd last point fills both lanes.
  const double reach = std::max({std::abs(corner[0].x()), std::abs(corner[4].x()),
                                 std::abs(corner[2].y()), std::abs(corner[6].y())});
  __m128d normal_x[8];  // (C arrays: std::array drops the vector type's attributes)
  __m128d normal_y[8];
  __m128d edge_offset[8];
  for (std::size_t k = 0; k < m; ++k) {
    const Vec2 edge = vertex[k + 1 == m ? 0 : k + 1] - vertex[k];
    const Vec2 normal(-edge.y(), edge.x());
    const double margin =
        16.0 * std::numeric_limits<double>::epsilon() * (normal.cwiseAbs().sum() * reach);
    normal_x[k] = _mm_set1_pd(normal.x());
    normal_y[k] = _mm_set1_pd(normal.y());
    edge_offset[k] = _mm_set1_pd(normal.dot(vertex[k]) + margin);
  }
  const __m128d mean_x = _mm_set1_pd(mean.x());
  const __m128d mean_y = _mm_set1_pd(mean.y());
  // Bit 0 (bit 1) set when p0 (p1) is not strictly inside.
  const auto outside_bits = [&](const Point3f& p0, const Point3f& p1) {
    const __m128d x = _mm_sub_pd(_mm_set_pd(p1.x(), p0.x()), mean_x);
    const __m128d y = _mm_sub_pd(_mm_set_pd(p1.y(), p0.y()), mean_y);
    __m128d outside = _mm_setzero_pd();
    for (std::size_t k = 0; k < m; ++k) {
      const __m128d along = _mm_add_pd(_mm_mul_pd(normal_x[k], x), _mm_mul_pd(normal_y[k], y));
      outside = _mm_or_pd(outside, _mm_cmple_pd(along, edge_offset[k]));
    }
    return _mm_movemask_pd(outside);
  };
  std::size_t i = 0;
  for (; i + 2 <= points.size(); i += 2) {
    const int bits = outside_bits(points[i], points[i + 1]);
    if ((bits & 1) != 0) keys.push_back(PackKey(points[i]));
    if ((bits & 2) != 0) keys.push_back(PackKey(points[i + 1]));
  }
  if (i < points.size() && (outside_bits(points[i], points[i]) & 1) != 0) {
    keys.push_back(PackKey(points[i]));
  }
}

// Sorts the keys: a least-significant-digit radix sort of 8-bit digits, the digits that all keys
// share skipped (a cluster's points share the sign, exponent and leading mantissa bits); small
// inputs by std::sort.
void RadixSort(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& buffer) {
  constexpr std::size_t kMinRadix = 64;
  const std::size_t n = keys.size();
  if (n < kMinRadix) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  std::array<std::array<std::uint32_t, 256>, 8> count{};
  for (const std::uint64_t key : keys) {
    for (std::size_t d = 0; d < 8; ++d) ++count[d][(key >> (8 * d)) & 0xFFU];
  }
  buffer.resize(n);
  for (std::size_t d = 0; d < 8; ++d) {
    const unsigned shift = 8 * d;
    if (count[d][(keys[0] >> shift) & 0xFFU] == n) continue;  // one digit value: order kept
    std::uint32_t offset = 0;
    for (std::uint32_t& c : count[d]) {
      const std::uint32_t here = c;
      c = offset;
      offset += here;
    }
    for (const std::uint64_t key : keys) buffer[count[d][(key >> shift) & 0xFFU]++] = key;
    keys.swap(buffer);
  }
}

// The candidates as centred doubles in increasing (x, y), without repeats. The keys' order is
// the floats' (x, y) order; the rounding of the centring can only make neighbours equal, so the
// doubles are almost always in order too: checked, and sorted by doubles in the rare case not.
void SortedCandidates(std::vector<std::uint64_t>& keys, const Vec2& mean,
                      std::vector<std::uint64_t>& buffer, std::vector<Vec2>& sorted) {
  RadixSort(keys, buffer);
  sorted.resize(keys.size());
  bool in_order = true;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Point3f p(FromOrderKey(static_cast<std::uint32_t>(keys[i] >> 32U)),
                    FromOrderKey(static_cast<std::uint32_t>(keys[i])), 0.0F);
    sorted[i] = Centered(p, mean);
    if (i > 0 && LessXY(sorted[i], sorted[i - 1])) in_order = false;
  }
  if (!in_order) std::sort(sorted.begin(), sorted.end(), LessXY);
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
}

// Andrew's monotone chain over points sorted by (x, y) without repeats: the convex hull
// counter-clockwise, without collinear points, starting at the lowest (x, y).
std::vector<Vec2> MonotoneChain(const std::vector<Vec2>& points) {
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (auto it = points.rbegin() + 1; it != points.rend(); ++it) {  // upper hull
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], *it) <= 0.0) --k;
    hull[k++] = *it;
  }
  hull.resize(k - 1);  // the last point is the first
  return hull;
}

// A footprint rectangle: axis u (unit), v = u turned +90 degrees, extents along each.
struct Rectangle {
  Vec2 u = Vec2::UnitX();
  double u_min = 0.0;
  double u_max = 0.0;
  double v_min = 0.0;
  double v_max = 0.0;
};

Vec2 Perp(const Vec2& u) { return {-u.y(), u.x()}; }

// Rotating calipers over a counter-clockwise hull of >= 3 vertices: for each edge i, the
// vertices of largest projection on the edge (a), farthest from it (b) and of smallest
// projection on it (c) only move forward as the edge turns, so all edges take O(h) in total.
Rectangle MinAreaRectangle(const std::vector<Vec2>& hull) {
  const std::size_t h = hull.size();
  auto next = [h](std::size_t i) { return i + 1 == h ? 0 : i + 1; };
  Rectangle best;
  double best_area = std::numeric_limits<double>::infinity();
  std::size_t a = 1;
  std::size_t b = 1;
  std::size_t c = 1;
  for (std::size_t i = 0; i < h; ++i) {
    const Vec2 u = (hull[next(i)] - hull[i]).normalized();
    const Vec2 v = Perp(u);
    // Each climb is bounded by h steps: projections on a convex polygon are unimodal.
    auto climb = [&](std::size_t start, auto value) {
      std::size_t j = start;
      for (std::size_t steps = 0; steps < h && value(hull[next(j)]) > value(hull[j]); ++steps) {
        j = next(j);
      }
      return j;
    };
    if (i == 0) a = next(i);
    a = climb(a, [&](const Vec2& p) { return u.dot(p); });
    if (i == 0) b = a;
    b = climb(b, [&](const Vec2& p) { return v.dot(p); });
    if (i == 0) c = b;
    c = climb(c, [&](const Vec2& p) { return -u.dot(p); });
    Rectangle r{u, u.dot(hull[c]), u.dot(hull[a]), v.dot(hull[i]), v.dot(hull[b])};
    const double area = (r.u_max - r.u_min) * (r.v_max - r.v_min);
    if (area < best_area) {
      best_area = area;
      best = r;
    }
  }
  return best;
}

Rectangle SegmentRectangle(const Vec2& p, const Vec2& q) {
  const Vec2 u = (q - p).normalized();
  return {u, u.dot(p), u.dot(q), Perp(u).dot(p), Perp(u).dot(p)};
}

}  // namespace

OrientedBox FitOrientedBox(const std::vector<Point3f>& points) {
  if (points.empty()) throw std::invalid_argument("FitOrientedBox: no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -std::numeric_limits<double>::infinity();
  for (const Point3f& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("FitOrientedBox: a point is not finite");
    mean += p.cast<double>();
    z_min = std::min(z_min, static_cast<double>(p.z()));
    z_max = std::max(z_max, static_cast<double>(p.z()));
  }
  mean /= static_cast<double>(points.size());
  return detail::FitOrientedBoxAbout(points, mean, z_min, z_max);
}

namespace detail {

std::vector<Vec2> FootprintHull(std::span<const Point3f> points, const Vec2& mean_xy) {
  HullScratch& scratch = Scratch();
  CandidateKeys(points, mean_xy, scratch.keys);
  SortedCandidates(scratch.keys, mean_xy, scratch.buffer, scratch.sorted);
  return MonotoneChain(scratch.sorted);
}

OrientedBox FitOrientedBoxAbout(std::span<const Point3f> points, const Eigen::Vector3d& mean,
                                double z_min, double z_max) {
  const std::vector<Vec2> hull = FootprintHull(points, mean.head<2>());
  Rectangle r;  // one distinct point: u = +x, extents 0 about it
  if (hull.size() == 1) {
    r = {Vec2::UnitX(), hull[0].x(), hull[0].x(), hull[0].y(), hull[0].y()};
  } else if (hull.size() == 2) {
    r = SegmentRectangle(hull[0], hull[1]);
  } else {
    r = MinAreaRectangle(hull);
  }
  const Vec2 v = Perp(r.u);
  const Vec2 center =
      mean.head<2>() + r.u * (0.5 * (r.u_min + r.u_max)) + v * (0.5 * (r.v_min + r.v_max));
  double length = r.u_max - r.u_min;
  double width = r.v_max - r.v_min;
  Vec2 axis = r.u;
  if (width > length) {
    std::swap(length, width);
    axis = v;
  }
  double yaw = std::atan2(axis.y(), axis.x());
  if (yaw >= std::numbers::pi / 2) yaw -= std::numbers::pi;
  if (yaw < -std::numbers::pi / 2) yaw += std::numbers::pi;
  OrientedBox box;
  box.center_m = Point3f(static_cast<float>(center.x()), static_cast<float>(center.y()),
                         static_cast<float>(0.5 * (z_min + z_max)));
  box.size_m = Point3f(static_cast<float>(length), static_cast<float>(width),
                       static_cast<float>(z_max - z_min));
  box.yaw_rad = static_cast<float>(yaw);
  return box;
}

}  // namespace detail
}  // namespace lidarclust
