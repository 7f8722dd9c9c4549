#include "lidarclust/core/ground_remnants.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "lidarclust/core/cell_nearest.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust {
namespace {

// Side of a coarse occupancy cell, 2^kCoarseBits columns (>= 4 columns, so that the 5 x 5
// columns of the raised search span at most 2 x 2 of them).
constexpr int kCoarseBits = 2;

// floor(v) as an integer, without a libm call (SSE2 has no rounding instruction); |v| < 2^62.
inline std::int64_t FloorToInt(double v) {
  const auto i = static_cast<std::int64_t>(v);
  return i - (static_cast<double>(i) > v ? 1 : 0);
}
// Columns of the one-bit occupancy at most (2^30 bits: 128 MB would be too much; 2^28 = 32 MB).
constexpr std::int64_t kMaxFineColumns = std::int64_t{1} << 28;
// Margin on the height filter, metres.
constexpr float kHeightSlackM = 1e-3F;
// Coarse cells (and height-map squares) at most (beyond it, every ground point looks its columns
// up).
constexpr std::int64_t kMaxCoarseCells = std::int64_t{1} << 24;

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
  const auto finite = [&](std::uint32_t i) {
    const Point3f& p = cloud.points[i];
    return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
  };
  // The finite ground points, collected once for the passes below.
  Indices ground;
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == kGround && finite(i)) ground.push_back(i);
  }
  if (ground.empty()) return;
  // The highest ground point per square of side map_side (> radius): a clustered point can be
  // closer than the radius to a ground point only when it lies less than the radius above the
  // highest ground point of the 3 x 3 squares around its own. Only those few (tyres, sills, low
  // bumpers; not the bodies and walls above them) are searched.
  const float search_radius = std::max(params.radius_m, params.raised_radius_m);
  const double map_side = std::max(1.0, 1.01 * static_cast<double>(search_radius));
  double low[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double high[2] = {-low[0], -low[1]};
  for (const std::uint32_t i : ground) {
    for (int a = 0; a < 2; ++a) {
      low[a] = std::min(low[a], static_cast<double>(cloud.points[i][a]));
      high[a] = std::max(high[a], static_cast<double>(cloud.points[i][a]));
    }
  }
  const double inverse_map_side = 1.0 / map_side;
  const double squares_x = std::floor((high[0] - low[0]) / map_side) + 1.0;
  const double squares_y = std::floor((high[1] - low[1]) / map_side) + 1.0;
  // The map has a border of one square, so that the 3 x 3 maximum below is defined for every
  // square within one of the ground's.
  const bool mapped = (squares_x + 2.0) * (squares_y + 2.0) <= static_cast<double>(kMaxCoarseCells);
  const auto mx = static_cast<std::int64_t>(mapped ? squares_x : 0.0);
  const auto my = static_cast<std::int64_t>(mapped ? squares_y : 0.0);
  const std::int64_t stride = my + 2;
  const auto map_index = [&](std::int64_t sx, std::int64_t sy) {
    return static_cast<std::size_t>((sx + 1) * stride + sy + 1);
  };
  const auto square = [&](const Point3f& p, int a) {
    return FloorToInt((static_cast<double>(p[a]) - low[a]) * inverse_map_side);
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
    for (std::size_t g = 0; g < ground.size(); ++g) {
      const Point3f& p = cloud.points[ground[g]];
      const std::size_t s = map_index(square(p, 0), square(p, 1));
      ground_square[g] = static_cast<std::uint32_t>(s);
      top[s] = std::max(top[s], p.z());
      if (!negated_bottom.empty()) negated_bottom[s] = std::max(negated_bottom[s], -p.z());
    }
    top3 = Dilate3x3(top, rows, stride);
    if (!negated_bottom.empty()) negated_bottom3 = Dilate3x3(negated_bottom, rows, stride);
  }
  // Squares holding a clustered point low enough to be searched.
  std::vector<std::uint8_t> has_clustered(mapped ? static_cast<std::size_t>(rows * stride) : 0, 0);
  const auto low_enough = [&](const Point3f& q) {
    if (!mapped) return true;
    const std::int64_t sx = square(q, 0);
    const std::int64_t sy = square(q, 1);
    if (sx < -1 || sy < -1 || sx > mx || sy > my) return false;  // no ground square within one
    // The slack covers the float rounding of the distance test below.
    if (!(q.z() < top3[map_index(sx, sy)] + search_radius + kHeightSlackM)) return false;
    has_clustered[map_index(sx, sy)] = 1;
    return true;
  };
  Indices clustered;
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0 && finite(i) && low_enough(cloud.points[i])) clustered.push_back(i);
  }
  if (clustered.empty()) return;
  // Cells of side radius (or half the raised radius, when that is larger): every clustered point
  // closer than radius_m lies in the 3 x 3 x 3 cells around the ground point's cell, and every
  // one closer than raised_radius_m in the 5 x 5 x 5 cells (3 x 3 x 3 when it fits in one cell).
  // A hair over the radius, so that rounding never hides a point.
  const double side = std::max(params.radius_m, 0.5F * params.raised_radius_m) * (1.0 + 1e-6);
  const int raised_reach = static_cast<double>(params.raised_radius_m) > side ? 2 : 1;
  const detail::CellGrid grid = detail::BuildCellGrid(cloud, clustered, side, "radius_m");
  if (grid.CellCount() == 0) return;
  // Coarse cells of 2^kCoarseBits x 2^kCoarseBits columns, marked where any column is occupied:
  // most ground points are far from every cluster and need no column lookup at all.
  const std::int64_t nx = grid.extent[0];
  const std::int64_t ny = grid.extent[1];
  const std::int64_t coarse_nx = (nx >> kCoarseBits) + 1;
  const std::int64_t coarse_ny = (ny >> kCoarseBits) + 1;
  const bool coarse = coarse_nx * coarse_ny <= kMaxCoarseCells;
  std::vector<std::uint8_t> occupied(coarse ? static_cast<std::size_t>(coarse_nx * coarse_ny) : 0,
                                     0);
  if (coarse) {
    for (std::uint32_t k = 0; k < grid.ColumnCount(); ++k) {
      const detail::CellCoord c = grid.ColumnCoord(k);
      occupied[static_cast<std::size_t>((c.x >> kCoarseBits) * coarse_ny + (c.y >> kCoarseBits))] =
          1;
    }
  }
  const auto near_occupied = [&](std::int64_t cx, std::int64_t cy, int reach) {
    if (!coarse) return true;
    // The (2 reach + 1)^2 columns around (cx, cy), clipped to the grid, lie in the coarse cells
    // of its corners (at most 2 x 2, as 2 reach + 1 <= 5 columns fit in two coarse cells).
    if (cx + reach < 0 || cy + reach < 0 || cx - reach >= nx || cy - reach >= ny) return false;
    for (const std::int64_t x :
         {std::max<std::int64_t>(cx - reach, 0), std::min(cx + reach, nx - 1)}) {
      for (const std::int64_t y :
           {std::max<std::int64_t>(cy - reach, 0), std::min(cy + reach, ny - 1)}) {
        if (occupied[static_cast<std::size_t>((x >> kCoarseBits) * coarse_ny +
                                              (y >> kCoarseBits))] != 0) {
          return true;
        }
      }
    }
    return false;
  };
  // One bit per column (when the grid is small enough), so that empty columns need no search;
  // a column's id is the number of set bits before its own (ids and bits both follow (x, y)
  // order), counted per word ahead of time.
  const bool fine = nx * ny <= kMaxFineColumns;
  const std::size_t words = fine ? static_cast<std::size_t>((nx * ny >> 6) + 1) : 0;
  std::vector<std::uint64_t> column_bits(words, 0);
  std::vector<std::uint32_t> bits_before(words, 0);
  if (fine) {
    for (std::uint32_t k = 0; k < grid.ColumnCount(); ++k) {
      const detail::CellCoord c = grid.ColumnCoord(k);
      const auto bit = static_cast<std::uint64_t>(c.x * ny + c.y);
      column_bits[bit >> 6] |= std::uint64_t{1} << (bit & 63U);
    }
    std::uint32_t count = 0;
    for (std::size_t w = 0; w < words; ++w) {
      bits_before[w] = count;
      count += static_cast<std::uint32_t>(std::popcount(column_bits[w]));
    }
  }
  const auto column = [&](std::int64_t cx, std::int64_t cy) {
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) return detail::CellGrid::kNoColumn;
    if (fine) {
      const auto bit = static_cast<std::uint64_t>(cx * ny + cy);
      const std::uint64_t word = column_bits[bit >> 6];
      if ((word >> (bit & 63U) & 1U) == 0) return detail::CellGrid::kNoColumn;
      const std::uint64_t below = word & ((std::uint64_t{1} << (bit & 63U)) - 1U);
      return bits_before[bit >> 6] + static_cast<std::uint32_t>(std::popcount(below));
    }
    return grid.FindColumn(cx, cy);
  };
  const float base_radius_sq = params.radius_m * params.radius_m;
  const float raised_radius_sq = params.raised_radius_m * params.raised_radius_m;
  const float raised_min_range_sq = params.raised_min_range_m * params.raised_min_range_m;
  const double inverse_side = 1.0 / side;
  // A cell is skipped when a lower bound on its distance, shrunk by these margins, is still
  // above the best squared distance so far: every point in it would then be strictly farther
  // in float arithmetic (relative error about 3e-7), so the result (nearest, ties to the
  // smaller index) is the same as searching it. The absolute margin covers the rounding of the
  // cell coordinates.
  const double gap_margin_m = 1e-4 * side;
  constexpr double kBoundShrink = 1.0 - 1e-5;
  constexpr double kMinBoundSq = 1e-12;
  // A ground point closer than the radius to a clustered point lies within one square of it.
  const std::vector<std::uint8_t> near_clustered =
      mapped ? Dilate3x3(has_clustered, rows, stride) : std::vector<std::uint8_t>{};
  std::vector<std::pair<std::uint32_t, std::int32_t>> attached;  // (ground point, cluster)
  for (std::size_t g = 0; g < ground.size(); ++g) {
    if (mapped && near_clustered[ground_square[g]] == 0) continue;
    const std::uint32_t i = ground[g];
    const Point3f& p = cloud.points[i];
    const bool raised = !negated_bottom3.empty() &&
                        p.z() + negated_bottom3[ground_square[g]] >= params.raised_height_m &&
                        p.x() * p.x() + p.y() * p.y() >= raised_min_range_sq;
    const float radius_sq = raised ? raised_radius_sq : base_radius_sq;
    const int reach = raised ? raised_reach : 1;
    double offset[3];
    std::int64_t cell[3];
    for (int a = 0; a < 3; ++a) {
      offset[a] = (static_cast<double>(p[a]) - grid.origin_m[a]) * inverse_side;
      cell[a] = FloorToInt(offset[a]);
    }
    const std::int64_t cx = cell[0];
    const std::int64_t cy = cell[1];
    const std::int64_t cz = cell[2];
    if (cz < -reach || cz >= grid.extent[2] + reach || !near_occupied(cx, cy, reach)) continue;
    // gap_sq[a][d + reach]: the squared distance along axis a to the neighbour cells at offset d.
    double gap_sq[3][5];
    for (int a = 0; a < 3; ++a) {
      const double below = (offset[a] - static_cast<double>(cell[a])) * side;
      const double above = (static_cast<double>(cell[a] + 1) - offset[a]) * side;
      gap_sq[a][reach] = 0.0;
      for (int d = 1; d <= reach; ++d) {
        const double b = below + (d - 1) * side - gap_margin_m;
        const double u = above + (d - 1) * side - gap_margin_m;
        gap_sq[a][reach - d] = b > 0.0 ? b * b : 0.0;
        gap_sq[a][reach + d] = u > 0.0 ? u * u : 0.0;
      }
    }
    float best_sq = std::numeric_limits<float>::infinity();
    std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
    const auto far = [&](double bound_sq) {
      return bound_sq > kMinBoundSq &&
             bound_sq * kBoundShrink > static_cast<double>(std::min(best_sq, radius_sq));
    };
    // The own column first, so that a near point found there lets the others be skipped (the
    // result, nearest with ties to the smaller index, does not depend on the order).
    const auto search_column = [&](std::int64_t dx, std::int64_t dy) {
      const double gap_xy = gap_sq[0][dx + reach] + gap_sq[1][dy + reach];
      if (far(gap_xy)) return;
      const std::uint32_t k = column(cx + dx, cy + dy);
      if (k == detail::CellGrid::kNoColumn) return;
      for (std::uint32_t c = grid.column_begin[k]; c < grid.column_begin[k + 1]; ++c) {
        if (grid.cell_z[c] < cz - reach) continue;
        if (grid.cell_z[c] > cz + reach) break;
        if (far(gap_xy + gap_sq[2][grid.cell_z[c] - cz + reach])) continue;
        detail::ScanCellForNearest(grid, c, p, radius_sq, best_sq, best);
      }
    };
    search_column(0, 0);
    for (std::int64_t dx = -reach; dx <= reach; ++dx) {
      for (std::int64_t dy = -reach; dy <= reach; ++dy) {
        if (dx != 0 || dy != 0) search_column(dx, dy);
      }
    }
    if (best != std::numeric_limits<std::uint32_t>::max()) attached.emplace_back(i, labels[best]);
  }
  for (const auto& [i, cluster] : attached) labels[i] = cluster;
}

}  // namespace lidarclust
