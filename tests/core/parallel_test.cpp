#include "lidarclust/core/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace lidarclust::parallel {
namespace {

using Chunk = std::pair<std::size_t, std::size_t>;

// Every chunk ParallelFor hands out, in order of their begin.
std::vector<Chunk> ChunksOf(std::size_t begin, std::size_t end, std::size_t grain,
                            Chunking chunking) {
  std::mutex mutex;
  std::vector<Chunk> chunks;
  ParallelFor(
      begin, end, grain,
      [&](std::size_t lo, std::size_t hi) {
        const std::lock_guard lock(mutex);
        chunks.emplace_back(lo, hi);
      },
      chunking);
  std::sort(chunks.begin(), chunks.end());
  return chunks;
}

TEST(ParallelFor, ChunksCoverTheRangeOnceForEveryThreadCount) {
  const ThreadLimit allow(8);
  for (const int threads : {1, 2, 3, 8}) {
    for (const Chunking chunking : {Chunking::kAuto, Chunking::kSimple}) {
      for (const auto& [begin, end, grain] :
           std::vector<std::array<std::size_t, 3>>{{0, 1, 1},
                                                   {5, 6, 100},
                                                   {0, 1000, 1},
                                                   {3, 100003, 64},
                                                   {7, 20000, 1024},
                                                   {0, 999, 1000}}) {
        const auto chunks =
            WithThreads(threads, [&] { return ChunksOf(begin, end, grain, chunking); });
        ASSERT_FALSE(chunks.empty());
        EXPECT_EQ(chunks.front().first, begin);
        EXPECT_EQ(chunks.back().second, end);
        for (std::size_t c = 0; c < chunks.size(); ++c) {
          EXPECT_LT(chunks[c].first, chunks[c].second);
          if (c + 1 < chunks.size()) {
            EXPECT_EQ(chunks[c].second, chunks[c + 1].first);
          }
          if (chunking == Chunking::kSimple) {
            EXPECT_LE(chunks[c].second - chunks[c].first, grain);
          }
#if LIDARCLUST_PARALLEL_STD
          if (chunking == Chunking::kSimple && c + 1 < chunks.size()) {
            EXPECT_EQ(chunks[c].second - chunks[c].first, grain);
          }
          if (chunking == Chunking::kAuto && c + 1 < chunks.size()) {
            EXPECT_GE(chunks[c].second - chunks[c].first, grain);
          }
#endif
        }
      }
    }
  }
}

TEST(ParallelFor, EmptyRangeCallsNothing) {
  bool called = false;
  ParallelFor(4, 4, 1, [&](std::size_t, std::size_t) { called = true; });
  ParallelFor(5, 4, 1, [&](std::size_t, std::size_t) { called = true; });
  ParallelForEach(3, 3, [&](std::size_t) { called = true; });
  EXPECT_FALSE(called);
}

TEST(ParallelFor, EachIndexOnceAndTheSameSumForEveryThreadCount) {
  const ThreadLimit allow(8);
  const std::size_t n = 200000;
  for (const int threads : {1, 2, 8}) {
    std::vector<int> seen(n, 0);
    std::vector<double> values(n, 0.0);
    WithThreads(threads, [&] {
      ParallelForEach(0, n, [&](std::size_t i) {
        ++seen[i];
        values[i] = 0.5 * static_cast<double>(i);
      });
    });
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<std::ptrdiff_t>(n));
    EXPECT_EQ(std::accumulate(values.begin(), values.end(), 0.0),
              0.25 * static_cast<double>(n) * static_cast<double>(n - 1));
  }
}

TEST(ParallelFor, UsesAtMostTheLimitOfThreadsTheCallerAmongThem) {
  const ThreadLimit allow(8);
  for (const int threads : {1, 2, 3, 8}) {
    std::mutex mutex;
    std::set<std::thread::id> ids;
    WithThreads(threads, [&] {
      EXPECT_EQ(MaxThreads(), threads);
      ParallelFor(0, 4096, 1, [&](std::size_t lo, std::size_t hi) {
        volatile double sink = 0.0;  // some work, so that several threads get chunks
        for (std::size_t i = lo; i < hi; ++i) {
          for (int r = 0; r < 200; ++r) sink = sink + static_cast<double>(i * r);
        }
        const std::lock_guard lock(mutex);
        ids.insert(std::this_thread::get_id());
      });
    });
    EXPECT_GE(ids.size(), 1U);
    EXPECT_LE(ids.size(), static_cast<std::size_t>(threads));
    if (threads == 1) {
      EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
    }
  }
}

TEST(ParallelFor, ExceptionOfABodyReachesTheCaller) {
  const ThreadLimit allow(4);
  for (const int threads : {1, 4}) {
    WithThreads(threads, [&] {
      EXPECT_THROW(ParallelFor(0, 10000, 10,
                               [](std::size_t lo, std::size_t hi) {
                                 if (lo <= 5000 && 5000 < hi) throw std::runtime_error("chunk");
                               }),
                   std::runtime_error);
      EXPECT_THROW(ParallelForEach(0, 100,
                                   [](std::size_t i) {
                                     if (i == 99) throw std::invalid_argument("index");
                                   }),
                   std::invalid_argument);
      // And the layer still works afterwards.
      std::atomic<std::size_t> sum{0};
      ParallelForEach(0, 1000, [&](std::size_t i) { sum += i; });
      EXPECT_EQ(sum.load(), 999U * 1000U / 2U);
    });
  }
}

TEST(ParallelFor, NestedLoopsGiveTheSameResult) {
  const ThreadLimit allow(4);
  const std::size_t rows = 37, cols = 1001;
  for (const int threads : {1, 4}) {
    std::vector<std::size_t> cell(rows * cols, 0);
    WithThreads(threads, [&] {
      ParallelForEach(0, rows, [&](std::size_t r) {
        ParallelFor(0, cols, 16, [&](std::size_t lo, std::size_t hi) {
          for (std::size_t c = lo; c < hi; ++c) cell[r * cols + c] = r * c;
        });
      });
    });
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < cols; ++c) ASSERT_EQ(cell[r * cols + c], r * c);
    }
  }
}

TEST(ThreadLimit, SmallestActiveLimitWinsAndZeroLeavesTheDefault) {
  const int before = MaxThreads();
  {
    const ThreadLimit none(0);
    EXPECT_EQ(MaxThreads(), before);
  }
  {
    const ThreadLimit five(5);
    const ThreadLimit two(2);
    EXPECT_EQ(MaxThreads(), 2);
    EXPECT_EQ(WithThreads(1, [] { return MaxThreads(); }), 1);
  }
  {
    const ThreadLimit three(3);
    EXPECT_EQ(WithThreads(3, [] { return MaxThreads(); }), 3);
    EXPECT_EQ(WithThreads(1, [] { return MaxThreads(); }), 1);
  }
  EXPECT_EQ(MaxThreads(), before);
  EXPECT_GE(DefaultThreads(), 1);
  EXPECT_THROW(ThreadLimit(-1), std::invalid_argument);
}

}  // namespace
}  // namespace lidarclust::parallel
