#pragma once
/// Bitmaps over the (x, y) columns of a CellGrid for the nearest-cluster searches (ground
/// remnants, fragment adoption): the occupied columns of a row segment from one or two words
/// and a popcount instead of a binary search per column, and the columns within reach of an
/// occupied one, so that a point far from every cluster is rejected by one bit test.

#include <bit>
#include <cstdint>
#include <vector>

#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust::detail {

/// std::popcount, inline: on baseline x86-64 (no POPCNT instruction) std::popcount is a call
/// into libgcc (0.8 % of the default pipeline's time in perf); this is the same count as the
/// classic sum of bit fields, in a few instructions and no call.
[[nodiscard]] constexpr int PopCount(std::uint64_t v) {
#if defined(__POPCNT__)
  return std::popcount(v);
#else
  v = v - ((v >> 1U) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2U) & 0x3333333333333333ULL);
  v = (v + (v >> 4U)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<int>((v * 0x0101010101010101ULL) >> 56U);
#endif
}

/// One bit per column of a grid (bit x * ny + y), with the number of set bits before each word:
/// column ids follow (x, y) order, so the id of an occupied column is its rank.
class ColumnBits {
 public:
  /// Columns at most (2^28 bits, 32 MB; beyond it Usable() is false).
  static constexpr std::int64_t kMaxColumns = std::int64_t{1} << 28;

  /// The bitmap of `grid`'s occupied columns (empty when the grid spans over kMaxColumns).
  explicit ColumnBits(const CellGrid& grid) : ny_(grid.extent[1]) {
    const std::int64_t nx = grid.extent[0];
    if (nx * ny_ > kMaxColumns) return;
    const auto words = static_cast<std::size_t>((nx * ny_ >> 6) + 1);
    words_.assign(words, 0);
    before_.resize(words);
    for (std::size_t k = 0; k < grid.ColumnCount(); ++k) {
      const CellCoord c = grid.ColumnCoord(k);
      const auto bit = static_cast<std::uint64_t>(c.x * ny_ + c.y);
      words_[bit >> 6] |= std::uint64_t{1} << (bit & 63U);
    }
    std::uint32_t count = 0;
    for (std::size_t w = 0; w < words; ++w) {
      before_[w] = count;
      count += static_cast<std::uint32_t>(PopCount(words_[w]));
    }
  }

  /// False when the grid was too large for the bitmap.
  [[nodiscard]] bool Usable() const { return !words_.empty(); }

  /// The occupied columns y_first .. y_last of row x (within the extent, at most 64 of them) as
  /// a mask, bit t for column y_first + t; first_id is set to the id of its lowest set bit (the
  /// others follow one by one).
  [[nodiscard]] std::uint64_t Row(std::int64_t x, std::int64_t y_first, std::int64_t y_last,
                                  std::uint32_t& first_id) const {
    const auto first = static_cast<std::uint64_t>(x * ny_ + y_first);
    const auto count = static_cast<unsigned>(y_last - y_first + 1);
    const std::size_t w = first >> 6;
    const unsigned s = first & 63U;
    std::uint64_t mask = words_[w] >> s;
    if (s + count > 64U) mask |= words_[w + 1] << (64U - s);  // s > 0 here
    if (count < 64U) mask &= (std::uint64_t{1} << count) - 1U;
    first_id = before_[w] +
               static_cast<std::uint32_t>(PopCount(words_[w] & ((std::uint64_t{1} << s) - 1U)));
    return mask;
  }

 private:
  std::int64_t ny_;
  std::vector<std::uint64_t> words_;
  std::vector<std::uint32_t> before_;
};

/// One bit per column of a grid extended by `reach` columns on every side, set where an
/// occupied column lies at most `reach` columns away in x and in y.
class ReachBits {
 public:
  /// The columns within `reach` (>= 0) of `grid`'s occupied ones; empty (Usable() false) when
  /// the extended grid spans over ColumnBits::kMaxColumns.
  ReachBits(const CellGrid& grid, std::int64_t reach)
      : reach_(reach), nx_(grid.extent[0] + 2 * reach), ny_(grid.extent[1] + 2 * reach) {
    if (nx_ * ny_ > ColumnBits::kMaxColumns) return;
    words_.assign(static_cast<std::size_t>((nx_ * ny_ >> 6) + 1), 0);
    const auto span = static_cast<unsigned>(2 * reach + 1);
    const std::uint64_t run = span >= 64U ? ~std::uint64_t{0} : (std::uint64_t{1} << span) - 1U;
    for (std::size_t k = 0; k < grid.ColumnCount(); ++k) {
      const CellCoord c = grid.ColumnCoord(k);
      // Rows c.x - reach .. c.x + reach of the extended grid are c.x .. c.x + 2 reach; columns
      // c.y - reach .. c.y + reach are c.y .. c.y + 2 reach.
      for (std::int64_t x = c.x; x <= c.x + 2 * reach; ++x) {
        SetRun(static_cast<std::uint64_t>(x * ny_ + c.y), span, run);
      }
    }
  }

  /// False when the extended grid was too large for the bitmap.
  [[nodiscard]] bool Usable() const { return !words_.empty(); }

  /// Whether an occupied column lies at most `reach` columns from column (cx, cy) (any
  /// coordinates; false outside the extended grid).
  [[nodiscard]] bool Near(std::int64_t cx, std::int64_t cy) const {
    const std::int64_t x = cx + reach_;
    const std::int64_t y = cy + reach_;
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return false;
    const auto bit = static_cast<std::uint64_t>(x * ny_ + y);
    return (words_[bit >> 6] >> (bit & 63U) & 1U) != 0;
  }

 private:
  // Sets bits first .. first + span - 1 (span <= 64, run its mask).
  void SetRun(std::uint64_t first, unsigned span, std::uint64_t run) {
    const std::size_t w = first >> 6;
    const unsigned s = first & 63U;
    words_[w] |= run << s;
    if (s + span > 64U) words_[w + 1] |= run >> (64U - s);  // s > 0 here
  }

  std::int64_t reach_;
  std::int64_t nx_;
  std::int64_t ny_;
  std::vector<std::uint64_t> words_;
};

}  // namespace lidarclust::detail
