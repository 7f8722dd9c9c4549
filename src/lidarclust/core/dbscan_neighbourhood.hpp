#pragma once
/// The neighbourhood machinery of DBSCAN (internal): scikit-learn's exact neighbour test with a
/// float32 fast path, and the visit of the cells within reach of each cell of a column.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/voxel_hash.hpp"
#include "lidarclust/core/voxel_hash_link.hpp"

namespace lidarclust::detail::dbscan {

// Relative slack on the cell bounds, far above float64 rounding, so no bound ever cuts a pair
// the exact float64 predicate accepts.
inline constexpr double kSlack = 1e-6;
// With cells of side eps / sqrt(3), neighbours are at most this many cells apart on each axis.
inline constexpr std::int64_t kReach = 2;
// Squared distances computed in float32 are within 3e-7 (relative) of the float64 ones; outside
// this band around eps^2 the float32 value decides, inside it the float64 one is computed.
inline constexpr double kBand = 1e-5;

// The neighbour test of scikit-learn: float64 differences of the float32 coordinates,
// ((dx*dx + dy*dy) + dz*dz) <= eps^2.
inline bool ExactNeighbours(float ax, float ay, float az, float bx, float by, float bz,
                            double eps_sq) {
  const double dx = static_cast<double>(ax) - static_cast<double>(bx);
  const double dy = static_cast<double>(ay) - static_cast<double>(by);
  const double dz = static_cast<double>(az) - static_cast<double>(bz);
  double sum = dx * dx;
  sum += dy * dy;
  sum += dz * dz;
  return sum <= eps_sq;
}

inline float FastSquaredDistance(float ax, float ay, float az, float bx, float by, float bz) {
  const float dx = ax - bx;
  const float dy = ay - by;
  const float dz = az - bz;
  return dx * dx + dy * dy + dz * dz;
}

// eps^2 and the band around it in float32.
struct Radius {
  double eps_sq;
  double reach_sq;  // squared bound for box tests, slack included
  float sure_sq;    // float32 squared distances below this are neighbours
  float maybe_sq;   // ... at most this may be; above it they are not
  explicit Radius(float eps_m) {
    const auto eps = static_cast<double>(eps_m);
    eps_sq = eps * eps;
    reach_sq = eps_sq * (1.0 + kSlack) * (1.0 + kSlack);
    sure_sq = static_cast<float>(eps_sq * (1.0 - kBand));
    maybe_sq = static_cast<float>(eps_sq * (1.0 + kBand));
  }
};

// Number of neighbours of (x, y, z) among the sorted points [begin, end) of the grid.
inline std::size_t CountNeighbours(const CellGrid& grid, std::uint32_t begin, std::uint32_t end,
                                   float x, float y, float z, const Radius& r) {
  std::size_t sure = 0;
  std::size_t maybe = 0;
  for (std::uint32_t j = begin; j < end; ++j) {
    const float d = FastSquaredDistance(x, y, z, grid.x[j], grid.y[j], grid.z[j]);
    sure += d < r.sure_sq ? 1 : 0;
    maybe += d <= r.maybe_sq ? 1 : 0;
  }
  if (maybe == sure) return sure;
  for (std::uint32_t j = begin; j < end; ++j) {
    const float d = FastSquaredDistance(x, y, z, grid.x[j], grid.y[j], grid.z[j]);
    if (d >= r.sure_sq && d <= r.maybe_sq &&
        ExactNeighbours(x, y, z, grid.x[j], grid.y[j], grid.z[j], r.eps_sq)) {
      ++sure;
    }
  }
  return sure;
}

// Whether some of the n points (xs, ys, zs) neighbours (x, y, z).
inline bool AnyNeighbour(const float* xs, const float* ys, const float* zs, std::size_t n, float x,
                         float y, float z, const Radius& r) {
  int sure = 0;
  int maybe = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const float d = FastSquaredDistance(x, y, z, xs[j], ys[j], zs[j]);
    sure |= static_cast<int>(d < r.sure_sq);
    maybe |= static_cast<int>(d <= r.maybe_sq);
  }
  if (sure != 0) return true;
  if (maybe == 0) return false;
  for (std::size_t j = 0; j < n; ++j) {
    if (ExactNeighbours(x, y, z, xs[j], ys[j], zs[j], r.eps_sq)) return true;
  }
  return false;
}

// Cells of at most this many points are scanned without testing their box first.
inline constexpr std::uint32_t kBoxTestFrom = 4;

// A cell near the one being processed, with its cell coordinates.
struct NearCell {
  std::uint32_t cell;
  std::int64_t x, y, z;
  bool touching;  // at most one cell away on every axis
};

// Calls visit(a, near) for every cell a of column k with wanted(a), `near` holding the other
// cells within kReach cells of a on every axis.
template <class Wanted, class Visit>
void ForEachNeighbourhood(const CellGrid& grid, std::size_t k, ColumnSweep& sweep,
                          std::vector<NearCell>& near, const Wanted& wanted, const Visit& visit) {
  bool any = false;
  for (std::uint32_t a = grid.column_begin[k]; a < grid.column_begin[k + 1] && !any; ++a) {
    any = wanted(a);
  }
  if (!any) return;
  const CellCoord here = grid.ColumnCoord(k);
  const std::vector<NearColumn>& near_columns = sweep.Near(k, kReach);
  std::array<std::uint32_t, 25> columns{};
  std::array<std::uint32_t, 25> low{};
  std::array<std::array<std::int64_t, 2>, 25> offset{};
  int count = 0;
  for (const NearColumn& n : near_columns) {
    columns[count] = n.column;
    low[count] = grid.column_begin[n.column];
    offset[count] = {n.dx, n.dy};
    ++count;
  }
  for (std::uint32_t a = grid.column_begin[k]; a < grid.column_begin[k + 1]; ++a) {
    if (!wanted(a)) continue;
    const std::int32_t z = grid.cell_z[a];
    near.clear();
    for (int c = 0; c < count; ++c) {
      const std::uint32_t end = grid.column_begin[columns[c] + 1];
      while (low[c] < end && grid.cell_z[low[c]] < z - kReach) ++low[c];
      const bool touching_xy = std::abs(offset[c][0]) <= 1 && std::abs(offset[c][1]) <= 1;
      for (std::uint32_t b = low[c]; b < end && grid.cell_z[b] <= z + kReach; ++b) {
        if (b == a) continue;
        near.push_back({b, here.x + offset[c][0], here.y + offset[c][1], grid.cell_z[b],
                        touching_xy && std::abs(grid.cell_z[b] - z) <= 1});
      }
    }
    visit(a, near);
  }
}

template <class PerColumn>
void ParallelOverColumns(const CellGrid& grid, const PerColumn& per_column) {
  parallel::ParallelFor(0, grid.ColumnCount(), kColumnGrain, [&](std::size_t lo, std::size_t hi) {
    std::vector<NearCell> near;
    near.reserve(128);
    ColumnSweep sweep(grid, kReach, /*forward_only=*/false);
    for (std::size_t k = lo; k < hi; ++k) per_column(k, sweep, near);
  });
}

}  // namespace lidarclust::detail::dbscan
