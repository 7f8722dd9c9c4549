#include "lidarclust/core/ground_remnants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust {
namespace {

// Side of a coarse occupancy cell, 2^kCoarseBits columns (>= 2 columns, so that 3 x 3 columns
// span at most 2 x 2 of them).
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

}  // namespace

void GroundRemnantParams::Validate() const {
  if (!(radius_m > 0.0F) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("radius_m: must be a finite distance > 0 m");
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
  // The highest ground point per square of side map_side (> radius): a clustered point can be
  // closer than the radius to a ground point only when it lies less than the radius above the
  // highest ground point of the 3 x 3 squares around its own. Only those few (tyres, sills, low
  // bumpers; not the bodies and walls above them) are searched.
  const double map_side = std::max(1.0, 1.01 * static_cast<double>(params.radius_m));
  double low[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double high[2] = {-low[0], -low[1]};
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != kGround || !finite(i)) continue;
    for (int a = 0; a < 2; ++a) {
      low[a] = std::min(low[a], static_cast<double>(cloud.points[i][a]));
      high[a] = std::max(high[a], static_cast<double>(cloud.points[i][a]));
    }
  }
  if (!(low[0] <= high[0])) return;  // no finite ground point
  const double inverse_map_side = 1.0 / map_side;
  const double squares_x = std::floor((high[0] - low[0]) / map_side) + 1.0;
  const double squares_y = std::floor((high[1] - low[1]) / map_side) + 1.0;
  const bool mapped = squares_x * squares_y <= static_cast<double>(kMaxCoarseCells);
  const auto mx = static_cast<std::int64_t>(mapped ? squares_x : 0.0);
  const auto my = static_cast<std::int64_t>(mapped ? squares_y : 0.0);
  std::vector<float> top(static_cast<std::size_t>(mx * my),
                         -std::numeric_limits<float>::infinity());
  const auto square = [&](const Point3f& p, int a) {
    return FloorToInt((static_cast<double>(p[a]) - low[a]) * inverse_map_side);
  };
  if (mapped) {
    for (std::uint32_t i = 0; i < labels.size(); ++i) {
      if (labels[i] != kGround || !finite(i)) continue;
      const Point3f& p = cloud.points[i];
      float& t = top[static_cast<std::size_t>(square(p, 0) * my + square(p, 1))];
      t = std::max(t, p.z());
    }
  }
  const auto low_enough = [&](const Point3f& q) {
    if (!mapped) return true;
    const std::int64_t sx = square(q, 0);
    const std::int64_t sy = square(q, 1);
    float highest = -std::numeric_limits<float>::infinity();
    for (std::int64_t x = std::max<std::int64_t>(sx - 1, 0); x <= std::min(sx + 1, mx - 1); ++x) {
      for (std::int64_t y = std::max<std::int64_t>(sy - 1, 0); y <= std::min(sy + 1, my - 1); ++y) {
        highest = std::max(highest, top[static_cast<std::size_t>(x * my + y)]);
      }
    }
    // The slack covers the float rounding of the distance test below.
    return q.z() < highest + params.radius_m + kHeightSlackM;
  };
  Indices clustered;
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0 && finite(i) && low_enough(cloud.points[i])) clustered.push_back(i);
  }
  if (clustered.empty()) return;
  // Cells of side radius: every clustered point closer than it lies in the 3 x 3 x 3 cells
  // around the ground point's cell.
  const double side = params.radius_m * (1.0 + 1e-6);  // a hair over: rounding never hides one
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
  const auto near_occupied = [&](std::int64_t cx, std::int64_t cy) {
    if (!coarse) return true;
    // The 3 x 3 columns around (cx, cy), clipped to the grid, lie in the coarse cells of its
    // corners (at most 2 x 2).
    if (cx + 1 < 0 || cy + 1 < 0 || cx - 1 >= nx || cy - 1 >= ny) return false;
    for (const std::int64_t x : {std::max<std::int64_t>(cx - 1, 0), std::min(cx + 1, nx - 1)}) {
      for (const std::int64_t y : {std::max<std::int64_t>(cy - 1, 0), std::min(cy + 1, ny - 1)}) {
        if (occupied[static_cast<std::size_t>((x >> kCoarseBits) * coarse_ny +
                                              (y >> kCoarseBits))] != 0) {
          return true;
        }
      }
    }
    return false;
  };
  // One bit per column (when the grid is small enough), so that empty columns need no search.
  const bool fine = nx * ny <= kMaxFineColumns;
  std::vector<std::uint64_t> column_bits(fine ? static_cast<std::size_t>((nx * ny >> 6) + 1) : 0,
                                         0);
  if (fine) {
    for (std::uint32_t k = 0; k < grid.ColumnCount(); ++k) {
      const detail::CellCoord c = grid.ColumnCoord(k);
      const auto bit = static_cast<std::uint64_t>(c.x * ny + c.y);
      column_bits[bit >> 6] |= std::uint64_t{1} << (bit & 63U);
    }
  }
  const auto column = [&](std::int64_t cx, std::int64_t cy) {
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) return detail::CellGrid::kNoColumn;
    if (fine) {
      const auto bit = static_cast<std::uint64_t>(cx * ny + cy);
      if ((column_bits[bit >> 6] >> (bit & 63U) & 1U) == 0) return detail::CellGrid::kNoColumn;
    }
    return grid.FindColumn(cx, cy);
  };
  const float radius_sq = params.radius_m * params.radius_m;
  const double inverse_side = 1.0 / side;
  std::vector<std::pair<std::uint32_t, std::int32_t>> attached;  // (ground point, cluster)
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != kGround) continue;
    const Point3f& p = cloud.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
    const auto cell = [&](int a) {
      return FloorToInt((static_cast<double>(p[a]) - grid.origin_m[a]) * inverse_side);
    };
    const std::int64_t cx = cell(0);
    const std::int64_t cy = cell(1);
    const std::int64_t cz = cell(2);
    if (cz < -1 || cz > grid.extent[2] || !near_occupied(cx, cy)) continue;
    float best_sq = std::numeric_limits<float>::infinity();
    std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::uint32_t k = column(cx + dx, cy + dy);
        if (k == detail::CellGrid::kNoColumn) continue;
        for (std::uint32_t c = grid.column_begin[k]; c < grid.column_begin[k + 1]; ++c) {
          if (grid.cell_z[c] < cz - 1) continue;
          if (grid.cell_z[c] > cz + 1) break;
          for (std::uint32_t j = grid.cell_begin[c]; j < grid.cell_begin[c + 1]; ++j) {
            const float ex = grid.x[j] - p.x();
            const float ey = grid.y[j] - p.y();
            const float ez = grid.z[j] - p.z();
            const float d_sq = ex * ex + ey * ey + ez * ez;
            const std::uint32_t q = grid.cloud_index[j];
            if (d_sq < radius_sq && (d_sq < best_sq || (d_sq == best_sq && q < best))) {
              best_sq = d_sq;
              best = q;
            }
          }
        }
      }
    }
    if (best != std::numeric_limits<std::uint32_t>::max()) attached.emplace_back(i, labels[best]);
  }
  for (const auto& [i, cluster] : attached) labels[i] = cluster;
}

}  // namespace lidarclust
