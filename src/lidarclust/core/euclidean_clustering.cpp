#include "lidarclust/core/euclidean_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/union_find.hpp"
#include "lidarclust/core/voxel_hash.hpp"
#include "lidarclust/core/voxel_hash_link.hpp"

namespace lidarclust {
namespace {

using detail::CellGrid;

// Relative slack on distance bounds: covers float32 rounding of the squared distances (about
// 1e-7), so a cell bound never misses a pair that the float predicate accepts.
constexpr double kSlack = 1e-5;
constexpr float kInf = std::numeric_limits<float>::infinity();

using detail::CellBox;
using detail::LinkScratch;

// Squared distance in float32, summed in FLANN's L2_Simple order (x, then y, then z), so the
// strict comparison below decides ties exactly as PCL's radiusSearch does.
inline float SquaredDistance(float ax, float ay, float az, float bx, float by, float bz) {
  const float dx = ax - bx;
  const float dy = ay - by;
  const float dz = az - bz;
  float sum = dx * dx;
  sum += dy * dy;
  sum += dz * dz;
  return sum;
}

// Copies into `out` the points of cell c closer than reach_m to `box` (the others cannot be
// linked to any point in it), with their value of `per_point` when it is given.
inline void GatherNear(const CellGrid& grid, std::uint32_t c, const CellBox& box, double reach_m,
                       const float* per_point, LinkScratch& out) {
  out.Clear();
  for (std::uint32_t j = grid.cell_begin[c]; j < grid.cell_begin[c + 1]; ++j) {
    if (box.SquaredDistance(grid.x[j], grid.y[j], grid.z[j]) >= reach_m * reach_m) continue;
    out.x.push_back(grid.x[j]);
    out.y.push_back(grid.y[j]);
    out.z.push_back(grid.z[j]);
    if (per_point != nullptr) out.w.push_back(per_point[j]);
  }
}

// PCL's rule: neighbours when the squared distance is below tolerance^2 (FLANN keeps
// dist < radius, the radius being (double)tolerance squared, cast to float).
struct FixedLinker {
  const CellGrid& grid;
  float threshold_sq;
  double reach_m;

  [[nodiscard]] bool Active(std::uint32_t /*cell*/) const { return true; }
  [[nodiscard]] double ReachM(std::uint32_t /*cell*/) const { return reach_m; }
  [[nodiscard]] bool LinkedAdjacent(std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
      for (std::uint32_t j = grid.cell_begin[b]; j < grid.cell_begin[b + 1]; ++j) {
        if (SquaredDistance(grid.x[i], grid.y[i], grid.z[i], grid.x[j], grid.y[j], grid.z[j]) <
            threshold_sq) {
          return true;
        }
      }
    }
    return false;
  }
  [[nodiscard]] bool Linked(std::uint32_t a, std::uint32_t b, const CellBox& box_a,
                            const CellBox& box_b, double reach, LinkScratch& near_a) const {
    GatherNear(grid, b, box_a, reach, nullptr, near_a);
    const std::size_t m = near_a.x.size();
    if (m == 0) return false;
    const float* nx = near_a.x.data();
    const float* ny = near_a.y.data();
    const float* nz = near_a.z.data();
    for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
      const float x = grid.x[i];
      const float y = grid.y[i];
      const float z = grid.z[i];
      if (box_b.SquaredDistance(x, y, z) >= reach * reach) continue;
      int hit = 0;
      for (std::size_t c = 0; c < m; ++c) {
        hit |= static_cast<int>(SquaredDistance(x, y, z, nx[c], ny[c], nz[c]) < threshold_sq);
      }
      if (hit != 0) return true;
    }
    return false;
  }
};

// The tolerance growing with the range of the nearer point of each pair. Each point's squared
// tolerance is kept, t(r)^2 with t(r) = tolerance + growth * r in float: it is non-decreasing in
// r (so is each rounding), so the pair's min(t(r_i)^2, t(r_j)^2) is exactly t(min(r_i, r_j))^2,
// the squared tolerance of the nearer point.
struct GrowingLinker {
  const CellGrid& grid;
  std::vector<float> tolerance_sq;  // per sorted point, m^2
  std::vector<double> cell_reach;   // per cell

  [[nodiscard]] bool Active(std::uint32_t /*cell*/) const { return true; }
  [[nodiscard]] double ReachM(std::uint32_t cell) const { return cell_reach[cell]; }
  [[nodiscard]] bool LinkedAdjacent(std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1]; ++i) {
      for (std::uint32_t j = grid.cell_begin[b]; j < grid.cell_begin[b + 1]; ++j) {
        if (SquaredDistance(grid.x[i], grid.y[i], grid.z[i], grid.x[j], grid.y[j], grid.z[j]) <
            std::min(tolerance_sq[i], tolerance_sq[j])) {
          return true;
        }
      }
    }
    return false;
  }
  [[nodiscard]] bool Linked(std::uint32_t a, std::uint32_t b, const CellBox& box_a,
                            const CellBox& box_b, double reach, LinkScratch& near_a) const {
    GatherNear(grid, b, box_a, reach, tolerance_sq.data(), near_a);
    const std::size_t m = near_a.x.size();
    for (std::uint32_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1] && m > 0; ++i) {
      const float x = grid.x[i];
      const float y = grid.y[i];
      const float z = grid.z[i];
      if (box_b.SquaredDistance(x, y, z) >= reach * reach) continue;
      for (std::size_t c = 0; c < m; ++c) {
        if (SquaredDistance(x, y, z, near_a.x[c], near_a.y[c], near_a.z[c]) <
            std::min(tolerance_sq[i], near_a.w[c])) {
          return true;
        }
      }
    }
    return false;
  }
};

// The linker of one band's grid; `range_of` holds the range of every point by cloud index (the
// one computed for the band assignment: the same floats give the same norm).
GrowingLinker MakeGrowingLinker(const CellGrid& grid, const EuclideanParams& params,
                                const float* range_of) {
  GrowingLinker linker{grid, {}, {}};
  linker.tolerance_sq.resize(grid.PointCount());
  linker.cell_reach.resize(grid.CellCount());
  const float t0 = params.tolerance_m;
  const float growth = params.tolerance_growth_per_m;
  parallel::ParallelFor(0, grid.CellCount(), 1024, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t c = lo; c < hi; ++c) {
      float max_range = 0.0F;
      for (std::uint32_t i = grid.cell_begin[c]; i < grid.cell_begin[c + 1]; ++i) {
        const float range = range_of[grid.cloud_index[i]];
        const float t = t0 + growth * range;
        linker.tolerance_sq[i] = t * t;
        max_range = std::max(max_range, range);
      }
      linker.cell_reach[c] =
          (params.tolerance_m + static_cast<double>(params.tolerance_growth_per_m) * max_range) *
          (1.0 + kSlack);
    }
  });
  return linker;
}

// Range bands of the growing tolerance: each band's tolerance at its far edge is at most this
// many times the one at its near edge. A band's grid has cells sized by its near-edge
// tolerance, so its search reaches about kBandRatio * sqrt(3) cells instead of the
// (farthest tolerance / nearest tolerance) * sqrt(3) of one grid for the whole scan. Below
// 2 / sqrt(3) = 1.1547 (with the slack) that is under 2 cells: the second round of
// LinkNeighbourCells looks 2 cells out, not 3 (5 x 5 x 5 cells, not 7 x 7 x 7), for more and
// smaller grids. On KITTI 000008: 1.5 -> 57.8 M instructions, 1.25 -> 56.6 M, 1.15 -> 56.3 M,
// 1.1 -> 58.3 M (the clustering alone; same partition for any ratio).
constexpr double kBandRatio = 1.15;

// The labels of the growing tolerance. Band k holds the points with range in [low_k, high_k)
// (their home band); every pair whose nearer point lies in band k is searched in one grid over
// the points with range in [low_k, high_k + t(high_k)) (the farther point is at most t(high_k)
// beyond), whose cells of side t(low_k) / sqrt(3) are linked inside (every point there has a
// tolerance >= t(low_k)). The union-find elements are the cells of all bands; a point in two
// bands' grids joins its two cells. A point's bands are consecutive (low and grid end both grow
// with k), so it is joined band to band through its cell in the band before.
Labels GrowingClusters(const PointCloud& cloud, const Indices& subset,
                       const EuclideanParams& params) {
  // The range of every subset point, by cloud index (written for those, read only for those).
  const auto range_of = std::make_unique_for_overwrite<float[]>(cloud.size());
  float max_range = 0.0F;  // (the maximum in float, then widened: the widened floats' maximum)
  for (std::size_t k = 0; k < subset.size(); ++k) {
    const std::uint32_t i = subset[k];
    if (i >= cloud.size()) {
      throw std::invalid_argument("subset: index " + std::to_string(i) +
                                  " is out of range for a cloud of " +
                                  std::to_string(cloud.size()) + " points");
    }
    range_of[i] = cloud.points[i].norm();  // NaN or inf for non-finite points: in no band
    if (std::isfinite(range_of[i])) max_range = std::max(max_range, range_of[i]);
  }
  const double max_range_m = max_range;
  const double t0 = params.tolerance_m;
  const double growth = params.tolerance_growth_per_m;
  struct Band {
    double low;
    double t_low;
    Indices points;  // of the subset, in subset order
    detail::PointBounds bounds{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
  };
  std::vector<Band> bands;
  std::vector<double> grid_end;  // per band, increasing
  for (double low = 0.0; low <= max_range_m;) {
    const double t_low = t0 + growth * low;
    const double high = low + (kBandRatio - 1.0) * t_low / growth;
    bands.push_back({low, t_low, {}});
    grid_end.push_back((high + t0 + growth * high) * (1.0 + kSlack));
    low = high;
  }
  // Every band's points in one pass: a point's first band is the first whose grid ends above
  // its range, its last the last whose low edge is not above it. first_band[q]: the first band
  // whose grid ends above q steps (a point's first band is never before it). Steps of 1/8 m
  // (bands are metres wide): the scan past the table's band is rarely taken, so rarely
  // mispredicted.
  const double step = std::max(0.125, max_range_m / 4096.0);
  const double inverse_step = 1.0 / step;
  std::vector<std::size_t> first_band(static_cast<std::size_t>(max_range_m * inverse_step) + 1);
  for (std::size_t q = 0, b = 0; q < first_band.size(); ++q) {
    while (b < grid_end.size() && static_cast<double>(q) * step >= grid_end[b]) ++b;
    first_band[q] = b;
  }
  // The first and last band of every point of a band (written here for each, read only for
  // those): the passes below take membership from it, never from a recomputed range.
  // 16 bits suffice: each band's tolerance is kBandRatio times the one before, so from the
  // smallest float tolerance (1.4e-45 m) to float-maximum growth and range (t below 1.2e77 m)
  // there are at most ln(8.6e121) / ln(1.15), about 2,010, bands.
  struct BandSpan {
    std::uint16_t first;
    std::uint16_t last;
  };
  auto band_span = std::make_unique_for_overwrite<BandSpan[]>(cloud.size());
  for (std::size_t k = 0; k < subset.size(); ++k) {
    const float range = range_of[subset[k]];
    if (!std::isfinite(range)) {
      band_span[subset[k]] = {1, 0};  // in no band
      continue;
    }
    std::size_t b = first_band[static_cast<std::size_t>(double{range} * inverse_step)];
    while (b < grid_end.size() && double{range} >= grid_end[b]) ++b;
    const Point3f& p = cloud.points[subset[k]];
    const std::size_t first = b;
    for (; b < bands.size() && range >= bands[b].low; ++b) {
      Band& band = bands[b];
      band.points.push_back(subset[k]);
      for (int a = 0; a < 3; ++a) {
        band.bounds.min[a] = std::min(band.bounds.min[a], p[a]);
        band.bounds.max[a] = std::max(band.bounds.max[a], p[a]);
      }
    }
    band_span[subset[k]] = {static_cast<std::uint16_t>(first), static_cast<std::uint16_t>(b - 1)};
  }
  // The band points are finite (a finite range), in range (checked above) and, from a strictly
  // increasing subset, never repeated: their grids need no checking pass. Other subsets take
  // the checked build, which reports a repeated index.
  const bool increasing =
      std::adjacent_find(subset.begin(), subset.end(), std::greater_equal<>()) == subset.end();
  // Each band's cells linked inside it; then every band's cells in one forest, with each cell
  // joined to its root in the band and each point's cell to its cell in the band before.
  std::vector<detail::CellGrid> grids;
  std::vector<std::uint32_t> first_cell;  // per band, the id of its cell 0 in the forest
  std::vector<std::uint32_t> band_root;   // per forest element: its root within its band
  grids.reserve(bands.size());
  for (Band& band : bands) {
    const double side = band.t_low / std::sqrt(3.0) * (1.0 - kSlack);
    grids.push_back(increasing ? detail::BuildCellGridOfChecked(cloud, std::move(band.points),
                                                                band.bounds, side, "tolerance_m")
                               : detail::BuildCellGrid(cloud, band.points, side, "tolerance_m"));
    band.points = {};
    detail::CellGrid& grid = grids.back();
    ConcurrentUnionFind cells(grid.CellCount());
    detail::LinkNeighbourCells(grid, MakeGrowingLinker(grid, params, range_of.get()), cells);
    first_cell.push_back(static_cast<std::uint32_t>(band_root.size()));
    for (std::uint32_t c = 0; c < grid.CellCount(); ++c) {
      band_root.push_back(first_cell.back() + cells.Find(c));
    }
    // Only the cells, the cloud indices and the ranges are needed from here on.
    grid.x = {};
    grid.y = {};
    grid.z = {};
  }
  ConcurrentUnionFind forest(band_root.size());  // this function's own, used by this thread only
  for (std::uint32_t e = 0; e < band_root.size(); ++e) {
    if (band_root[e] != e) forest.UniteUnshared(e, band_root[e]);
  }
  // The cell of each point in the band before (written before it is read: a point's bands are
  // consecutive, so one past its first was preceded by the band before). After the last band it
  // is each point's cell in its home band (its last).
  auto previous_cell = std::make_unique_for_overwrite<std::uint32_t[]>(cloud.size());
  for (std::size_t b = 0; b < grids.size(); ++b) {
    const detail::CellGrid& grid = grids[b];
    for (std::uint32_t c = 0; c < grid.CellCount(); ++c) {
      const std::uint32_t element = first_cell[b] + c;
      for (std::uint32_t j = grid.cell_begin[c]; j < grid.cell_begin[c + 1]; ++j) {
        const std::uint32_t q = grid.cloud_index[j];
        if (b > band_span[q].first) forest.UniteUnshared(element, previous_cell[q]);
        previous_cell[q] = element;
      }
    }
  }
  const std::uint32_t* home_cell = previous_cell.get();
  const auto in_a_band = [&](std::uint32_t q) { return band_span[q].first <= band_span[q].last; };
  // Per set (on its root): the number of points and the smallest cloud index, each point counted
  // once (at its home cell), in subset order.
  std::vector<std::uint32_t> root(band_root.size());
  for (std::uint32_t e = 0; e < root.size(); ++e) root[e] = forest.Find(e);
  std::vector<std::uint32_t> set_size(band_root.size(), 0);
  std::vector<std::uint32_t> first_index(band_root.size(),
                                         std::numeric_limits<std::uint32_t>::max());
  for (const std::uint32_t q : subset) {
    if (!in_a_band(q)) continue;
    const std::uint32_t r = root[home_cell[q]];
    ++set_size[r];
    first_index[r] = std::min(first_index[r], q);
  }
  const std::vector<std::int32_t> id =
      detail::NumberSets(forest, first_index, [&](std::uint32_t r) {
        return set_size[r] > 0 && set_size[r] >= params.min_points &&
               set_size[r] <= params.max_points;
      });
  Labels labels(cloud.size(), kUnassigned);
  for (const std::uint32_t q : subset) {
    if (in_a_band(q)) labels[q] = id[home_cell[q]];
  }
  return labels;
}

}  // namespace

void EuclideanParams::Validate() const {
  if (!(tolerance_m > 0.0F) || !std::isfinite(tolerance_m)) {
    throw std::invalid_argument("tolerance_m: must be a finite distance > 0 m");
  }
  if (!(tolerance_growth_per_m >= 0.0F) || !std::isfinite(tolerance_growth_per_m)) {
    throw std::invalid_argument("tolerance_growth_per_m: must be finite and >= 0");
  }
  if (max_points < min_points) {
    throw std::invalid_argument("max_points: must be >= min_points");
  }
}

Labels EuclideanClusters(const PointCloud& cloud, const Indices& subset,
                         const EuclideanParams& params) {
  params.Validate();
  if (params.tolerance_growth_per_m > 0.0F) return GrowingClusters(cloud, subset, params);
  // Cells of side tolerance / sqrt(3), shrunk by the slack: any two points of one cell are
  // closer than the tolerance, so each cell is one union-find element.
  const double side = params.tolerance_m / std::sqrt(3.0) * (1.0 - kSlack);
  const CellGrid grid = detail::BuildCellGrid(cloud, subset, side, "tolerance_m");
  Labels labels(cloud.size(), kUnassigned);
  const std::size_t cells = grid.CellCount();
  if (cells == 0) return labels;

  ConcurrentUnionFind sets(cells);
  const auto tolerance = static_cast<double>(params.tolerance_m);
  const FixedLinker linker{grid, static_cast<float>(tolerance * tolerance),
                           tolerance * (1.0 + kSlack)};
  detail::LinkNeighbourCells(grid, linker, sets);

  // Size and smallest cloud index of each set, accumulated on its root.
  std::vector<std::size_t> set_size(cells, 0);
  std::vector<std::uint32_t> first_index(cells, std::numeric_limits<std::uint32_t>::max());
  for (std::uint32_t c = 0; c < cells; ++c) {
    const std::uint32_t root = sets.Find(c);
    set_size[root] += grid.CellSize(c);
    for (std::uint32_t i = grid.cell_begin[c]; i < grid.cell_begin[c + 1]; ++i) {
      first_index[root] = std::min(first_index[root], grid.cloud_index[i]);
    }
  }
  const std::vector<std::int32_t> cell_id =
      detail::NumberSets(sets, first_index, [&](std::uint32_t root) {
        return set_size[root] >= params.min_points && set_size[root] <= params.max_points;
      });
  parallel::ParallelFor(0, cells, 1024, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t c = lo; c < hi; ++c) {
      for (std::uint32_t i = grid.cell_begin[c]; i < grid.cell_begin[c + 1]; ++i) {
        labels[grid.cloud_index[i]] = cell_id[c];
      }
    }
  });
  return labels;
}

}  // namespace lidarclust
