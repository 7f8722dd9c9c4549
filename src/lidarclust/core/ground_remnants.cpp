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

// Side of a coarse occupancy cell, columns (>= 2, so that 3 x 3 columns span 2 x 2 of them).
constexpr std::int64_t kCoarse = 4;
// Coarse cells at most (beyond it, every ground point looks its columns up).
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
  Indices clustered;
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) clustered.push_back(i);
  }
  if (clustered.empty()) return;
  // Cells of side radius: every clustered point closer than it lies in the 3 x 3 x 3 cells
  // around the ground point's cell.
  const double side = params.radius_m;
  const detail::CellGrid grid = detail::BuildCellGrid(cloud, clustered, side, "radius_m");
  if (grid.CellCount() == 0) return;
  // Coarse cells of kCoarse x kCoarse columns, marked where any column is occupied: most ground
  // points are far from every cluster and need no column lookup at all.
  const std::int64_t nx = grid.extent[0];
  const std::int64_t ny = grid.extent[1];
  const std::int64_t coarse_nx = nx / kCoarse + 1;
  const std::int64_t coarse_ny = ny / kCoarse + 1;
  const bool coarse = coarse_nx * coarse_ny <= kMaxCoarseCells;
  std::vector<std::uint8_t> occupied(coarse ? static_cast<std::size_t>(coarse_nx * coarse_ny) : 0,
                                     0);
  if (coarse) {
    for (std::uint32_t k = 0; k < grid.ColumnCount(); ++k) {
      const detail::CellCoord c = grid.ColumnCoord(k);
      occupied[static_cast<std::size_t>((c.x / kCoarse) * coarse_ny + c.y / kCoarse)] = 1;
    }
  }
  const auto near_occupied = [&](std::int64_t cx, std::int64_t cy) {
    if (!coarse) return true;
    // The 3 x 3 columns around (cx, cy), clipped to the grid, lie in the coarse cells of its
    // corners (at most 2 x 2).
    if (cx + 1 < 0 || cy + 1 < 0 || cx - 1 >= nx || cy - 1 >= ny) return false;
    for (const std::int64_t x : {std::max<std::int64_t>(cx - 1, 0), std::min(cx + 1, nx - 1)}) {
      for (const std::int64_t y : {std::max<std::int64_t>(cy - 1, 0), std::min(cy + 1, ny - 1)}) {
        if (occupied[static_cast<std::size_t>((x / kCoarse) * coarse_ny + y / kCoarse)] != 0) {
          return true;
        }
      }
    }
    return false;
  };
  const auto column = [&](std::int64_t cx, std::int64_t cy) {
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) return detail::CellGrid::kNoColumn;
    return grid.FindColumn(cx, cy);
  };
  const float radius_sq = params.radius_m * params.radius_m;
  std::vector<std::pair<std::uint32_t, std::int32_t>> attached;  // (ground point, cluster)
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != kGround) continue;
    const Point3f& p = cloud.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
    const auto cell = [&](int a) {
      return static_cast<std::int64_t>(
          std::floor((static_cast<double>(p[a]) - grid.origin_m[a]) / side));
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
