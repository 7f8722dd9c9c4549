#include "lidarclust/core/fragment_adoption.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust {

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
  Indices clustered;
  Indices loose;
  for (std::uint32_t i = 0; i < labels.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    if (labels[i] >= 0) clustered.push_back(i);
    if (labels[i] == kUnassigned) loose.push_back(i);
  }
  if (clustered.empty() || loose.empty()) return;
  // Cells of side radius_m (a hair over, so that rounding never hides a point): a clustered
  // point closer than the reach r lies within ceil(r / side) cells of the loose point's cell.
  const double side = static_cast<double>(params.radius_m) * (1.0 + 1e-6);
  const detail::CellGrid grid = detail::BuildCellGrid(cloud, clustered, side, "radius_m");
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
    const auto search_column = [&](std::uint32_t k) {
      for (std::uint32_t c = grid.column_begin[k]; c < grid.column_begin[k + 1]; ++c) {
        if (grid.cell_z[c] < z_first) continue;
        if (grid.cell_z[c] > z_last) break;
        for (std::uint32_t j = grid.cell_begin[c]; j < grid.cell_begin[c + 1]; ++j) {
          const float ex = grid.x[j] - p.x();
          const float ey = grid.y[j] - p.y();
          const float ez = grid.z[j] - p.z();
          const float d_sq = ex * ex + ey * ey + ez * ez;
          const std::uint32_t q = grid.cloud_index[j];
          if (d_sq < reach_sq && (d_sq < best_sq || (d_sq == best_sq && q < best))) {
            best_sq = d_sq;
            best = q;
          }
        }
      }
    };
    // The window's columns one by one, or every occupied column when the window is larger
    // than their count (a far point's reach can span the whole grid).
    const double window =
        static_cast<double>(x_last - x_first + 1) * static_cast<double>(y_last - y_first + 1);
    if (window <= static_cast<double>(grid.ColumnCount())) {
      for (std::int64_t cx = std::max<std::int64_t>(x_first, 0);
           cx <= std::min(x_last, grid.extent[0] - 1); ++cx) {
        for (std::int64_t cy = std::max<std::int64_t>(y_first, 0);
             cy <= std::min(y_last, grid.extent[1] - 1); ++cy) {
          const std::uint32_t k = grid.FindColumn(cx, cy);
          if (k != detail::CellGrid::kNoColumn) search_column(k);
        }
      }
    } else {
      for (std::uint32_t k = 0; k < grid.ColumnCount(); ++k) {
        const detail::CellCoord c = grid.ColumnCoord(k);
        if (c.x >= x_first && c.x <= x_last && c.y >= y_first && c.y <= y_last) search_column(k);
      }
    }
    if (best != std::numeric_limits<std::uint32_t>::max()) adopted.emplace_back(i, labels[best]);
  }
  for (const auto& [i, cluster] : adopted) labels[i] = cluster;
}

}  // namespace lidarclust
