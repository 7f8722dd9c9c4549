#include "lidarclust/core/fragment_adoption.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lidarclust/core/cell_nearest.hpp"
#include "lidarclust/core/column_bits.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust {
namespace {

// Side of the squares that mark where loose points reach, metres.
constexpr double kSquareM = 1.0;
// Squares at most (beyond it, every clustered point is indexed).
constexpr double kMaxSquares = 1 << 24;

// The squares of kSquareM over the loose points' x, y extent widened by the largest reach.
struct SquareMap {
  const double* low;
  double max_reach;
  double squares_x;
  double squares_y;
};

// Is the nearest clustered point of each loose point closer than its reach: each loose point
// listed in the squares its reach_of overlaps, each clustered point compared with the loose
// points of its own square (the same float distances and tie rule as ScanCellForNearest).
template <class ReachOf>
void AdoptBySquares(const PointCloud& cloud, const FragmentAdoptionParams& params,
                    const Indices& loose, std::span<const std::uint32_t> clustered,
                    const SquareMap& map, const ReachOf& reach_of, Labels& labels) {
  const auto nx = static_cast<std::int64_t>(map.squares_x);
  const auto ny = static_cast<std::int64_t>(map.squares_y);
  const auto square = [&](double v, int a) {
    return std::floor((v - (map.low[a] - map.max_reach)) / kSquareM);
  };
  const auto for_each_square = [&](const Point3f& p, const auto& visit) {
    const double reach = reach_of(p);
    const auto x0 = static_cast<std::int64_t>(square(p.x() - reach, 0));
    const auto x1 = static_cast<std::int64_t>(square(p.x() + reach, 0));
    const auto y0 = static_cast<std::int64_t>(square(p.y() - reach, 1));
    const auto y1 = static_cast<std::int64_t>(square(p.y() + reach, 1));
    for (std::int64_t x = std::max<std::int64_t>(x0, 0); x <= std::min(x1, nx - 1); ++x) {
      for (std::int64_t y = std::max<std::int64_t>(y0, 0); y <= std::min(y1, ny - 1); ++y) {
        visit(static_cast<std::size_t>(x * ny + y));
      }
    }
  };
  // Square s lists members[begin[s] .. begin[s + 1] - 1] (counted, then filled backwards).
  std::vector<std::uint32_t> begin(static_cast<std::size_t>(nx * ny) + 1, 0);
  for (const std::uint32_t i : loose)
    for_each_square(cloud.points[i], [&](std::size_t s) { ++begin[s]; });
  for (std::size_t s = 1; s < begin.size(); ++s) begin[s] += begin[s - 1];
  std::vector<std::uint32_t> members(begin.back());
  for (std::uint32_t l = 0; l < loose.size(); ++l) {
    for_each_square(cloud.points[loose[l]], [&](std::size_t s) { members[--begin[s]] = l; });
  }
  std::vector<float> reach_sq(loose.size());
  for (std::size_t l = 0; l < loose.size(); ++l) {
    const float reach_m =
        params.radius_m + params.radius_growth_per_m * cloud.points[loose[l]].norm();
    reach_sq[l] = reach_m * reach_m;
  }
  std::vector<float> best_sq(loose.size(), std::numeric_limits<float>::infinity());
  std::vector<std::uint32_t> best(loose.size(), std::numeric_limits<std::uint32_t>::max());
  // Every clustered point, finite or not: one with a non-finite x or y fails the square test,
  // one with a non-finite z every distance test (its d_sq is NaN or infinite).
  for (const std::uint32_t j : clustered) {
    const Point3f& q = cloud.points[j];
    // floor(v) lies in [0, squares) exactly when v does (squares is a whole number), and then
    // the truncation is the floor: no libm call per clustered point.
    const double vx = (static_cast<double>(q.x()) - (map.low[0] - map.max_reach)) / kSquareM;
    const double vy = (static_cast<double>(q.y()) - (map.low[1] - map.max_reach)) / kSquareM;
    if (!(vx >= 0.0 && vy >= 0.0 && vx < map.squares_x && vy < map.squares_y)) continue;
    const auto s = static_cast<std::size_t>(static_cast<std::int64_t>(vx) * ny +
                                            static_cast<std::int64_t>(vy));
    for (std::uint32_t e = begin[s]; e < begin[s + 1]; ++e) {
      const std::uint32_t l = members[e];
      const Point3f& p = cloud.points[loose[l]];
      const float ex = q.x() - p.x();
      const float ey = q.y() - p.y();
      const float ez = q.z() - p.z();
      const float d_sq = ex * ex + ey * ey + ez * ez;
      if (d_sq < reach_sq[l] && (d_sq < best_sq[l] || (d_sq == best_sq[l] && j < best[l]))) {
        best_sq[l] = d_sq;
        best[l] = j;
      }
    }
  }
  // Loose and clustered points are disjoint: adopting one changes no clustered label (labels is
  // read above only at clustered points).
  for (std::size_t l = 0; l < loose.size(); ++l) {
    if (best[l] != std::numeric_limits<std::uint32_t>::max()) labels[loose[l]] = labels[best[l]];
  }
}

}  // namespace

void FragmentAdoptionParams::Validate() const {
  if (!(radius_m > 0.0F) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("radius_m: must be a finite distance > 0 m");
  }
  if (!(radius_growth_per_m >= 0.0F) || !std::isfinite(radius_growth_per_m)) {
    throw std::invalid_argument("radius_growth_per_m: must be finite and >= 0");
  }
}

void AdoptFragments(const PointCloud& cloud, const FragmentAdoptionParams& params, Labels& labels) {
  params.Validate();
  if (labels.size() != cloud.size()) {
    throw std::invalid_argument("labels: " + std::to_string(labels.size()) +
                                " labels for a cloud of " + std::to_string(cloud.size()) +
                                " points");
  }
  // One pass over the labels: the finite loose points, and every clustered point (into a buffer
  // left uninitialised beyond the ones written).
  Indices loose;
  const auto clustered_buffer = std::make_unique_for_overwrite<std::uint32_t[]>(labels.size());
  std::size_t clustered_count = 0;
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) {
      clustered_buffer[clustered_count++] = i;
    } else if (labels[i] == kUnassigned && cloud.points[i].allFinite()) {
      loose.push_back(i);
    }
  }
  if (loose.empty()) return;
  // Squares of kSquareM, each listing the loose points whose reach overlaps it: a clustered
  // point is compared with the loose points of its square only (a scan's loose points are a few
  // hundred near the clusters' edges, its clustered points tens of thousands; no index of the
  // clustered points is built).
  double low[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double high[2] = {-low[0], -low[1]};
  // A loose point's reach in double, a hair over the float reach of the documented rule (whose
  // float distance test may accept a point a few 1e-7 beyond it), for listing the squares.
  const auto reach_of = [&](const Point3f& p) {
    return (static_cast<double>(params.radius_m) +
            static_cast<double>(params.radius_growth_per_m) * static_cast<double>(p.norm())) *
               (1.0 + 1e-5) +
           1e-6;
  };
  double max_reach = 0.0;
  for (const std::uint32_t i : loose) {
    const Point3f& p = cloud.points[i];
    for (int a = 0; a < 2; ++a) {
      low[a] = std::min(low[a], static_cast<double>(p[a]));
      high[a] = std::max(high[a], static_cast<double>(p[a]));
    }
    max_reach = std::max(max_reach, reach_of(p));
  }
  const double squares_x = std::floor((high[0] - low[0] + 2.0 * max_reach) / kSquareM) + 1.0;
  const double squares_y = std::floor((high[1] - low[1] + 2.0 * max_reach) / kSquareM) + 1.0;
  const bool mapped = std::isfinite(squares_x * squares_y) &&
                      squares_x * squares_y <= static_cast<double>(kMaxSquares);
  if (mapped) {
    AdoptBySquares(cloud, params, loose, {clustered_buffer.get(), clustered_count},
                   SquareMap{low, max_reach, squares_x, squares_y}, reach_of, labels);
    return;
  }
  Indices clustered;
  for (std::size_t c = 0; c < clustered_count; ++c) {
    if (cloud.points[clustered_buffer[c]].allFinite()) clustered.push_back(clustered_buffer[c]);
  }
  if (clustered.empty()) return;
  // Beyond kMaxSquares (a loose point far out): an index of the clustered points, cells of side
  // radius_m (a hair over, so that rounding never hides a point); a clustered point closer than
  // the reach r lies within ceil(r / side) cells of the loose point's cell.
  const double side = std::max(static_cast<double>(params.radius_m), 1.0) * (1.0 + 1e-6);
  const detail::CellGrid grid = detail::BuildCellGrid(cloud, clustered, side, "radius_m");
  const detail::ColumnBits column_bits(grid);
  std::vector<std::pair<std::uint32_t, std::int32_t>> adopted;
  for (const std::uint32_t i : loose) {
    const Point3f& p = cloud.points[i];
    const float reach_m = params.radius_m + params.radius_growth_per_m * p.norm();
    const float reach_sq = reach_m * reach_m;
    // Cell coordinates in double first: a loose point may lie arbitrarily far from the grid.
    const double reach_cells = std::ceil(static_cast<double>(reach_m) / side);
    double at[3];
    bool out_of_reach = false;
    for (int a = 0; a < 3; ++a) {
      at[a] = std::floor((static_cast<double>(p[a]) - grid.origin_m[a]) / side);
      const auto extent = static_cast<double>(grid.extent[a]);
      out_of_reach = out_of_reach || at[a] + reach_cells < 0.0 || at[a] - reach_cells >= extent;
    }
    if (out_of_reach) continue;
    // The window in cells, clipped to one cell beyond the grid on each side.
    const auto clip = [&](double v, int a) {
      return static_cast<std::int64_t>(std::clamp(v, -1.0, static_cast<double>(grid.extent[a])));
    };
    const std::int64_t x_first = clip(at[0] - reach_cells, 0);
    const std::int64_t x_last = clip(at[0] + reach_cells, 0);
    const std::int64_t y_first = clip(at[1] - reach_cells, 1);
    const std::int64_t y_last = clip(at[1] + reach_cells, 1);
    const std::int64_t z_first = clip(at[2] - reach_cells, 2);
    const std::int64_t z_last = clip(at[2] + reach_cells, 2);
    float best_sq = std::numeric_limits<float>::infinity();
    std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
    // A cell is skipped when a lower bound on its distance, shrunk by these margins, is above
    // the best squared distance so far (or the reach): every point in it is then strictly
    // farther in float arithmetic too, so the answer is the brute-force one. The absolute
    // margin covers the rounding of the cell bounds.
    const double margin_m = 1e-4 * side;
    const auto gap = [&](double v, double low) {
      const double d = std::max(low - v, v - (low + side)) - margin_m;
      return d > 0.0 ? d * d : 0.0;
    };
    const auto far = [&](double bound_sq) {
      return bound_sq > 1e-12 &&
             bound_sq * (1.0 - 1e-5) > static_cast<double>(std::min(best_sq, reach_sq));
    };
    const auto search_column = [&](std::uint32_t k) {
      const detail::CellCoord column = grid.ColumnCoord(k);
      const double gap_xy = gap(p.x(), grid.origin_m[0] + side * static_cast<double>(column.x)) +
                            gap(p.y(), grid.origin_m[1] + side * static_cast<double>(column.y));
      if (far(gap_xy)) return;
      for (std::uint32_t c = grid.column_begin[k]; c < grid.column_begin[k + 1]; ++c) {
        if (grid.cell_z[c] < z_first) continue;
        if (grid.cell_z[c] > z_last) break;
        if (far(gap_xy + gap(p.z(), grid.origin_m[2] + side * grid.cell_z[c]))) continue;
        detail::ScanCellForNearest(grid, c, p, reach_sq, best_sq, best);
      }
    };
    // The point's own column first (a near point found there prunes the others), then the
    // window's columns one by one, or every occupied column when the window is larger than
    // their count (a far point's reach can span the whole grid).
    const auto own_x = static_cast<std::int64_t>(std::clamp(at[0], -1.0, 0.0 + grid.extent[0]));
    const auto own_y = static_cast<std::int64_t>(std::clamp(at[1], -1.0, 0.0 + grid.extent[1]));
    const bool own_inside =
        own_x >= 0 && own_y >= 0 && own_x < grid.extent[0] && own_y < grid.extent[1];
    std::uint32_t own = detail::CellGrid::kNoColumn;
    if (own_inside && column_bits.Usable()) {
      std::uint32_t k = 0;
      if (column_bits.Row(own_x, own_y, own_y, k) != 0) own = k;
    } else if (own_inside) {
      own = grid.FindColumn(own_x, own_y);
    }
    if (own != detail::CellGrid::kNoColumn) search_column(own);
    const double window =
        static_cast<double>(x_last - x_first + 1) * static_cast<double>(y_last - y_first + 1);
    if (window <= static_cast<double>(grid.ColumnCount())) {
      const std::int64_t y_low = std::max<std::int64_t>(y_first, 0);
      const std::int64_t y_high = std::min(y_last, grid.extent[1] - 1);
      for (std::int64_t cx = std::max<std::int64_t>(x_first, 0);
           cx <= std::min(x_last, grid.extent[0] - 1); ++cx) {
        if (!column_bits.Usable()) {
          for (std::int64_t cy = y_low; cy <= y_high; ++cy) {
            const std::uint32_t k = grid.FindColumn(cx, cy);
            if (k != detail::CellGrid::kNoColumn && k != own) search_column(k);
          }
          continue;
        }
        // The row in segments of up to 64 columns; the occupied ones have consecutive ids.
        for (std::int64_t y0 = y_low; y0 <= y_high; y0 += 64) {
          std::uint32_t k = 0;
          for (std::uint64_t mask = column_bits.Row(cx, y0, std::min(y0 + 63, y_high), k);
               mask != 0; mask &= mask - 1U, ++k) {
            if (k != own) search_column(k);
          }
        }
      }
    } else {
      for (std::uint32_t k = 0; k < grid.ColumnCount(); ++k) {
        const detail::CellCoord c = grid.ColumnCoord(k);
        if (k != own && c.x >= x_first && c.x <= x_last && c.y >= y_first && c.y <= y_last) {
          search_column(k);
        }
      }
    }
    if (best != std::numeric_limits<std::uint32_t>::max()) adopted.emplace_back(i, labels[best]);
  }
  for (const auto& [i, cluster] : adopted) labels[i] = cluster;
}

}  // namespace lidarclust
