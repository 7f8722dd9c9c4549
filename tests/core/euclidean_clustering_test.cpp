#include "lidarclust/core/euclidean_clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cluster_test_utils.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

using testing::BruteForceComponents;
using testing::ClusterCount;
using testing::PartitionDifference;
using testing::RandomCloud;

// The neighbour rule as documented in EuclideanParams, written out independently.
struct DocumentedRule {
  const PointCloud& cloud;
  float tolerance_m;
  float growth_per_m;
  bool operator()(std::uint32_t i, std::uint32_t j) const {
    const Point3f& p = cloud.points[i];
    const Point3f& q = cloud.points[j];
    const float dx = p.x() - q.x();
    const float dy = p.y() - q.y();
    const float dz = p.z() - q.z();
    float d2 = dx * dx;
    d2 += dy * dy;
    d2 += dz * dz;
    const float t = tolerance_m + growth_per_m * std::min(p.norm(), q.norm());
    return d2 < t * t;
  }
};

Labels Oracle(const PointCloud& cloud, const Indices& subset, const EuclideanParams& params) {
  return BruteForceComponents(
      cloud, subset, DocumentedRule{cloud, params.tolerance_m, params.tolerance_growth_per_m},
      params.min_points, params.max_points);
}

// A filled box of points on a regular grid with the given spacing.
void AddBox(PointCloud& cloud, const Point3f& low, const Point3f& size, float spacing) {
  for (float x = 0; x <= size.x(); x += spacing) {
    for (float y = 0; y <= size.y(); y += spacing) {
      for (float z = 0; z <= size.z(); z += spacing) cloud.points.push_back(low + Point3f(x, y, z));
    }
  }
}

TEST(EuclideanClusters, MatchesBruteForceOnRandomClouds) {
  struct Case {
    std::size_t n;
    float box_m;
    float tolerance_m;
    std::size_t min_points;
  };
  for (const Case c : {Case{2, 1.0F, 0.5F, 1}, Case{50, 3.0F, 0.5F, 1}, Case{300, 6.0F, 0.5F, 2},
                       Case{1000, 10.0F, 0.45F, 3}, Case{2000, 8.0F, 0.3F, 1},
                       Case{3000, 40.0F, 1.7F, 5}, Case{1500, 2.0F, 0.05F, 1}}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const PointCloud cloud = RandomCloud(c.n, c.box_m, seed);
      EuclideanParams params;
      params.tolerance_m = c.tolerance_m;
      params.min_points = c.min_points;
      const Labels got = EuclideanClusters(cloud, AllIndices(cloud.size()), params);
      // Numbering is canonical (by smallest index), so the labels must be equal, not only
      // the partition.
      EXPECT_EQ(got, Oracle(cloud, AllIndices(cloud.size()), params))
          << "n " << c.n << " seed " << seed;
      EXPECT_GT(ClusterCount(got), 0);
    }
  }
}

TEST(EuclideanClusters, GrowingToleranceMatchesBruteForce) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    PointCloud cloud = RandomCloud(1500, 30.0F, seed);
    for (auto& p : cloud.points) p.x() -= 15.0F;  // the sensor in the middle
    EuclideanParams params;
    params.tolerance_m = 0.3F;
    params.tolerance_growth_per_m = 0.04F;
    params.min_points = 2;
    const Labels got = EuclideanClusters(cloud, AllIndices(cloud.size()), params);
    EXPECT_EQ(got, Oracle(cloud, AllIndices(cloud.size()), params)) << "seed " << seed;
    params.tolerance_growth_per_m = 0.0F;
    EXPECT_NE(EuclideanClusters(cloud, AllIndices(cloud.size()), params), got)
        << "the growth should change the clusters of this cloud";
  }
}

TEST(EuclideanClusters, GrowingToleranceMatchesBruteForceAcrossRangeBands) {
  // Patches of points straddling every range band of the default preset's growth (edges near
  // 10, 25, 47.5 and 81 m from the sensor at the origin), some 2-5 m deep so that pairs cross
  // a band edge, out to 90 m; in a shuffled subset with a few points left out.
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0F, 1.0F);
    PointCloud cloud;
    for (const float range : {4.0F, 9.8F, 10.1F, 24.7F, 25.2F, 47.0F, 48.0F, 62.0F, 80.9F, 90.0F}) {
      const float azimuth = 3.0F * u(rng);
      const float depth = 2.0F + 1.5F * (u(rng) + 1.0F);
      for (int k = 0; k < 250; ++k) {
        const float r = range + 0.5F * depth * u(rng);
        const float a = azimuth + 0.02F * u(rng);
        cloud.points.emplace_back(r * std::cos(a), r * std::sin(a), -1.0F + 0.8F * u(rng));
      }
    }
    Indices subset;
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      if (i % 17 != 3) subset.push_back(i);
    }
    std::shuffle(subset.begin(), subset.end(), rng);
    EuclideanParams params;
    params.tolerance_m = 0.3F;
    params.tolerance_growth_per_m = 0.015F;
    params.min_points = 3;
    const Labels got = EuclideanClusters(cloud, subset, params);
    EXPECT_EQ(got, Oracle(cloud, subset, params)) << "seed " << seed;
    EXPECT_GT(ClusterCount(got), 5) << "seed " << seed;
    // An increasing subset takes the grids' unchecked build (the shuffled one the checked).
    std::sort(subset.begin(), subset.end());
    EXPECT_EQ(EuclideanClusters(cloud, subset, params), got) << "seed " << seed;
  }
}

TEST(EuclideanClusters, SubsetOnlyAndAnyOrder) {
  const PointCloud cloud = RandomCloud(2000, 10.0F, 7);
  Indices subset;
  for (std::uint32_t i = 0; i < cloud.size(); i += 3) subset.push_back(i);
  EuclideanParams params;
  params.min_points = 2;
  const Labels got = EuclideanClusters(cloud, subset, params);
  EXPECT_EQ(got, Oracle(cloud, subset, params));
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    if (i % 3 != 0) {
      EXPECT_EQ(got[i], kUnassigned) << i;
    }
  }
  const Indices reversed(subset.rbegin(), subset.rend());
  EXPECT_EQ(EuclideanClusters(cloud, reversed, params), got);
}

TEST(EuclideanClusters, TwoBoxesJoinOnlyWhenCloserThanTheTolerance) {
  for (const float gap : {0.4F, 0.6F}) {
    PointCloud cloud;
    AddBox(cloud, {0, 0, 0}, {1, 1, 1}, 0.25F);
    const std::size_t first_box = cloud.size();
    AddBox(cloud, {1.0F + gap, 0, 0}, {1, 1, 1}, 0.25F);
    const Labels labels = EuclideanClusters(cloud, AllIndices(cloud.size()), {});
    EXPECT_EQ(ClusterCount(labels), gap < 0.5F ? 1 : 2) << "gap " << gap;
    EXPECT_EQ(labels.front(), 0);
    EXPECT_EQ(labels.back(), gap < 0.5F ? 0 : 1);
    EXPECT_EQ(labels[first_box - 1], 0);
  }
}

TEST(EuclideanClusters, ABoxSplitByAnOccluderShadow) {
  // The front face of a car-sized box (4 m x 1.5 m, 0.1 m spacing) with a vertical strip lost
  // to an occluder's shadow: split when the strip is wider than the tolerance.
  for (const int lost_columns : {3, 7}) {  // 0.4 m and 0.8 m from the last to the next column
    PointCloud cloud;
    for (int i = 0; i <= 40; ++i) {
      if (i >= 19 && i < 19 + lost_columns) continue;
      for (int j = 0; j <= 15; ++j) {
        cloud.points.emplace_back(10.0F, 0.1F * static_cast<float>(i),
                                  0.1F * static_cast<float>(j));
      }
    }
    const Labels labels = EuclideanClusters(cloud, AllIndices(cloud.size()), {});
    EXPECT_EQ(ClusterCount(labels), lost_columns == 3 ? 1 : 2) << lost_columns << " columns lost";
    EXPECT_EQ(std::count(labels.begin(), labels.end(), kUnassigned), 0);
  }
}

TEST(EuclideanClusters, AChainIsOneClusterAndAGapAtExactlyTheToleranceSplitsIt) {
  PointCloud cloud;
  for (int i = 0; i < 40; ++i) cloud.points.emplace_back(0.49F * static_cast<float>(i), 0, 0);
  EuclideanParams params;
  params.min_points = 1;
  Labels labels = EuclideanClusters(cloud, AllIndices(cloud.size()), params);
  EXPECT_EQ(labels, Labels(40, 0)) << "a chain 19 m long at 0.49 m spacing";
  // Points exactly 0.5 m apart (0.25 exactly in float32) are not neighbours: PCL's strict
  // dist^2 < tolerance^2.
  cloud.points = {{0, 0, 0}, {0.5F, 0, 0}, {1.0F, 0, 0}, {1.25F, 0, 0}};
  labels = EuclideanClusters(cloud, AllIndices(cloud.size()), params);
  EXPECT_EQ(labels, (Labels{0, 1, 2, 2}));
}

TEST(EuclideanClusters, DuplicatesCountWithTheirMultiplicity) {
  PointCloud cloud;
  for (int i = 0; i < 10; ++i) cloud.points.emplace_back(5, 5, 1);
  for (int i = 0; i < 9; ++i) cloud.points.emplace_back(-5, 5, 1);
  const Labels labels = EuclideanClusters(cloud, AllIndices(cloud.size()), {});
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 0), 10);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), kUnassigned), 9) << "9 < min_points";
}

TEST(EuclideanClusters, MinAndMaxSizesDropClustersAndKeepNumberingDense) {
  PointCloud cloud;
  AddBox(cloud, {0, 0, 0}, {0.5F, 0.5F, 0}, 0.25F);    // 9 points
  AddBox(cloud, {10, 0, 0}, {1, 0.5F, 0}, 0.25F);      // 15 points
  AddBox(cloud, {20, 0, 0}, {1.5F, 0.75F, 0}, 0.25F);  // 28 points
  EuclideanParams params;
  params.min_points = 10;
  params.max_points = 20;
  const Labels labels = EuclideanClusters(cloud, AllIndices(cloud.size()), params);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 0), 15);
  EXPECT_EQ(ClusterCount(labels), 1);
  params.min_points = 9;
  params.max_points = 28;
  EXPECT_EQ(ClusterCount(EuclideanClusters(cloud, AllIndices(cloud.size()), params)), 3);
}

TEST(EuclideanClusters, EmptySinglePointAndNonFinite) {
  EXPECT_TRUE(EuclideanClusters(PointCloud{}, {}, {}).empty());
  PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  EXPECT_EQ(EuclideanClusters(cloud, {}, {}), Labels{kUnassigned});
  EXPECT_EQ(EuclideanClusters(cloud, {0}, {}), Labels{kUnassigned}) << "1 < min_points";
  EuclideanParams one;
  one.min_points = 1;
  EXPECT_EQ(EuclideanClusters(cloud, {0}, one), Labels{0});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  cloud.points = {{0, 0, 0}, {nan, 0, 0}, {0.3F, 0, 0}, {0, inf, 0}, {0.6F, 0, 0}};
  one.min_points = 3;
  EXPECT_EQ(EuclideanClusters(cloud, AllIndices(cloud.size()), one),
            (Labels{0, kUnassigned, 0, kUnassigned, 0}));
  one.tolerance_growth_per_m = 0.015F;  // the range bands: non-finite points in none of them
  EXPECT_EQ(EuclideanClusters(cloud, AllIndices(cloud.size()), one),
            (Labels{0, kUnassigned, 0, kUnassigned, 0}));
  EXPECT_EQ(EuclideanClusters(cloud, {4, 3, 2, 1, 0}, one),
            (Labels{0, kUnassigned, 0, kUnassigned, 0}));
}

TEST(EuclideanClusters, AllGroundMeansAnEmptySubsetAndNoCluster) {
  const PointCloud cloud = RandomCloud(1000, 20.0F, 4);
  EXPECT_EQ(EuclideanClusters(cloud, {}, {}), Labels(1000, kUnassigned));
}

TEST(EuclideanClusters, HugeAndTinyTolerances) {
  const PointCloud cloud = RandomCloud(500, 50.0F, 3);
  EuclideanParams params;
  params.tolerance_m = 1e6F;
  EXPECT_EQ(EuclideanClusters(cloud, AllIndices(cloud.size()), params), Labels(500, 0));
  params.tolerance_m = 1e-4F;
  params.min_points = 1;
  const Labels singletons = EuclideanClusters(cloud, AllIndices(cloud.size()), params);
  EXPECT_EQ(ClusterCount(singletons), 500);
  params.tolerance_m = 1e-30F;
  EXPECT_THROW((void)EuclideanClusters(cloud, AllIndices(cloud.size()), params),
               std::invalid_argument);
}

TEST(EuclideanClusters, BadParametersAndSubsetsNameTheProblem) {
  const auto message = [](const EuclideanParams& params, const Indices& subset) -> std::string {
    PointCloud cloud;
    cloud.points = {{0, 0, 0}, {1, 0, 0}};
    try {
      (void)EuclideanClusters(cloud, subset, params);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EuclideanParams p;
  p.tolerance_m = 0.0F;
  EXPECT_NE(message(p, {}).find("tolerance_m"), std::string::npos);
  p.tolerance_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(message(p, {}).find("tolerance_m"), std::string::npos);
  p = {};
  p.tolerance_growth_per_m = -0.1F;
  EXPECT_NE(message(p, {}).find("tolerance_growth_per_m"), std::string::npos);
  p = {};
  p.min_points = 5;
  p.max_points = 4;
  EXPECT_NE(message(p, {}).find("max_points"), std::string::npos);
  EXPECT_NE(message({}, {0, 2}).find("subset"), std::string::npos);
  EXPECT_NE(message({}, {1, 1}).find("repeats"), std::string::npos);
  p = {};
  p.tolerance_growth_per_m = 0.015F;
  EXPECT_NE(message(p, {1, 1}).find("repeats"), std::string::npos);
  EXPECT_NE(message(p, {0, 2}).find("subset"), std::string::npos);
}

TEST(EuclideanClusters, SameLabelsForEveryThreadCount) {
  PointCloud cloud = RandomCloud(200000, 60.0F, 11);
  EuclideanParams params;
  params.min_points = 3;
  const parallel::ThreadLimit allow(8);
  Labels first;
  for (const int threads : {1, 2, 3, 8}) {
    const Labels labels = parallel::WithThreads(
        threads, [&] { return EuclideanClusters(cloud, AllIndices(cloud.size()), params); });
    if (first.empty()) {
      first = labels;
      EXPECT_GT(ClusterCount(first), 100);
    } else {
      EXPECT_EQ(labels, first) << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace lidarclust
