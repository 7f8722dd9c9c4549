#pragma once
/// The voxel index the clustering methods search instead of a KD-tree: the finite points of a
/// subset sorted by cubic cell key (x, then y, then z), the occupied cells as ranges of that
/// order and the occupied (x, y) columns as ranges of cells. Neighbouring columns are found by a
/// sweep that moves one pointer per row through the sorted column keys: the same answers as a
/// hash table from cell to points, with sequential instead of random memory access and no table
/// to build. Memory is linear in the points.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust::detail {

/// Integer cell coordinates, relative to the grid's lowest cell.
struct CellCoord {
  /// Column index along x.
  std::int64_t x = 0;
  /// Column index along y.
  std::int64_t y = 0;
  /// Cell index along z.
  std::int64_t z = 0;
};

/// An axis-aligned box, metres.
struct CellBox {
  /// Lower corner.
  double low[3] = {0.0, 0.0, 0.0};
  /// Upper corner.
  double high[3] = {0.0, 0.0, 0.0};

  /// Squared distance from (x, y, z) to the box (0 inside).
  [[nodiscard]] double SquaredDistance(float x, float y, float z) const {
    const double p[3] = {x, y, z};
    double sum = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double d = p[a] < low[a] ? low[a] - p[a] : (p[a] > high[a] ? p[a] - high[a] : 0.0);
      sum += d * d;
    }
    return sum;
  }
};

/// Occupied cells of side cell_size_m over the finite points of a subset.
struct CellGrid {
  /// Side of every cell, metres.
  double cell_size_m = 1.0;
  /// Lower corner of cell (0, 0, 0), metres (the subset's minimum on each axis).
  double origin_m[3] = {0.0, 0.0, 0.0};
  /// Bits of the cell key for y and for z (x takes the high bits): key = x << (y+z) | y << z | z.
  int bits_y = 0;
  /// Bits of the cell key for z.
  int bits_z = 0;
  /// Number of cells along x, y and z spanned by the points.
  std::int64_t extent[3] = {0, 0, 0};
  /// x of the points sorted by cell key (stable: within a cell in subset order), metres.
  std::vector<float> x;
  /// y of the sorted points, metres.
  std::vector<float> y;
  /// z of the sorted points, metres.
  std::vector<float> z;
  /// The cloud index of each sorted point.
  Indices cloud_index;
  /// Points of cell c: sorted positions cell_begin[c] .. cell_begin[c+1]-1 (size cells+1).
  std::vector<std::uint32_t> cell_begin;
  /// z cell coordinate of each cell.
  std::vector<std::int32_t> cell_z;
  /// Cells of column k: cell ids column_begin[k] .. column_begin[k+1]-1, increasing z.
  std::vector<std::uint32_t> column_begin;
  /// (x, y) of each column, as x << bits_y | y (increasing).
  std::vector<std::uint64_t> column_key;

  /// Marks a missing column.
  static constexpr std::uint32_t kNoColumn = 0xFFFFFFFFU;

  /// Number of sorted (finite subset) points.
  [[nodiscard]] std::size_t PointCount() const { return x.size(); }
  /// Number of occupied cells.
  [[nodiscard]] std::size_t CellCount() const { return cell_z.size(); }
  /// Number of occupied columns.
  [[nodiscard]] std::size_t ColumnCount() const { return column_key.size(); }
  /// Number of points of cell c.
  [[nodiscard]] std::uint32_t CellSize(std::size_t c) const {
    return cell_begin[c + 1] - cell_begin[c];
  }
  /// x and y cell coordinates of column k.
  [[nodiscard]] CellCoord ColumnCoord(std::size_t k) const {
    const std::uint64_t key = column_key[k];
    return {static_cast<std::int64_t>(key >> bits_y),
            static_cast<std::int64_t>(key & ((std::uint64_t{1} << bits_y) - 1U)), 0};
  }
  /// The box of the cell at column coordinates (cx, cy) and height cz.
  [[nodiscard]] CellBox Box(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    CellBox box;
    const std::int64_t c[3] = {cx, cy, cz};
    for (int a = 0; a < 3; ++a) {
      box.low[a] = origin_m[a] + cell_size_m * static_cast<double>(c[a]);
      box.high[a] = box.low[a] + cell_size_m;
    }
    return box;
  }
  /// The key of column (cx, cy), both within the extent.
  [[nodiscard]] std::uint64_t ColumnKey(std::int64_t cx, std::int64_t cy) const {
    return (static_cast<std::uint64_t>(cx) << bits_y) | static_cast<std::uint64_t>(cy);
  }
  /// The id of column (cx, cy), or kNoColumn when no point lies in it (a binary search; sweeps
  /// use ColumnSweep).
  [[nodiscard]] std::uint32_t FindColumn(std::int64_t cx, std::int64_t cy) const;
};

/// A column near another, with its offset in columns.
struct NearColumn {
  /// The column id.
  std::uint32_t column = 0;
  /// Its x offset, columns.
  std::int64_t dx = 0;
  /// Its y offset, columns.
  std::int64_t dy = 0;
};

/// Lists the columns near each column of a grid, for columns visited in increasing order, by
/// moving one pointer per x offset forward through the sorted column keys.
class ColumnSweep {
 public:
  /// A sweep of `grid` for reaches up to max_reach columns; with forward_only, only the columns
  /// from the current one on in (x, y) order (itself included) are listed.
  ColumnSweep(const CellGrid& grid, std::int64_t max_reach, bool forward_only);
  /// The occupied columns at most `reach` (<= max_reach) columns from column k in x and in y,
  /// in increasing order (valid until the next call). k must not decrease from call to call.
  const std::vector<NearColumn>& Near(std::size_t k, std::int64_t reach);

 private:
  const CellGrid& grid_;
  std::int64_t max_reach_;
  bool forward_only_;
  std::vector<std::size_t> row_;  // per x offset: first column at or after (x + dx, y - max)
  std::vector<NearColumn> near_;
};

/// Sorts the finite points of `subset` into cells of side cell_size_m (> 0). Non-finite points
/// are left out. Throws std::invalid_argument naming `size_field` when the points span more than
/// 2^30 cells along an axis or 2^63 in all (a cell far too small for the cloud's extent), and
/// naming "subset" when an index is out of range or repeated.
[[nodiscard]] CellGrid BuildCellGrid(const PointCloud& cloud, const Indices& subset,
                                     double cell_size_m, std::string_view size_field);

/// The exact smallest and largest coordinate of a set of points on each axis, metres.
struct PointBounds {
  /// Smallest x, y, z.
  std::array<float, 3> min{};
  /// Largest x, y, z.
  std::array<float, 3> max{};
};

/// BuildCellGrid for a subset its caller has checked already (every index in range and none
/// repeated, every point finite) and whose bounds it has taken: the same grid without the
/// checking pass. Still throws for cells too small for the extent.
[[nodiscard]] CellGrid BuildCellGridOfChecked(const PointCloud& cloud, Indices subset,
                                              const PointBounds& bounds, double cell_size_m,
                                              std::string_view size_field);

}  // namespace lidarclust::detail
