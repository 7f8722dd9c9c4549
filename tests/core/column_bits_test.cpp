#include "lidarclust/core/column_bits.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <tuple>
#include <vector>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust::detail {
namespace {

// A random grid of a few hundred points in x, y extents from 1 to 300 columns (rows shorter and
// longer than a word, sparse and dense).
CellGrid RandomGrid(std::mt19937& rng, float span_x, float span_y, int points) {
  std::uniform_real_distribution<float> ux(0.0F, span_x);
  std::uniform_real_distribution<float> uy(0.0F, span_y);
  std::uniform_real_distribution<float> uz(0.0F, 2.0F);
  PointCloud cloud;
  for (int k = 0; k < points; ++k) cloud.points.emplace_back(ux(rng), uy(rng), uz(rng));
  return BuildCellGrid(cloud, AllIndices(cloud.size()), 0.5, "cell");
}

TEST(PopCount, CountsTheSetBits) {
  // Against a bit-by-bit count, on the edges (none, all, single bits) and random words.
  const auto by_bits = [](std::uint64_t v) {
    int n = 0;
    for (int b = 0; b < 64; ++b) n += static_cast<int>((v >> b) & 1U);
    return n;
  };
  std::mt19937_64 rng(21);
  std::vector<std::uint64_t> words = {0, ~std::uint64_t{0}, std::uint64_t{1} << 63, 1};
  for (int i = 0; i < 1000; ++i) words.push_back(rng() & rng());  // sparse and dense words
  for (const std::uint64_t w : words) ASSERT_EQ(detail::PopCount(w), by_bits(w)) << w;
  static_assert(detail::PopCount(0xF0F0) == 8);
}

TEST(ColumnBits, RowsMatchFindColumn) {
  std::mt19937 rng(5);
  for (const auto& [sx, sy, n] :
       {std::tuple{0.1F, 0.1F, 3}, std::tuple{3.0F, 150.0F, 400}, std::tuple{150.0F, 3.0F, 400},
        std::tuple{40.0F, 70.0F, 2000}, std::tuple{10.0F, 10.0F, 5000}}) {
    const CellGrid grid = RandomGrid(rng, sx, sy, n);
    const ColumnBits bits(grid);
    ASSERT_TRUE(bits.Usable());
    const std::int64_t nx = grid.extent[0];
    const std::int64_t ny = grid.extent[1];
    std::uniform_int_distribution<std::int64_t> length(1, 64);
    for (std::int64_t x = 0; x < nx; ++x) {
      for (std::int64_t y0 = 0; y0 < ny; ++y0) {
        const std::int64_t y1 = std::min(ny - 1, y0 + length(rng) - 1);
        std::uint32_t k = 0;
        std::uint64_t mask = bits.Row(x, y0, y1, k);
        for (std::int64_t y = y0; y <= y1; ++y) {
          const std::uint32_t expected = grid.FindColumn(x, y);
          const bool set = (mask & 1U) != 0;
          ASSERT_EQ(set, expected != CellGrid::kNoColumn) << x << " " << y;
          if (set) {
            ASSERT_EQ(k, expected) << x << " " << y;
            ++k;
          }
          mask >>= 1U;
        }
      }
    }
  }
}

TEST(ReachBits, MatchesBruteForce) {
  std::mt19937 rng(6);
  for (const std::int64_t reach : {0, 1, 2, 3}) {
    const CellGrid grid = RandomGrid(rng, 30.0F, 45.0F, 150);
    const ReachBits near(grid, reach);
    ASSERT_TRUE(near.Usable());
    for (std::int64_t x = -reach - 2; x < grid.extent[0] + reach + 2; ++x) {
      for (std::int64_t y = -reach - 2; y < grid.extent[1] + reach + 2; ++y) {
        bool expected = false;
        for (std::size_t k = 0; k < grid.ColumnCount() && !expected; ++k) {
          const CellCoord c = grid.ColumnCoord(k);
          expected = std::abs(c.x - x) <= reach && std::abs(c.y - y) <= reach;
        }
        ASSERT_EQ(near.Near(x, y), expected) << reach << ": " << x << " " << y;
      }
    }
  }
}

}  // namespace
}  // namespace lidarclust::detail
