#pragma once
/// The nearest-point scan of one cell of a CellGrid, shared by the searches that give points to
/// the nearest cluster (ground remnants, fragment adoption).

#include <cstdint>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust::detail {

/// Updates (best_sq, best) with the points of cell `c` closer to `p` than sqrt(radius_sq):
/// nearest first, a tie to the smaller cloud index. best is a cloud index.
inline void ScanCellForNearest(const CellGrid& grid, std::uint32_t c, const Point3f& p,
                               float radius_sq, float& best_sq, std::uint32_t& best) {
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

}  // namespace lidarclust::detail
