#include "lidarclust/core/dbscan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cluster_test_utils.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

using testing::ClusterCount;
using testing::RandomCloud;

// scikit-learn's dbscan_inner, written out over brute-force neighbourhoods: points visited in
// increasing cloud index, each new core point grows a cluster depth first.
Labels BruteForceDbscan(const PointCloud& cloud, const Indices& subset, double eps,
                        std::size_t min_points) {
  Indices sorted = subset;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const auto neighbours = [&](std::size_t s) {
    std::vector<std::size_t> out;
    for (std::size_t t = 0; t < n; ++t) {
      const Point3f& p = cloud.points[sorted[s]];
      const Point3f& q = cloud.points[sorted[t]];
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double d = static_cast<double>(p[a]) - static_cast<double>(q[a]);
        d2 += d * d;
      }
      if (d2 <= eps * eps) out.push_back(t);
    }
    return out;
  };
  std::vector<bool> is_core(n);
  for (std::size_t s = 0; s < n; ++s) is_core[s] = neighbours(s).size() >= min_points;
  std::vector<std::int32_t> local(n, -1);
  std::int32_t next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (local[s] != -1 || !is_core[s]) continue;
    std::vector<std::size_t> stack{s};
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      if (local[i] != -1) continue;
      local[i] = next;
      if (!is_core[i]) continue;
      for (const std::size_t v : neighbours(i)) {
        if (local[v] == -1) stack.push_back(v);
      }
    }
    ++next;
  }
  Labels labels(cloud.size(), kUnassigned);
  for (std::size_t s = 0; s < n; ++s) labels[sorted[s]] = local[s];
  return labels;
}

TEST(Dbscan, MatchesScikitLearnsAlgorithmOnRandomClouds) {
  struct Case {
    std::size_t n;
    float box_m;
    float eps_m;
    std::size_t min_points;
  };
  for (const Case c : {Case{3, 1.0F, 0.5F, 2}, Case{100, 3.0F, 0.5F, 3}, Case{800, 6.0F, 0.5F, 4},
                       Case{1500, 8.0F, 0.45F, 5}, Case{2000, 5.0F, 0.3F, 3},
                       Case{1500, 30.0F, 2.5F, 8}, Case{1000, 4.0F, 0.5F, 1}}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const PointCloud cloud = RandomCloud(c.n, c.box_m, seed);
      const DbscanParams params{c.eps_m, c.min_points};
      const Labels got = Dbscan(cloud, AllIndices(cloud.size()), params);
      EXPECT_EQ(got, BruteForceDbscan(cloud, AllIndices(cloud.size()), c.eps_m, c.min_points))
          << "n " << c.n << " seed " << seed;
    }
  }
}

TEST(Dbscan, BorderPointGoesToTheLowestNumberedClusterNotTheNearest) {
  // Two groups of 5 core points and, between them, a border point that neighbours one core
  // point of each group (0.82 m to the left one, 0.78 m to the right one).
  const auto make = [](bool left_first) {
    PointCloud cloud;
    for (const float side : {left_first ? -1.0F : 1.0F, left_first ? 1.0F : -1.0F}) {
      for (int i = 0; i < 5; ++i) cloud.points.emplace_back(side * (0.8F + 0.1F * i), 0, 0);
    }
    cloud.points.emplace_back(0.02F, 0, 0);
    cloud.points.emplace_back(9, 9, 9);  // noise
    return cloud;
  };
  const PointCloud left_first = make(true);
  EXPECT_EQ(Dbscan(left_first, AllIndices(12), {0.85F, 5}),
            (Labels{0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 0, kUnassigned}));
  const PointCloud right_first = make(false);
  EXPECT_EQ(Dbscan(right_first, AllIndices(12), {0.85F, 5}),
            (Labels{0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 0, kUnassigned}))
      << "now the right group is cluster 0, and the border point goes with it";
  EXPECT_EQ(Dbscan(right_first, AllIndices(12), {0.85F, 5}),
            BruteForceDbscan(right_first, AllIndices(12), 0.85F, 5));
}

TEST(Dbscan, EpsIsInclusive) {
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {0.5F, 0, 0}, {1.0F, 0, 0}};  // gaps of exactly 0.5
  EXPECT_EQ(Dbscan(cloud, AllIndices(3), {0.5F, 2}), (Labels{0, 0, 0}));
  EXPECT_EQ(Dbscan(cloud, AllIndices(3), {0.4999F, 2}), Labels(3, kUnassigned));
  // The middle point alone is core with min_points 3; the ends are its border points.
  EXPECT_EQ(Dbscan(cloud, AllIndices(3), {0.5F, 3}), (Labels{0, 0, 0}));
}

TEST(Dbscan, DuplicatesAndMinPointsOne) {
  PointCloud cloud;
  for (int i = 0; i < 4; ++i) cloud.points.emplace_back(1, 1, 1);
  cloud.points.emplace_back(7, 7, 7);
  EXPECT_EQ(Dbscan(cloud, AllIndices(5), {0.5F, 4}), (Labels{0, 0, 0, 0, kUnassigned}));
  EXPECT_EQ(Dbscan(cloud, AllIndices(5), {0.5F, 5}), Labels(5, kUnassigned));
  EXPECT_EQ(Dbscan(cloud, AllIndices(5), {0.5F, 1}), (Labels{0, 0, 0, 0, 1}));
}

TEST(Dbscan, EmptySinglePointSubsetAndNonFinite) {
  EXPECT_TRUE(Dbscan(PointCloud{}, {}, {}).empty());
  PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  EXPECT_EQ(Dbscan(cloud, {}, {}), Labels{kUnassigned});
  EXPECT_EQ(Dbscan(cloud, {0}, {}), Labels{kUnassigned});
  EXPECT_EQ(Dbscan(cloud, {0}, {0.5F, 1}), Labels{0});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points = {{0, 0, 0}, {nan, 0, 0}, {0.1F, 0, 0}, {0.2F, 0, 0}};
  EXPECT_EQ(Dbscan(cloud, AllIndices(4), {0.5F, 3}), (Labels{0, kUnassigned, 0, 0}));
  // Points outside the subset neither count as neighbours nor get a label.
  EXPECT_EQ(Dbscan(cloud, {0, 3}, {0.5F, 3}), Labels(4, kUnassigned));
  const PointCloud random = RandomCloud(1500, 6.0F, 5);
  Indices subset;
  for (std::uint32_t i = 0; i < random.size(); i += 2) subset.push_back(i);
  const Labels got = Dbscan(random, subset, {0.5F, 3});
  EXPECT_EQ(got, BruteForceDbscan(random, subset, 0.5, 3));
  EXPECT_EQ(Dbscan(random, Indices(subset.rbegin(), subset.rend()), {0.5F, 3}), got);
}

TEST(Dbscan, AllGroundMeansAnEmptySubsetAndNoCluster) {
  const PointCloud cloud = RandomCloud(1000, 20.0F, 4);
  EXPECT_EQ(Dbscan(cloud, {}, {}), Labels(1000, kUnassigned));
  EXPECT_TRUE(DbscanCorePoints(cloud, {}, {}).empty());
}

TEST(Dbscan, BadParametersNameTheField) {
  PointCloud cloud;
  cloud.points = {{0, 0, 0}};
  const auto message = [&](const DbscanParams& params, const Indices& subset) -> std::string {
    try {
      (void)Dbscan(cloud, subset, params);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_NE(message({0.0F, 10}, {}).find("eps_m"), std::string::npos);
  EXPECT_NE(message({-1.0F, 10}, {}).find("eps_m"), std::string::npos);
  EXPECT_NE(message({std::numeric_limits<float>::infinity(), 10}, {}).find("eps_m"),
            std::string::npos);
  EXPECT_NE(message({0.5F, 0}, {}).find("min_points"), std::string::npos);
  EXPECT_NE(message({}, {1}).find("subset"), std::string::npos);
  EXPECT_NE(message({1e-30F, 1}, {0}).find("no exception"), std::string::npos)
      << "one point fits any cell size";
}

TEST(Dbscan, SameLabelsForEveryThreadCount) {
  const PointCloud cloud = RandomCloud(200000, 40.0F, 13);
  const parallel::ThreadLimit allow(8);
  Labels first;
  for (const int threads : {1, 2, 3, 8}) {
    const Labels labels = parallel::WithThreads(threads, [&] {
      return Dbscan(cloud, AllIndices(cloud.size()), {0.5F, 5});
    });
    if (first.empty()) {
      first = labels;
      EXPECT_GT(ClusterCount(first), 50);
      EXPECT_GT(std::count(first.begin(), first.end(), kUnassigned), 1000) << "some noise";
    } else {
      EXPECT_EQ(labels, first) << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace lidarclust
