#include "lidarclust/core/voxel_hash.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "lidarclust/core/parallel.hpp"

namespace lidarclust::detail {
namespace {

// Points per parallel task; fixed so the work split never depends on the thread count.
constexpr std::size_t kGrain = 16384;
// Radix digits of at most this many bits: up to 2^20 points (a few scans) 11 bits, so fewer
// passes; above, 8 bits (256 buckets keep the scattered writes of a pass within reach of the
// TLB: the 10 M point grid build went from 1.24 s to 1.10 s here).
constexpr int kMaxDigitBitsSmall = 11;
constexpr int kMaxDigitBitsLarge = 8;
constexpr std::size_t kLargeSort = std::size_t{1} << 20;
// Cells along one axis at most: keeps the rounding of a cell coordinate in double arithmetic
// below 4e-7 of a cell, well inside the callers' slack (1e-6 of a cell or more).
constexpr double kMaxAxisCells = 1073741824.0;  // 2^30

// Radix sort words (cell keys, or keys and values packed). Allocated for overwrite: every word
// is written before it is read, and zero-filling first would be a pass over megabytes for
// nothing.
using Words = std::unique_ptr<std::uint64_t[]>;

struct FiniteSubset {
  Indices index;  // cloud indices of the finite subset points, in subset order
  std::array<float, 3> min{};
  std::array<float, 3> max{};
};

CellGrid BuildFromFinite(const PointCloud& cloud, FiniteSubset finite, double cell_size_m,
                         std::string_view size_field);

FiniteSubset CollectFinite(const PointCloud& cloud, const Indices& subset) {
  FiniteSubset out;
  out.index.reserve(subset.size());
  out.min.fill(std::numeric_limits<float>::infinity());
  out.max.fill(-std::numeric_limits<float>::infinity());
  const auto out_of_range = [&](std::uint32_t i) {
    return std::invalid_argument("subset: index " + std::to_string(i) +
                                 " is out of range for a cloud of " + std::to_string(cloud.size()) +
                                 " points");
  };
  // A strictly increasing subset (the usual case) has no repeats; others are checked.
  const bool increasing =
      std::adjacent_find(subset.begin(), subset.end(), std::greater_equal<>()) == subset.end();
  std::vector<bool> seen(increasing ? 0 : cloud.size(), false);
  for (const std::uint32_t i : subset) {
    if (i >= cloud.size()) throw out_of_range(i);
    if (!increasing) {
      if (seen[i]) throw std::invalid_argument("subset: index " + std::to_string(i) + " repeats");
      seen[i] = true;
    }
    const Point3f& p = cloud.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
    out.index.push_back(i);
    for (int a = 0; a < 3; ++a) {
      out.min[a] = std::min(out.min[a], p[a]);
      out.max[a] = std::max(out.max[a], p[a]);
    }
  }
  return out;
}

// LSD radix passes over bits [low_bit, low_bit + bits) of `words`, stable, carrying `payload`
// along when it is not null. Each pass counts digits per fixed chunk in parallel, takes the
// offsets digit by digit and chunk by chunk, then scatters each chunk in parallel: the same
// order as a serial pass, whatever the thread count.
void RadixPasses(Words& words, std::size_t n, Indices* payload, int low_bit, int bits) {
  const int max_digit_bits = n <= kLargeSort ? kMaxDigitBitsSmall : kMaxDigitBitsLarge;
  const int passes = (bits + max_digit_bits - 1) / max_digit_bits;
  const int digit_bits = (bits + passes - 1) / passes;
  const std::size_t buckets = std::size_t{1} << digit_bits;
  const std::uint64_t digit_mask = buckets - 1U;
  const std::size_t chunks = (n + kGrain - 1) / kGrain;
  Words words_tmp = std::make_unique_for_overwrite<std::uint64_t[]>(n);
  Indices payload_tmp(payload != nullptr ? n : 0);
  std::vector<std::size_t> offset(chunks * buckets);  // [chunk][digit]
  for (int pass = 0; pass < passes; ++pass) {
    const int shift = low_bit + pass * digit_bits;
    const auto for_chunks = [&](const auto& body) {
      parallel::ParallelFor(0, chunks, 1, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t c = lo; c < hi; ++c) body(c, c * kGrain, std::min(n, (c + 1) * kGrain));
      });
    };
    for_chunks([&](std::size_t c, std::size_t begin, std::size_t end) {
      std::size_t* count = &offset[c * buckets];
      std::fill(count, count + buckets, 0U);
      for (std::size_t i = begin; i < end; ++i) ++count[(words[i] >> shift) & digit_mask];
    });
    std::size_t sum = 0;
    for (std::size_t d = 0; d < buckets; ++d) {
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t count = offset[c * buckets + d];
        offset[c * buckets + d] = sum;
        sum += count;
      }
    }
    for_chunks([&](std::size_t c, std::size_t begin, std::size_t end) {
      std::size_t* next = &offset[c * buckets];
      for (std::size_t i = begin; i < end; ++i) {
        const std::size_t to = next[(words[i] >> shift) & digit_mask]++;
        words_tmp[to] = words[i];
        if (payload != nullptr) payload_tmp[to] = (*payload)[i];
      }
    });
    words.swap(words_tmp);
    if (payload != nullptr) payload->swap(payload_tmp);
  }
}

// Stable sort of (key, value) pairs on the low `bits` bits of the keys. When a key and a value
// fit in one 64-bit word they are sorted as one (half the scattered writes of two arrays).
void RadixSort(Words& keys, Indices& values, int bits) {
  const std::size_t n = values.size();
  if (bits == 0 || n < 2) return;
  const std::uint32_t largest = *std::max_element(values.begin(), values.end());
  const int value_bits = std::max(static_cast<int>(std::bit_width(largest)), 1);
  if (bits + value_bits > 64) {
    RadixPasses(keys, n, &values, 0, bits);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) keys[i] = (keys[i] << value_bits) | values[i];
  RadixPasses(keys, n, nullptr, value_bits, bits);
  const std::uint64_t value_mask = (std::uint64_t{1} << value_bits) - 1U;
  for (std::size_t i = 0; i < n; ++i) {
    values[i] = static_cast<std::uint32_t>(keys[i] & value_mask);
    keys[i] >>= value_bits;
  }
}

}  // namespace

CellGrid BuildCellGrid(const PointCloud& cloud, const Indices& subset, double cell_size_m,
                       std::string_view size_field) {
  return BuildFromFinite(cloud, CollectFinite(cloud, subset), cell_size_m, size_field);
}

CellGrid BuildCellGridOfChecked(const PointCloud& cloud, Indices subset, const PointBounds& bounds,
                                double cell_size_m, std::string_view size_field) {
  return BuildFromFinite(cloud, {std::move(subset), bounds.min, bounds.max}, cell_size_m,
                         size_field);
}

namespace {

CellGrid BuildFromFinite(const PointCloud& cloud, FiniteSubset finite, double cell_size_m,
                         std::string_view size_field) {
  CellGrid grid;
  grid.cell_size_m = cell_size_m;
  const std::size_t n = finite.index.size();
  grid.cell_begin.push_back(0);
  grid.column_begin.push_back(0);
  if (n == 0) return grid;

  int bits[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    grid.origin_m[a] = finite.min[a];
    const double cells =
        std::floor((static_cast<double>(finite.max[a]) - grid.origin_m[a]) / cell_size_m) + 1.0;
    if (!(cells <= kMaxAxisCells)) {
      throw std::invalid_argument(std::string(size_field) + ": cells of " +
                                  std::to_string(cell_size_m) +
                                  " m are too small for a cloud this large (over 2^30 cells "
                                  "along one axis)");
    }
    grid.extent[a] = static_cast<std::int64_t>(cells);
    bits[a] = std::bit_width(static_cast<std::uint64_t>(grid.extent[a] - 1));
  }
  if (bits[0] + bits[1] + bits[2] > 63) {
    throw std::invalid_argument(std::string(size_field) + ": cells of " +
                                std::to_string(cell_size_m) +
                                " m are too small for a cloud this large (over 2^63 cells)");
  }
  grid.bits_y = bits[1];
  grid.bits_z = bits[2];

  // Cell key of every point (in parallel; each key depends on its point only). The product with
  // the inverse side is monotone in the coordinate and off by far less than the callers' slack.
  const double inverse_side = 1.0 / cell_size_m;
  Words keys = std::make_unique_for_overwrite<std::uint64_t[]>(n);  // each written below
  parallel::ParallelFor(0, n, kGrain, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      const Point3f& p = cloud.points[finite.index[i]];
      std::uint64_t key = 0;
      for (int a = 0; a < 3; ++a) {
        // x >= origin, so truncation is the floor (and cheaper than it).
        const auto c = static_cast<std::int64_t>((static_cast<double>(p[a]) - grid.origin_m[a]) *
                                                 inverse_side);
        const std::int64_t cell = std::min(c, grid.extent[a] - 1);
        key = (key << bits[a]) | static_cast<std::uint64_t>(cell);
      }
      keys[i] = key;
    }
  });
  grid.cloud_index = std::move(finite.index);
  RadixSort(keys, grid.cloud_index, bits[0] + bits[1] + bits[2]);

  grid.x.resize(n);
  grid.y.resize(n);
  grid.z.resize(n);
  parallel::ParallelFor(0, n, kGrain, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      const Point3f& p = cloud.points[grid.cloud_index[i]];
      grid.x[i] = p.x();
      grid.y[i] = p.y();
      grid.z[i] = p.z();
    }
  });

  // Runs of equal keys are cells; runs of equal (x, y) are columns.
  const std::uint64_t z_mask = (std::uint64_t{1} << grid.bits_z) - 1U;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && keys[i] == keys[i - 1]) continue;
    if (i > 0) grid.cell_begin.push_back(static_cast<std::uint32_t>(i));
    grid.cell_z.push_back(static_cast<std::int32_t>(keys[i] & z_mask));
    const std::uint64_t column = keys[i] >> grid.bits_z;
    if (grid.column_key.empty() || grid.column_key.back() != column) {
      if (!grid.column_key.empty()) {
        grid.column_begin.push_back(static_cast<std::uint32_t>(grid.cell_z.size() - 1));
      }
      grid.column_key.push_back(column);
    }
  }
  grid.cell_begin.push_back(static_cast<std::uint32_t>(n));
  grid.column_begin.push_back(static_cast<std::uint32_t>(grid.cell_z.size()));
  return grid;
}

}  // namespace

std::uint32_t CellGrid::FindColumn(std::int64_t cx, std::int64_t cy) const {
  if (cx < 0 || cy < 0 || cx >= extent[0] || cy >= extent[1]) return kNoColumn;
  const std::uint64_t key = ColumnKey(cx, cy);
  const auto it = std::lower_bound(column_key.begin(), column_key.end(), key);
  return it != column_key.end() && *it == key ? static_cast<std::uint32_t>(it - column_key.begin())
                                              : kNoColumn;
}

ColumnSweep::ColumnSweep(const CellGrid& grid, std::int64_t max_reach, bool forward_only)
    : grid_(grid),
      max_reach_(max_reach),
      forward_only_(forward_only),
      row_(static_cast<std::size_t>(2 * max_reach + 1), 0) {}

const std::vector<NearColumn>& ColumnSweep::Near(std::size_t k, std::int64_t reach) {
  std::vector<NearColumn>& out = near_;
  out.clear();
  const CellCoord here = grid_.ColumnCoord(k);
  const std::vector<std::uint64_t>& keys = grid_.column_key;
  const auto end = keys.size();
  for (std::int64_t dx = forward_only_ ? 0 : -reach; dx <= reach; ++dx) {
    const std::int64_t x = here.x + dx;
    if (x < 0 || x >= grid_.extent[0]) continue;
    // The pointer only moves forward: the columns come in increasing (x, y) order.
    std::size_t& p = row_[static_cast<std::size_t>(dx + max_reach_)];
    const std::uint64_t target = grid_.ColumnKey(x, std::max<std::int64_t>(here.y - max_reach_, 0));
    for (int step = 0; step < 8 && p < end && keys[p] < target; ++step) ++p;
    if (p < end && keys[p] < target) {
      p = static_cast<std::size_t>(
          std::lower_bound(keys.begin() + static_cast<std::ptrdiff_t>(p), keys.end(), target) -
          keys.begin());
    }
    const std::int64_t y_low = forward_only_ && dx == 0 ? here.y : here.y - reach;
    const std::uint64_t low = grid_.ColumnKey(x, std::max<std::int64_t>(y_low, 0));
    const std::uint64_t high = grid_.ColumnKey(x, std::min(here.y + reach, grid_.extent[1] - 1));
    std::size_t q = p;
    while (q < end && keys[q] < low) ++q;
    for (; q < end && keys[q] <= high; ++q) {
      out.push_back({static_cast<std::uint32_t>(q), dx, grid_.ColumnCoord(q).y - here.y});
    }
  }
  return out;
}

}  // namespace lidarclust::detail
