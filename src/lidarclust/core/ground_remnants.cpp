#include "lidarclust/core/ground_remnants.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include <emmintrin.h>

#include "lidarclust/core/cell_nearest.hpp"
#include "lidarclust/core/column_bits.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust {
namespace {

// floor(v) as an integer, without a libm call (SSE2 has no rounding instruction); |v| < 2^62.
inline std::int64_t FloorToInt(double v) {
  const auto i = static_cast<std::int64_t>(v);
  return i - (static_cast<double>(i) > v ? 1 : 0);
}
// Margin on the height filter, metres.
constexpr float kHeightSlackM = 1e-3F;
// Height-map squares at most (beyond it, no height filter: every clustered point is indexed).
constexpr std::int64_t kMaxSquares = std::int64_t{1} << 24;

// The maximum over the 3 x 3 squares around each square of a rows x stride map (clipped to
// it), taken along y, then along x (a maximum is exact in any order).
template <class T>
std::vector<T> Dilate3x3(const std::vector<T>& map, std::int64_t rows, std::int64_t stride) {
  const auto at = [stride](std::int64_t x, std::int64_t y) {
    return static_cast<std::size_t>(x * stride + y);
  };
  std::vector<T> along_y(map.size());
  for (std::int64_t x = 0; x < rows; ++x) {
    for (std::int64_t y = 0; y < stride; ++y) {
      T m = map[at(x, y)];
      if (y > 0) m = std::max(m, map[at(x, y - 1)]);
      if (y + 1 < stride) m = std::max(m, map[at(x, y + 1)]);
      along_y[at(x, y)] = m;
    }
  }
  std::vector<T> out(map.size());
  for (std::int64_t x = 0; x < rows; ++x) {
    for (std::int64_t y = 0; y < stride; ++y) {
      T m = along_y[at(x, y)];
      if (x > 0) m = std::max(m, along_y[at(x - 1, y)]);
      if (x + 1 < rows) m = std::max(m, along_y[at(x + 1, y)]);
      out[at(x, y)] = m;
    }
  }
  return out;
}

}  // namespace

void GroundRemnantParams::Validate() const {
  if (!(radius_m > 0.0F) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("radius_m: must be a finite distance > 0 m");
  }
  if (!std::isfinite(raised_radius_m) ||
      (raised_radius_m != 0.0F && !(raised_radius_m >= radius_m))) {
    throw std::invalid_argument(
        "raised_radius_m: must be 0 (off) or a finite distance >= radius_m");
  }
  if (!(raised_height_m >= 0.0F) || !std::isfinite(raised_height_m)) {
    throw std::invalid_argument("raised_height_m: must be a finite height >= 0 m");
  }
  if (!(raised_min_range_m >= 0.0F) || !std::isfinite(raised_min_range_m)) {
    throw std::invalid_argument("raised_min_range_m: must be a finite distance >= 0 m");
  }
}

void AttachGroundRemnants(const PointCloud& cloud, const GroundRemnantParams& params,
                          Labels& labels) {
  params.Validate();
  if (labels.size() != cloud.size()) {
    throw std::invalid_argument("labels: " + std::to_string(labels.size()) +
                                " labels for a cloud of " + std::to_string(cloud.size()) +
                                " points");
  }
  // One pass over the labels: the finite ground points with their x, y bounds, and the finite
  // clustered points (filtered by height below, once the ground map is known), written into
  // buffers left uninitialised (every slot read is written first).
  const std::size_t n = labels.size();
  const auto ground_buffer = std::make_unique_for_overwrite<std::uint32_t[]>(n);
  const auto clustered_buffer = std::make_unique_for_overwrite<std::uint32_t[]>(n);
  std::size_t ground_count = 0;
  std::size_t clustered_count = 0;
  float low_f[2] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
  float high_f[2] = {-low_f[0], -low_f[1]};
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::int32_t label = labels[i];
    const Point3f& p = cloud.points[i];
    // v * 0 is +-0 for a finite v and NaN otherwise: one comparison for the three isfinite.
    const auto finite = [&p] { return p.x() * 0.0F + p.y() * 0.0F + p.z() * 0.0F == 0.0F; };
    if (label == kGround) {
      if (!finite()) continue;
      ground_buffer[ground_count++] = i;
      low_f[0] = std::min(low_f[0], p.x());
      high_f[0] = std::max(high_f[0], p.x());
      low_f[1] = std::min(low_f[1], p.y());
      high_f[1] = std::max(high_f[1], p.y());
    } else if (label >= 0 && finite()) {
      clustered_buffer[clustered_count++] = i;
    }
  }
  const std::span<const std::uint32_t> ground(ground_buffer.get(), ground_count);
  if (ground.empty()) return;
  // The highest ground point per square of side map_side (> radius): a clustered point can be
  // closer than the radius to a ground point only when it lies less than the radius above the
  // highest ground point of the 3 x 3 squares around its own. Only those few (tyres, sills, low
  // bumpers; not the bodies and walls above them) are searched.
  const float search_radius = std::max(params.radius_m, params.raised_radius_m);
  const double map_side = std::max(1.0, 1.01 * static_cast<double>(search_radius));
  // (The extremes of the floats, widened: the same as those of the widened floats.)
  const double low[2] = {low_f[0], low_f[1]};
  const double high[2] = {high_f[0], high_f[1]};
  const double inverse_map_side = 1.0 / map_side;
  const double squares_x = std::floor((high[0] - low[0]) / map_side) + 1.0;
  const double squares_y = std::floor((high[1] - low[1]) / map_side) + 1.0;
  // The map has a border of one square, so that the 3 x 3 maximum below is defined for every
  // square within one of the ground's.
  const bool mapped = (squares_x + 2.0) * (squares_y + 2.0) <= static_cast<double>(kMaxSquares);
  const auto mx = static_cast<std::int64_t>(mapped ? squares_x : 0.0);
  const auto my = static_cast<std::int64_t>(mapped ? squares_y : 0.0);
  const std::int64_t stride = my + 2;
  const auto map_index = [&](std::int64_t sx, std::int64_t sy) {
    return static_cast<std::size_t>((sx + 1) * stride + sy + 1);
  };
  // top3: the highest ground point of the 3 x 3 squares around each square of the bordered map.
  // Each ground point's square is kept for the search below.
  std::vector<float> top3;
  std::vector<float> negated_bottom3;  // minus the lowest ground point of the 3 x 3 squares
  std::vector<std::uint32_t> ground_square(mapped ? ground.size() : 0);
  const std::int64_t rows = mx + 2;
  if (mapped) {
    std::vector<float> top(static_cast<std::size_t>(rows * stride),
                           -std::numeric_limits<float>::infinity());
    std::vector<float> negated_bottom(params.raised_radius_m > 0.0F ? top.size() : 0,
                                      -std::numeric_limits<float>::infinity());
    // A scan's ground points come ring by ring, dozens in a row in one square: the extremes of
    // each run of one square are kept in registers and written once (a maximum is exact in any
    // order), not read back from the store of the point before.
    std::size_t run_square = 0;  // square 0 is in the border, which no ground point is in
    float run_top = -std::numeric_limits<float>::infinity();
    float run_negated_bottom = -std::numeric_limits<float>::infinity();
    const auto end_run = [&] {
      top[run_square] = std::max(top[run_square], run_top);
      if (!negated_bottom.empty()) {
        negated_bottom[run_square] = std::max(negated_bottom[run_square], run_negated_bottom);
      }
    };
    for (std::size_t g = 0; g < ground.size(); ++g) {
      const Point3f& p = cloud.points[ground[g]];
      // A ground point lies at or above the map's low corner: the truncation is the floor.
      const auto ground_square_of = [&](int a) {
        return static_cast<std::int64_t>((static_cast<double>(p[a]) - low[a]) * inverse_map_side);
      };
      const std::size_t s = map_index(ground_square_of(0), ground_square_of(1));
      ground_square[g] = static_cast<std::uint32_t>(s);
      if (s != run_square) {
        end_run();
        run_square = s;
        run_top = p.z();
        run_negated_bottom = -p.z();
      } else {
        run_top = std::max(run_top, p.z());
        run_negated_bottom = std::max(run_negated_bottom, -p.z());
      }
    }
    end_run();
    top3 = Dilate3x3(top, rows, stride);
    if (!negated_bottom.empty()) negated_bottom3 = Dilate3x3(negated_bottom, rows, stride);
  }
  // Squares holding a clustered point low enough to be searched.
  std::vector<std::uint8_t> has_clustered(mapped ? static_cast<std::size_t>(rows * stride) : 0, 0);
  // The square of coordinate v along axis a when it lies within one square of the map's
  // (-1 .. squares), else -2: the truncation is the floor at v >= 0, and floor(v) = -1 for
  // v in [-1, 0).
  const auto near_square = [&](float v, int a, std::int64_t last) -> std::int64_t {
    const double t = (static_cast<double>(v) - low[a]) * inverse_map_side;
    if (!(t >= -1.0) || !(t < static_cast<double>(last + 1))) return -2;
    return t >= 0.0 ? static_cast<std::int64_t>(t) : -1;
  };
  // A clustered point in square s is searched when it lies less than the radius above the
  // highest ground point of the 3 x 3 squares around s (the slack covers the float rounding of
  // the distance test below); its square is then marked.
  const float height_limit = search_radius + kHeightSlackM;
  const auto low_in_square = [&](const Point3f& q, std::size_t s) {
    if (!(q.z() < top3[s] + height_limit)) return false;
    has_clustered[s] = 1;
    return true;
  };
  const auto low_enough = [&](const Point3f& q) {
    if (!mapped) return true;
    const std::int64_t sx = near_square(q.x(), 0, mx);
    const std::int64_t sy = near_square(q.y(), 1, my);
    if (sx < -1 || sy < -1) return false;  // no ground square within one
    return low_in_square(q, map_index(sx, sy));
  };
  // The low clustered points (in increasing index order, finite) with their bounds, for a grid
  // built without checking them again.
  Indices clustered;
  clustered.reserve(clustered_count);
  detail::PointBounds bounds;
  bounds.min.fill(std::numeric_limits<float>::infinity());
  bounds.max.fill(-std::numeric_limits<float>::infinity());
  const auto keep = [&](std::uint32_t i) {
    const Point3f& q = cloud.points[i];
    clustered.push_back(i);
    for (int a = 0; a < 3; ++a) {
      bounds.min[a] = std::min(bounds.min[a], q[a]);
      bounds.max[a] = std::max(bounds.max[a], q[a]);
    }
  };
  std::size_t c = 0;
  // Four points at a time in SSE2 floats where the bordered map is at most 4096 squares along
  // each axis. The float t = (v - low) * (1 / side) is then within 7.4e-4 squares of the exact
  // one (three roundings of relative error 2^-24, |t| <= 4096 where the range test passes),
  // and a ground point within the search radius of a clustered point is less than
  // 1 / 1.01 = 0.9901 squares from it along each axis (side >= 1.01 x radius): the float square
  // is still within one of the ground point's square (found in double), which is all the
  // height test and the marks below need. (Either path may keep a few more points near a
  // square's edge; a kept point only enters the search, whose answer is the nearest.)
  if (mapped && rows <= 4096 && stride <= 4096) {
    const __m128 low_x = _mm_set1_ps(low_f[0]);
    const __m128 low_y = _mm_set1_ps(low_f[1]);
    const __m128 inverse = _mm_set1_ps(static_cast<float>(inverse_map_side));
    const __m128 one = _mm_set1_ps(1.0F);
    const __m128 minus_one = _mm_set1_ps(-1.0F);
    const __m128 end_x = _mm_set1_ps(static_cast<float>(mx + 1));
    const __m128 end_y = _mm_set1_ps(static_cast<float>(my + 1));
    const __m128 stride_f = _mm_set1_ps(static_cast<float>(stride));
    // floor(t) for t >= -1: the truncation, less one where t < 0 (t in [-1, 0)).
    const auto floor_of = [&](__m128 t) {
      const __m128 truncated = _mm_cvtepi32_ps(_mm_cvttps_epi32(t));
      return _mm_sub_ps(truncated, _mm_and_ps(_mm_cmplt_ps(t, truncated), one));
    };
    alignas(16) std::int32_t square[4];
    for (; c + 4 <= clustered_count; c += 4) {
      const Point3f& q0 = cloud.points[clustered_buffer[c]];
      const Point3f& q1 = cloud.points[clustered_buffer[c + 1]];
      const Point3f& q2 = cloud.points[clustered_buffer[c + 2]];
      const Point3f& q3 = cloud.points[clustered_buffer[c + 3]];
      const __m128 tx =
          _mm_mul_ps(_mm_sub_ps(_mm_set_ps(q3.x(), q2.x(), q1.x(), q0.x()), low_x), inverse);
      const __m128 ty =
          _mm_mul_ps(_mm_sub_ps(_mm_set_ps(q3.y(), q2.y(), q1.y(), q0.y()), low_y), inverse);
      // Within one square of the map's (-1 .. squares) along both axes.
      const __m128 near =
          _mm_and_ps(_mm_and_ps(_mm_cmpge_ps(tx, minus_one), _mm_cmplt_ps(tx, end_x)),
                     _mm_and_ps(_mm_cmpge_ps(ty, minus_one), _mm_cmplt_ps(ty, end_y)));
      // map_index: (sx + 1) * stride + sy + 1, exact in float (below 2^24).
      const __m128i index = _mm_cvttps_epi32(_mm_add_ps(
          _mm_mul_ps(_mm_add_ps(floor_of(tx), one), stride_f), _mm_add_ps(floor_of(ty), one)));
      _mm_store_si128(reinterpret_cast<__m128i*>(square),
                      _mm_or_si128(_mm_and_si128(_mm_castps_si128(near), index),
                                   _mm_andnot_si128(_mm_castps_si128(near), _mm_set1_epi32(-1))));
      const Point3f* lane[4] = {&q0, &q1, &q2, &q3};
      for (int l = 0; l < 4; ++l) {
        if (square[l] >= 0 && low_in_square(*lane[l], static_cast<std::size_t>(square[l]))) {
          keep(clustered_buffer[c + static_cast<std::size_t>(l)]);
        }
      }
    }
  }
  for (; c < clustered_count; ++c) {
    if (low_enough(cloud.points[clustered_buffer[c]])) keep(clustered_buffer[c]);
  }
  if (clustered.empty()) return;
  // Cells of side radius (or half the raised radius, when that is larger): every clustered point
  // closer than radius_m lies in the 3 x 3 x 3 cells around the ground point's cell, and every
  // one closer than raised_radius_m in the 5 x 5 x 5 cells (3 x 3 x 3 when it fits in one cell).
  // A hair over the radius, so that rounding never hides a point.
  const double side = std::max(params.radius_m, 0.5F * params.raised_radius_m) * (1.0 + 1e-6);
  const int raised_reach = static_cast<double>(params.raised_radius_m) > side ? 2 : 1;
  const detail::CellGrid grid =
      detail::BuildCellGridOfChecked(cloud, std::move(clustered), bounds, side, "radius_m");
  if (grid.CellCount() == 0) return;
  // The occupied columns as bits, and the columns within reach of one: most ground points near
  // a cluster's square are still farther than a column from every clustered column and are
  // rejected by one bit test.
  const std::int64_t nx = grid.extent[0];
  const std::int64_t ny = grid.extent[1];
  const detail::ColumnBits column_bits(grid);
  const detail::ReachBits near_base(grid, 1);
  const detail::ReachBits near_raised(grid, raised_reach);
  const auto near_column = [&](std::int64_t cx, std::int64_t cy, int reach) {
    const detail::ReachBits& near = reach == 1 ? near_base : near_raised;
    return !near.Usable() || near.Near(cx, cy);
  };
  const float base_radius_sq = params.radius_m * params.radius_m;
  const float raised_radius_sq = params.raised_radius_m * params.raised_radius_m;
  const float raised_min_range_sq = params.raised_min_range_m * params.raised_min_range_m;
  const double inverse_side = 1.0 / side;
  // A ground point closer than the radius to a clustered point lies within one square of it.
  const std::vector<std::uint8_t> near_clustered =
      mapped ? Dilate3x3(has_clustered, rows, stride) : std::vector<std::uint8_t>{};
  // The search per ground cell: the clustered points of the cells within reach of the cell
  // gathered once into a contiguous buffer, then every ground point of a run of consecutive
  // ground points in the same cell (a scan's ground points come ring by ring, a few per cell in
  // a row) compared with the whole buffer (every clustered point closer than the radius lies in
  // it; the answer, nearest with ties to the smaller index, does not depend on the order).
  detail::NearestBuffer buffer(grid.PointCount());
  std::int64_t buffer_cell[3] = {0, 0, 0};
  int buffer_reach = 0;  // 0: nothing gathered yet
  // A column's cells within reach in z are consecutive, and so are their points: one copy.
  const auto gather_column = [&](std::uint32_t k, std::int64_t cz, int reach) {
    std::uint32_t c = grid.column_begin[k];
    const std::uint32_t end = grid.column_begin[k + 1];
    while (c < end && grid.cell_z[c] < cz - reach) ++c;
    std::uint32_t last = c;
    while (last < end && grid.cell_z[last] <= cz + reach) ++last;
    if (last > c) buffer.Append(grid, grid.cell_begin[c], grid.cell_begin[last]);
  };
  const auto gather = [&](std::int64_t cx, std::int64_t cy, std::int64_t cz, int reach) {
    buffer.Clear();
    if (column_bits.Usable()) {
      const std::int64_t y_first = std::max<std::int64_t>(cy - reach, 0);
      const std::int64_t y_last = std::min(cy + reach, ny - 1);
      for (std::int64_t x = std::max<std::int64_t>(cx - reach, 0);
           y_first <= y_last && x <= std::min(cx + reach, nx - 1); ++x) {
        // The occupied columns of the row segment have consecutive ids.
        std::uint32_t k = 0;
        for (std::uint64_t mask = column_bits.Row(x, y_first, y_last, k); mask != 0;
             mask &= mask - 1U, ++k) {
          gather_column(k, cz, reach);
        }
      }
    } else {
      for (std::int64_t x = cx - reach; x <= cx + reach; ++x) {
        for (std::int64_t y = cy - reach; y <= cy + reach; ++y) {
          const std::uint32_t k = grid.FindColumn(x, y);
          if (k != detail::CellGrid::kNoColumn) gather_column(k, cz, reach);
        }
      }
    }
  };
  std::vector<std::pair<std::uint32_t, std::int32_t>> attached;  // (ground point, cluster)
  for (std::size_t g = 0; g < ground.size(); ++g) {
    if (mapped && near_clustered[ground_square[g]] == 0) continue;
    const std::uint32_t i = ground[g];
    const Point3f& p = cloud.points[i];
    const auto cell_of = [&](int a) {
      return FloorToInt((static_cast<double>(p[a]) - grid.origin_m[a]) * inverse_side);
    };
    const std::int64_t cx = cell_of(0);
    const std::int64_t cy = cell_of(1);
    // The columns within the larger reach first (they include those within the smaller one):
    // most ground points near a cluster's square are rejected before the raised test.
    if (!near_column(cx, cy, raised_reach)) continue;
    const bool raised = !negated_bottom3.empty() &&
                        p.z() + negated_bottom3[ground_square[g]] >= params.raised_height_m &&
                        p.x() * p.x() + p.y() * p.y() >= raised_min_range_sq;
    const float radius_sq = raised ? raised_radius_sq : base_radius_sq;
    const int reach = raised ? raised_reach : 1;
    const std::int64_t cz = cell_of(2);
    if (cz < -reach || cz >= grid.extent[2] + reach) continue;
    if (reach != raised_reach && !near_column(cx, cy, reach)) continue;
    if (reach != buffer_reach || cx != buffer_cell[0] || cy != buffer_cell[1] ||
        cz != buffer_cell[2]) {
      gather(cx, cy, cz, reach);
      buffer_reach = reach;
      buffer_cell[0] = cx;
      buffer_cell[1] = cy;
      buffer_cell[2] = cz;
    }
    const std::uint32_t best = buffer.Nearest(p, radius_sq);
    if (best != detail::NearestBuffer::kNone) attached.emplace_back(i, labels[best]);
  }
  for (const auto& [i, cluster] : attached) labels[i] = cluster;
}

}  // namespace lidarclust
