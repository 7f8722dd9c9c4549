#pragma once
/// Connected components over the cells of a CellGrid: two cells are joined when some pair of
/// their points is linked, as decided by a Linker. Cells are sized so that all points of one
/// cell are linked to each other (side = link distance / sqrt(3)); each cell is then one
/// union-find element and a cell pair needs checking only until one linked pair is found, and
/// not at all once the two cells are already in one set (the grid method of Gunawan, "A faster
/// algorithm for DBSCAN", 2013, section 3.2).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include "lidarclust/core/column_bits.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/union_find.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust::detail {

/// Columns per parallel task (the result never depends on the split, only the speed does).
inline constexpr std::size_t kColumnGrain = 256;

/// Per-task buffers a Linker may fill: coordinates (and one more value) of candidate points.
struct LinkScratch {
  /// Candidate x, y, z, metres.
  std::vector<float> x, y, z;
  /// One more value per candidate (e.g. its range).
  std::vector<float> w;
  /// Empties all four.
  void Clear() {
    x.clear();
    y.clear();
    z.clear();
    w.clear();
  }
};

/// Sets `out` to the occupied columns at most `reach` columns from column k in x and in y, from
/// k on in (x, y) order (k itself included), in increasing order: what ColumnSweep::Near(k,
/// reach) lists with forward_only, read from the grid's column bitmap (`bits`, Usable; reach
/// at most 31, so a row segment is one mask).
inline void ForwardNearColumns(const CellGrid& grid, const ColumnBits& bits, std::size_t k,
                               std::int64_t reach, std::vector<NearColumn>& out) {
  out.clear();
  const CellCoord here = grid.ColumnCoord(k);
  for (std::int64_t dx = 0; dx <= reach && here.x + dx < grid.extent[0]; ++dx) {
    const std::int64_t y_low = std::max<std::int64_t>(dx == 0 ? here.y : here.y - reach, 0);
    const std::int64_t y_high = std::min(here.y + reach, grid.extent[1] - 1);
    std::uint32_t id = 0;
    for (std::uint64_t mask = bits.Row(here.x + dx, y_low, y_high, id); mask != 0;
         mask &= mask - 1U, ++id) {
      out.push_back({id, dx, y_low + std::countr_zero(mask) - here.y});
    }
  }
}

/// Joins the sets of a and b for a linking loop over `sets` (the caller's own forest):
/// ConcurrentUnionFind::Unite, or UniteUnshared when the loop's ParallelFor runs on the calling
/// thread alone (MaxThreads() <= 1; no other thread touches the sets then), where a locked
/// instruction per union would be a cost for nothing. The sets are the same either way.
class SetJoiner {
 public:
  explicit SetJoiner(ConcurrentUnionFind& sets)
      : sets_(sets), alone_(parallel::MaxThreads() <= 1) {}
  void operator()(std::uint32_t a, std::uint32_t b) const {
    if (alone_) {
      sets_.UniteUnshared(a, b);
    } else {
      sets_.Unite(a, b);
    }
  }

 private:
  ConcurrentUnionFind& sets_;
  bool alone_;
};

/// The first round of LinkNeighbourCells: joins every two touching cells (a face, an edge or a
/// corner in common) that the linker's LinkedAdjacent links, each pair once, from the cell first
/// in (x, y, z) order. Column by column: the 4 forward columns (x, y + 1) and (x + 1, y - 1 ..
/// y + 1) come in increasing key order as the column does, so one pointer per offset moving
/// forward through the column keys finds them (no column search); within a pair of columns, the
/// cells at z - 1 .. z + 1 of each cell follow from a pointer moving up the other column's cells,
/// and the cell above in the own column is the next cell.
template <class Linker>
void LinkTouchingCells(const CellGrid& grid, const Linker& linker, ConcurrentUnionFind& sets) {
  const std::size_t columns = grid.ColumnCount();
  const SetJoiner unite(sets);
  parallel::ParallelFor(0, columns, kColumnGrain, [&](std::size_t lo, std::size_t hi) {
    // Per offset (x + 1, y + d), d = -1, 0, 1: the first column key not below it so far.
    std::size_t next[3] = {lo, lo, lo};
    for (std::size_t k = lo; k < hi; ++k) {
      const CellCoord here = grid.ColumnCoord(k);
      std::size_t neighbour[4];
      int count = 0;
      if (k + 1 < columns && grid.column_key[k + 1] == grid.ColumnKey(here.x, here.y + 1)) {
        neighbour[count++] = k + 1;
      }
      if (here.x + 1 < grid.extent[0]) {
        for (int d = -1; d <= 1; ++d) {
          if (here.y + d < 0 || here.y + d >= grid.extent[1]) continue;
          const std::uint64_t target = grid.ColumnKey(here.x + 1, here.y + d);
          std::size_t& p = next[d + 1];
          while (p < columns && grid.column_key[p] < target) ++p;
          if (p < columns && grid.column_key[p] == target) neighbour[count++] = p;
        }
      }
      std::uint32_t low[4];  // per neighbour column: its first cell not below z - 1 so far
      for (int n = 0; n < count; ++n) low[n] = grid.column_begin[neighbour[n]];
      const std::uint32_t end_a = grid.column_begin[k + 1];
      for (std::uint32_t a = grid.column_begin[k]; a < end_a; ++a) {
        if (!linker.Active(a)) continue;
        std::uint32_t root_a = sets.Find(a);
        const auto try_link = [&](std::uint32_t b) {
          if (!linker.Active(b) || sets.Find(b) == root_a) return;
          if (linker.LinkedAdjacent(a, b)) {
            unite(a, b);
            root_a = sets.Find(a);
          }
        };
        const std::int32_t z = grid.cell_z[a];
        if (a + 1 < end_a && grid.cell_z[a + 1] == z + 1) try_link(a + 1);
        for (int n = 0; n < count; ++n) {
          const std::uint32_t end = grid.column_begin[neighbour[n] + 1];
          std::uint32_t& b = low[n];
          while (b < end && grid.cell_z[b] < z - 1) ++b;
          for (std::uint32_t c = b; c < end && grid.cell_z[c] <= z + 1; ++c) try_link(c);
        }
      }
    }
  });
}

/// Joins, in `sets` (one element per cell), every two cells of `grid` whose points the linker
/// links. The Linker provides:
///   bool Active(std::uint32_t cell): whether the cell takes part at all;
///   double ReachM(std::uint32_t cell): an upper bound, metres, on the distance of any linked
///     pair with one point in this cell (the same bound must hold seen from either cell);
///   bool Linked(a, b, const CellBox& box_a, const CellBox& box_b, double reach_m,
///     LinkScratch&): whether some point of cell a and some point of cell b are linked;
///   bool LinkedAdjacent(a, b): the same answer for two cells that touch (a face, an edge or a
///     corner), asked without boxes: with cells of side link distance / sqrt(3), every point of
///     one touching cell is within reach of the other's box, so a box test would drop nothing
///     and a direct check of the pairs, stopping at the first linked one, is cheaper.
/// Each unordered pair of cells is visited once, from the cell first in (x, y, z) order, in
/// parallel: first the pairs of touching cells (LinkTouchingCells), then (once most surfaces
/// are one set and their pairs need no check) the cells two or more apart, over columns.
template <class Linker>
void LinkNeighbourCells(const CellGrid& grid, const Linker& linker, ConcurrentUnionFind& sets) {
  LinkTouchingCells(grid, linker, sets);
  const double side = grid.cell_size_m;
  const auto gap = [](std::int64_t d) {
    const std::int64_t g = std::max<std::int64_t>(std::abs(d) - 1, 0);
    return static_cast<double>(g * g);
  };
  struct Neighbour {  // a column from this one on, within reach
    std::uint32_t column;
    std::uint32_t low;  // first of its cells not below the current cell's reach
    std::int64_t dx, dy;
    double gap_xy;
  };
  // The largest reach of any cell, in cells (the sweep's bound).
  double max_reach = 0.0;
  for (std::uint32_t c = 0; c < grid.CellCount(); ++c) {
    if (linker.Active(c)) max_reach = std::max(max_reach, linker.ReachM(c));
  }
  const auto max_reach_cells = static_cast<std::int64_t>(std::floor(max_reach / side)) + 1;
  // The column bitmap lists a row segment of at most 64 columns at once: used when it fits
  // and the reach is short (always, for a scan's grids); the sweep otherwise.
  const ColumnBits column_bits(grid);
  const bool use_bits = column_bits.Usable() && max_reach_cells <= 31;
  // After the first round: each cell's root then, and each column's common root (kNone when
  // its cells are in several sets). Pairs with equal snapshots need no check.
  constexpr std::uint32_t kNone = 0xFFFFFFFFU;
  const SetJoiner unite(sets);
  std::vector<std::uint32_t> root_after_touching(grid.CellCount());
  std::vector<std::uint32_t> column_root(grid.ColumnCount(), kNone);
  parallel::ParallelFor(0, grid.ColumnCount(), kColumnGrain, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      std::uint32_t common = kNone;
      for (std::uint32_t c = grid.column_begin[k]; c < grid.column_begin[k + 1]; ++c) {
        const std::uint32_t root = linker.Active(c) ? sets.Find(c) : kNone;
        root_after_touching[c] = root;
        common = c == grid.column_begin[k] || root == common ? root : kNone;
      }
      column_root[k] = common;
    }
  });
  parallel::ParallelFor(
      0, grid.ColumnCount(), kColumnGrain, [&](std::size_t columns_begin, std::size_t columns_end) {
        LinkScratch scratch;
        std::vector<Neighbour> columns;
        std::vector<NearColumn> near;
        ColumnSweep sweep(grid, max_reach_cells, /*forward_only=*/true);
        for (std::size_t k = columns_begin; k < columns_end; ++k) {
          const std::uint32_t first = grid.column_begin[k];
          const std::uint32_t last = grid.column_begin[k + 1];
          double column_reach = 0.0;
          for (std::uint32_t a = first; a < last; ++a) {
            if (linker.Active(a)) column_reach = std::max(column_reach, linker.ReachM(a));
          }
          if (column_reach <= 0.0) continue;
          const auto reach_cells = static_cast<std::int64_t>(std::floor(column_reach / side)) + 1;
          const CellCoord here = grid.ColumnCoord(k);
          columns.clear();
          // A column whose cells all had one root after the first round is skipped for every
          // neighbour column in that same set (the per-cell check below, hoisted).
          const std::uint32_t common_k = column_root[k];
          if (use_bits) ForwardNearColumns(grid, column_bits, k, reach_cells, near);
          for (const NearColumn& n : use_bits ? near : sweep.Near(k, reach_cells)) {
            if (common_k != kNone && column_root[n.column] == common_k) continue;
            const double gap_xy = gap(n.dx) + gap(n.dy);
            if (gap_xy * side * side >= column_reach * column_reach) continue;
            columns.push_back({n.column, grid.column_begin[n.column], n.dx, n.dy, gap_xy});
          }
          for (std::uint32_t a = first; a < last; ++a) {
            if (!linker.Active(a)) continue;
            const std::int32_t z = grid.cell_z[a];
            const double reach_sq = linker.ReachM(a) * linker.ReachM(a);
            const CellBox box_a = grid.Box(here.x, here.y, z);
            std::uint32_t root_a = sets.Find(a);
            const std::uint32_t snapshot_a = root_after_touching[a];
            for (Neighbour& n : columns) {
              if (column_root[n.column] == snapshot_a) continue;  // all in a's set already
              const std::uint32_t end = grid.column_begin[n.column + 1];
              while (n.low < end && grid.cell_z[n.low] < z - reach_cells) ++n.low;
              // The cells touching a (|dz| <= 1 in a touching column) were done in the first
              // round.
              const bool touching_column = n.dx <= 1 && n.dy >= -1 && n.dy <= 1;
              for (std::uint32_t b = n.column == k ? a + 1 : n.low;
                   b < end && grid.cell_z[b] <= z + reach_cells; ++b) {
                const std::int64_t dz = grid.cell_z[b] - z;
                if (touching_column && dz >= -1 && dz <= 1) continue;
                if (root_after_touching[b] == snapshot_a) continue;
                if ((n.gap_xy + gap(dz)) * side * side >= reach_sq) continue;
                if (!linker.Active(b) || sets.Find(b) == root_a) continue;
                if (linker.Linked(a, b, box_a,
                                  grid.Box(here.x + n.dx, here.y + n.dy, grid.cell_z[b]),
                                  std::sqrt(reach_sq), scratch)) {
                  unite(a, b);
                  root_a = sets.Find(a);
                }
              }
            }
          }
        }
      });
}

/// Numbers the sets of `sets` that `accept(root)` keeps as 0..K-1 in increasing order of
/// `first_index[root]` (the smallest cloud index of each set, given per root), returning the id
/// per element (kUnassigned for elements of rejected sets). Roots must be final.
template <class Accept>
[[nodiscard]] std::vector<std::int32_t> NumberSets(const ConcurrentUnionFind& sets,
                                                   const std::vector<std::uint32_t>& first_index,
                                                   const Accept& accept) {
  const std::size_t n = sets.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> order;  // (first index, root)
  for (std::uint32_t e = 0; e < n; ++e) {
    if (sets.Find(e) == e && accept(e)) order.emplace_back(first_index[e], e);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::int32_t> root_id(n, kUnassigned);
  for (std::size_t k = 0; k < order.size(); ++k) {
    root_id[order[k].second] = static_cast<std::int32_t>(k);
  }
  std::vector<std::int32_t> id(n);
  for (std::uint32_t e = 0; e < n; ++e) id[e] = root_id[sets.Find(e)];
  return id;
}

}  // namespace lidarclust::detail
