#include "lidarclust/core/union_find.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

// Component of every element under a list of unions, by relabelling (quadratic, obviously right).
std::vector<std::uint32_t> NaiveComponents(std::size_t n,
                                           const std::vector<std::pair<int, int>>& unions) {
  std::vector<std::uint32_t> label(n);
  for (std::size_t i = 0; i < n; ++i) label[i] = static_cast<std::uint32_t>(i);
  for (const auto& [a, b] : unions) {
    const std::uint32_t from = std::max(label[a], label[b]);
    const std::uint32_t to = std::min(label[a], label[b]);
    for (auto& l : label) {
      if (l == from) l = to;
    }
  }
  return label;
}

std::vector<std::pair<int, int>> RandomUnions(int n, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<std::pair<int, int>> unions;
  for (int i = 0; i < count; ++i) unions.emplace_back(pick(rng), pick(rng));
  return unions;
}

TEST(ConcurrentUnionFind, SingletonsAtStart) {
  const ConcurrentUnionFind sets(5);
  EXPECT_EQ(sets.size(), 5U);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(sets.Find(i), i);
  EXPECT_FALSE(sets.Same(1, 2));
}

TEST(ConcurrentUnionFind, RootIsTheSmallestElementAndUniteReportsMerges) {
  ConcurrentUnionFind sets(10);
  EXPECT_TRUE(sets.Unite(7, 3));
  EXPECT_TRUE(sets.Unite(9, 7));
  EXPECT_FALSE(sets.Unite(3, 9));
  EXPECT_TRUE(sets.Unite(5, 9));
  for (const std::uint32_t e : {3U, 5U, 7U, 9U}) EXPECT_EQ(sets.Find(e), 3U);
  EXPECT_EQ(sets.Find(4), 4U);
  EXPECT_TRUE(sets.Same(5, 7));
}

TEST(ConcurrentUnionFind, MatchesNaiveRelabelling) {
  for (const int n : {1, 2, 50, 400}) {
    const auto unions = RandomUnions(n, n / 2 + 1, static_cast<std::uint32_t>(n));
    ConcurrentUnionFind sets(n);
    for (const auto& [a, b] : unions) sets.Unite(a, b);
    const auto expected = NaiveComponents(n, unions);
    for (int i = 0; i < n; ++i) EXPECT_EQ(sets.Find(i), expected[i]) << "n " << n << " i " << i;
  }
}

TEST(ConcurrentUnionFind, UnsharedUnionsGiveTheSameSetsAndAnswers) {
  for (const int n : {1, 2, 50, 400}) {
    const auto unions = RandomUnions(n, n / 2 + 1, static_cast<std::uint32_t>(n) + 7U);
    ConcurrentUnionFind shared(n);
    ConcurrentUnionFind unshared(n);
    for (const auto& [a, b] : unions) {
      EXPECT_EQ(unshared.UniteUnshared(a, b), shared.Unite(a, b)) << a << " " << b;
    }
    const auto expected = NaiveComponents(n, unions);
    for (int i = 0; i < n; ++i) EXPECT_EQ(unshared.Find(i), expected[i]) << "n " << n << " i " << i;
  }
}

TEST(ConcurrentUnionFind, ConcurrentUnionsGiveTheSameSets) {
  const int n = 5000;
  const auto unions = RandomUnions(n, 4000, 99);
  const auto expected = NaiveComponents(n, unions);
  const parallel::ThreadLimit allow(8);
  for (const int threads : {1, 2, 8}) {
    ConcurrentUnionFind sets(n);
    parallel::WithThreads(threads, [&] {
      parallel::ParallelFor(0, unions.size(), 64, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) sets.Unite(unions[i].first, unions[i].second);
      });
    });
    for (int i = 0; i < n; ++i) ASSERT_EQ(sets.Find(i), expected[i]) << threads << " threads";
  }
}

}  // namespace
}  // namespace lidarclust
