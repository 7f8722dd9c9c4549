#include "lidarclust/core/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "lidarclust/core/dbscan_neighbourhood.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/union_find.hpp"
#include "lidarclust/core/voxel_hash.hpp"
#include "lidarclust/core/voxel_hash_link.hpp"

namespace lidarclust {
namespace {

using detail::CellBox;
using detail::CellGrid;
using detail::LinkScratch;
using detail::dbscan::AnyNeighbour;
using detail::dbscan::CountNeighbours;
using detail::dbscan::ExactNeighbours;
using detail::dbscan::ForEachNeighbourhood;
using detail::dbscan::kBoxTestFrom;
using detail::dbscan::kSlack;
using detail::dbscan::NearCell;
using detail::dbscan::ParallelOverColumns;
using detail::dbscan::Radius;

// One flag per sorted point of the grid: a cell of min_points points is all core; otherwise
// the point's neighbours are counted, touching cells first, stopping at min_points.
std::vector<std::uint8_t> CoreFlags(const CellGrid& grid, const DbscanParams& params) {
  const Radius r(params.eps_m);
  const std::size_t need = params.min_points;
  std::vector<std::uint8_t> core(grid.PointCount(), 0);
  for (std::uint32_t a = 0; a < grid.CellCount(); ++a) {
    if (grid.CellSize(a) >= need) {
      std::fill(core.begin() + grid.cell_begin[a], core.begin() + grid.cell_begin[a + 1], 1);
    }
  }
  const auto sparse = [&](std::uint32_t a) { return grid.CellSize(a) < need; };
  ParallelOverColumns(grid, [&](std::size_t k, detail::ColumnSweep& sweep,
                                std::vector<NearCell>& near) {
    ForEachNeighbourhood(
        grid, k, sweep, near, sparse, [&](std::uint32_t a, std::vector<NearCell>& nb) {
          std::size_t total = grid.CellSize(a);
          for (const NearCell& n : nb) total += grid.CellSize(n.cell);
          if (total < need) return;  // not enough points around for any core point
          std::stable_partition(nb.begin(), nb.end(), [](const NearCell& n) { return n.touching; });
          for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
            const float x = grid.x[i];
            const float y = grid.y[i];
            const float z = grid.z[i];
            std::size_t count = grid.CellSize(a);
            for (std::size_t c = 0; c < nb.size() && count < need; ++c) {
              const std::uint32_t b = nb[c].cell;
              // The box test pays only for cells of more than a few points.
              if (grid.CellSize(b) > kBoxTestFrom &&
                  grid.Box(nb[c].x, nb[c].y, nb[c].z).SquaredDistance(x, y, z) > r.reach_sq) {
                continue;
              }
              count +=
                  CountNeighbours(grid, grid.cell_begin[b], grid.cell_begin[b + 1], x, y, z, r);
            }
            core[i] = count >= need ? 1 : 0;
          }
        });
  });
  return core;
}

// Cells linked when some core point of one is a neighbour of some core point of the other.
struct CoreLinker {
  const CellGrid& grid;
  const std::vector<std::uint8_t>& core;
  const std::vector<std::uint8_t>& active;
  Radius r;
  double reach_m;

  [[nodiscard]] bool Active(std::uint32_t cell) const { return active[cell] != 0; }
  [[nodiscard]] double ReachM(std::uint32_t /*cell*/) const { return reach_m; }
  [[nodiscard]] bool LinkedAdjacent(std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
      if (core[i] == 0) continue;
      for (std::uint32_t j = grid.cell_begin[b]; j < grid.cell_begin[b + 1]; ++j) {
        if (core[j] != 0 && AnyNeighbour(&grid.x[j], &grid.y[j], &grid.z[j], 1, grid.x[i],
                                         grid.y[i], grid.z[i], r)) {
          return true;
        }
      }
    }
    return false;
  }
  [[nodiscard]] bool Linked(std::uint32_t a, std::uint32_t b, const CellBox& box_a,
                            const CellBox& box_b, double /*reach_m*/, LinkScratch& near_a) const {
    near_a.Clear();
    for (std::uint32_t j = grid.cell_begin[b]; j < grid.cell_begin[b + 1]; ++j) {
      if (core[j] == 0 || box_a.SquaredDistance(grid.x[j], grid.y[j], grid.z[j]) > r.reach_sq) {
        continue;
      }
      near_a.x.push_back(grid.x[j]);
      near_a.y.push_back(grid.y[j]);
      near_a.z.push_back(grid.z[j]);
    }
    if (near_a.x.empty()) return false;
    for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
      if (core[i] == 0 || box_b.SquaredDistance(grid.x[i], grid.y[i], grid.z[i]) > r.reach_sq) {
        continue;
      }
      if (AnyNeighbour(near_a.x.data(), near_a.y.data(), near_a.z.data(), near_a.x.size(),
                       grid.x[i], grid.y[i], grid.z[i], r)) {
        return true;
      }
    }
    return false;
  }
};

// Cells of side eps / sqrt(3), shrunk by the slack: all points of a cell are neighbours.
CellGrid MakeGrid(const PointCloud& cloud, const Indices& subset, const DbscanParams& params) {
  params.Validate();
  const auto eps = static_cast<double>(params.eps_m);
  return detail::BuildCellGrid(cloud, subset, eps / std::sqrt(3.0) * (1.0 - kSlack), "eps_m");
}

}  // namespace

void DbscanParams::Validate() const {
  if (!(eps_m > 0.0F) || !std::isfinite(eps_m)) {
    throw std::invalid_argument("eps_m: must be a finite distance > 0 m");
  }
  if (min_points < 1) throw std::invalid_argument("min_points: must be >= 1");
}

Labels Dbscan(const PointCloud& cloud, const Indices& subset, const DbscanParams& params) {
  const CellGrid grid = MakeGrid(cloud, subset, params);
  Labels labels(cloud.size(), kUnassigned);
  const std::size_t cells = grid.CellCount();
  if (cells == 0) return labels;
  const Radius r(params.eps_m);

  // 1. Core points, and the cells holding one (with all their core points in one cluster).
  const std::vector<std::uint8_t> core = CoreFlags(grid, params);
  std::vector<std::uint8_t> active(cells, 0);
  std::vector<std::uint8_t> all_core(cells, 1);
  for (std::uint32_t c = 0; c < cells; ++c) {
    for (std::uint32_t i = grid.cell_begin[c]; i < grid.cell_begin[c + 1]; ++i) {
      active[c] |= core[i];
      all_core[c] &= core[i];
    }
  }

  // 2. Clusters: components of the cells holding core points, numbered by first core point.
  ConcurrentUnionFind sets(cells);
  detail::LinkNeighbourCells(grid, CoreLinker{grid, core, active, r, std::sqrt(r.reach_sq)}, sets);
  std::vector<std::uint32_t> first_core(cells, std::numeric_limits<std::uint32_t>::max());
  for (std::uint32_t c = 0; c < cells; ++c) {
    const std::uint32_t root = sets.Find(c);
    for (std::uint32_t i = grid.cell_begin[c]; i < grid.cell_begin[c + 1]; ++i) {
      if (core[i] != 0) first_core[root] = std::min(first_core[root], grid.cloud_index[i]);
    }
  }
  const std::vector<std::int32_t> cell_id =
      detail::NumberSets(sets, first_core, [&](std::uint32_t root) { return active[root] != 0; });

  // 3. Labels: core points take their cell's cluster, border points the lowest cluster among
  // their core neighbours (their own cell's, if it has a core point, is one of them).
  parallel::ParallelFor(0, cells, 1024, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t c = lo; c < hi; ++c) {
      for (std::uint32_t i = grid.cell_begin[c]; i < grid.cell_begin[c + 1]; ++i) {
        if (core[i] != 0) labels[grid.cloud_index[i]] = cell_id[c];
      }
    }
  });
  ParallelOverColumns(
      grid, [&](std::size_t k, detail::ColumnSweep& sweep, std::vector<NearCell>& near) {
        const auto has_non_core = [&](std::uint32_t a) { return all_core[a] == 0; };
        ForEachNeighbourhood(
            grid, k, sweep, near, has_non_core, [&](std::uint32_t a, std::vector<NearCell>& nb) {
              // Candidate clusters in increasing id: the first with a core neighbour wins.
              std::erase_if(nb, [&](const NearCell& n) { return active[n.cell] == 0; });
              std::sort(nb.begin(), nb.end(), [&](const NearCell& l, const NearCell& rr) {
                return cell_id[l.cell] < cell_id[rr.cell];
              });
              for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
                if (core[i] != 0) continue;
                const float x = grid.x[i];
                const float y = grid.y[i];
                const float z = grid.z[i];
                std::int32_t best = active[a] != 0 ? cell_id[a] : kUnassigned;
                for (const NearCell& n : nb) {
                  const std::uint32_t b = n.cell;
                  if (best != kUnassigned && cell_id[b] >= best) break;
                  if (grid.CellSize(b) > kBoxTestFrom &&
                      grid.Box(n.x, n.y, n.z).SquaredDistance(x, y, z) > r.reach_sq) {
                    continue;
                  }
                  for (std::uint32_t j = grid.cell_begin[b]; j < grid.cell_begin[b + 1]; ++j) {
                    if (core[j] != 0 &&
                        ExactNeighbours(x, y, z, grid.x[j], grid.y[j], grid.z[j], r.eps_sq)) {
                      best = cell_id[b];
                      break;
                    }
                  }
                  if (best == cell_id[b]) break;
                }
                labels[grid.cloud_index[i]] = best;
              }
            });
      });
  return labels;
}

Indices DbscanCorePoints(const PointCloud& cloud, const Indices& subset,
                         const DbscanParams& params) {
  const CellGrid grid = MakeGrid(cloud, subset, params);
  const std::vector<std::uint8_t> core = CoreFlags(grid, params);
  Indices out;
  for (std::size_t i = 0; i < core.size(); ++i) {
    if (core[i] != 0) out.push_back(grid.cloud_index[i]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace lidarclust
