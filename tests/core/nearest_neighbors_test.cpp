#include "lidarclust/core/nearest_neighbors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "geometry_test_data.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

using ::testing::HasSubstr;
constexpr float kInf = std::numeric_limits<float>::infinity();

// The oracle: every pair, in double.
std::vector<double> BruteForceNearest(const PointCloud& cloud, const Indices& subset) {
  std::vector<double> out(subset.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < subset.size(); ++i) {
    for (std::size_t j = 0; j < subset.size(); ++j) {
      if (i == j) continue;
      const double d =
          (cloud.points[subset[i]].cast<double>() - cloud.points[subset[j]].cast<double>()).norm();
      out[i] = std::min(out[i], d);
    }
  }
  return out;
}

void ExpectMatchesBruteForce(const PointCloud& cloud, const Indices& subset) {
  const std::vector<float> d = NearestNeighborDistances(cloud, subset);
  const std::vector<double> expected = BruteForceNearest(cloud, subset);
  ASSERT_EQ(d.size(), subset.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (std::isinf(expected[i])) {
      ASSERT_EQ(d[i], kInf);
    } else {
      ASSERT_NEAR(d[i], expected[i], 1e-6 * expected[i] + 1e-7) << "point " << i;
    }
  }
}

TEST(NearestNeighborDistances, MatchesBruteForceAtSeveralSizes) {
  for (const std::size_t n : {1U, 2U, 3U, 17U, 100U, 1000U, 5000U}) {
    const PointCloud cloud = testing::RandomCloud(n, 10.0F, n);
    ExpectMatchesBruteForce(cloud, AllIndices(n));
  }
  const PointCloud two = testing::RandomCloud(2, 1.0F, 9);
  const std::vector<float> d = NearestNeighborDistances(two, AllIndices(2));
  EXPECT_EQ(d[0], d[1]);
  EXPECT_NEAR(d[0], (two.points[0] - two.points[1]).norm(), 1e-6F);
}

TEST(NearestNeighborDistances, DuplicatesAreAtDistanceZero) {
  PointCloud cloud = testing::RandomCloud(3000, 5.0F, 21);
  // Many exact copies, some in triples, and a grid of identical coordinates on one axis.
  for (std::size_t i = 0; i < 600; ++i) cloud.points.push_back(cloud.points[i * 3]);
  for (std::size_t i = 0; i < 100; ++i) cloud.points.push_back(cloud.points[i * 3]);
  for (int i = 0; i < 400; ++i) cloud.points.emplace_back(0.25F * (i % 20), 0.25F * (i / 20), 0.0F);
  ExpectMatchesBruteForce(cloud, AllIndices(cloud.size()));
  const std::vector<float> d = NearestNeighborDistances(cloud, AllIndices(cloud.size()));
  EXPECT_EQ(d[0], 0.0F);
  EXPECT_EQ(d[3000], 0.0F);
  // Every point the same.
  PointCloud same;
  same.points.assign(100, Point3f(1, -2, 3));
  EXPECT_EQ(NearestNeighborDistances(same, AllIndices(100)), std::vector<float>(100, 0.0F));
}

TEST(NearestNeighborDistances, MatchesBruteForceOnPartOfARealScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  ExpectMatchesBruteForce(cloud, testing::EveryNth(cloud.size(), 25, 4));
}

// The stored scikit-learn distances of the whole of frame 000008 (make_nn_fixture.py).
struct NnFixture {
  std::size_t points = 0;
  std::map<double, double> percentile;
  std::size_t kept_at_99 = 0;
  std::vector<std::pair<std::size_t, double>> nn;
};

NnFixture ReadNnFixture() {
  std::ifstream in(testing::FixturesDir() / "geometry" / "nn_000008.txt");
  EXPECT_TRUE(in.good());
  NnFixture f;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "points") fields >> f.points;
    if (key == "kept_at_99") fields >> f.kept_at_99;
    if (key == "percentile") {
      double p = 0.0;
      double v = 0.0;
      fields >> p >> v;
      f.percentile[p] = v;
    }
    if (key == "nn") {
      std::size_t i = 0;
      double d = 0.0;
      fields >> i >> d;
      f.nn.emplace_back(i, d);
    }
  }
  return f;
}

TEST(NearestNeighborDistances, MatchesScikitLearnOnAWholeScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const NnFixture fixture = ReadNnFixture();
  ASSERT_EQ(cloud.size(), fixture.points);
  ASSERT_GT(fixture.nn.size(), 1000U);
  const std::vector<float> d = NearestNeighborDistances(cloud, AllIndices(cloud.size()));
  for (const auto& [i, expected] : fixture.nn) {
    ASSERT_NEAR(d[i], expected, 1e-6 * expected + 1e-7) << "point " << i;
  }
  for (const auto& [p, expected] : fixture.percentile) {
    EXPECT_NEAR(Percentile(d, p), expected, 1e-6 * expected) << "percentile " << p;
  }
  EXPECT_EQ(DensityFilter(cloud, AllIndices(cloud.size()), DensityFilterParams{}).size(),
            fixture.kept_at_99);
}

TEST(NearestNeighborDistances, SameResultForAnyThreadCount) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Indices subset = testing::EveryNth(cloud.size(), 2);
  auto with_threads = [&](int threads) {
    const parallel::ThreadLimit limit(threads);
    return NearestNeighborDistances(cloud, subset);
  };
  const std::vector<float> one = with_threads(1);
  EXPECT_EQ(with_threads(2), one);
  EXPECT_EQ(with_threads(4), one);
}

TEST(NearestNeighborDistances, EmptySingleAndBadInputs) {
  PointCloud cloud;
  EXPECT_TRUE(NearestNeighborDistances(cloud, {}).empty());
  cloud.points = {{1, 2, 3}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}};
  EXPECT_EQ(NearestNeighborDistances(cloud, {0}), std::vector<float>{kInf});
  EXPECT_THROW((void)NearestNeighborDistances(cloud, {0, 1}), std::invalid_argument);
  EXPECT_THROW((void)NearestNeighborDistances(cloud, {0, 2}), std::invalid_argument);
}

TEST(NearestNeighborDistances, HugeAndTinyScales) {
  PointCloud cloud;
  for (int i = 0; i < 200; ++i) {
    cloud.points.emplace_back(1e15F * static_cast<float>(i % 7), 1e-3F * static_cast<float>(i), 0);
  }
  for (int i = 0; i < 200; ++i) {
    cloud.points.emplace_back(5.0F + 1e-6F * static_cast<float>(i), 5.0F, 5.0F);
  }
  ExpectMatchesBruteForce(cloud, AllIndices(cloud.size()));
}

// numpy's default percentile: linear interpolation between the order statistics.
double SortedPercentile(std::vector<float> v, double p) {
  std::sort(v.begin(), v.end());
  const double rank = static_cast<double>(v.size() - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (static_cast<double>(v[hi]) - v[lo]);
}

TEST(Percentile, MatchesASortAndKnownValues) {
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(Percentile({7}, 33.0), 7.0);
  EXPECT_DOUBLE_EQ(Percentile({1, kInf}, 50.0), kInf);
  EXPECT_DOUBLE_EQ(Percentile({kInf, kInf}, 50.0), kInf);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(0.0F, 1.0F);
  for (const std::size_t n : {2U, 3U, 10U, 101U, 1000U}) {
    std::vector<float> v(n);
    for (auto& x : v) x = unit(rng);
    for (std::size_t i = 0; i < n / 3; ++i) v[i] = v[n - 1 - i];  // ties
    for (const double p : {0.0, 1.0, 25.0, 50.0, 73.3, 99.0, 100.0}) {
      EXPECT_NEAR(Percentile(v, p), SortedPercentile(v, p), 1e-12) << n << " " << p;
    }
  }
  EXPECT_THROW((void)Percentile({}, 50.0), std::invalid_argument);
  EXPECT_THROW((void)Percentile({1.0F}, 101.0), std::invalid_argument);
}

TEST(DensityFilter, DropsExactlyThePointsAboveThePercentile) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Indices subset = testing::EveryNth(cloud.size(), 3, 2);
  const std::vector<float> d = NearestNeighborDistances(cloud, subset);
  for (const double p : {99.0, 90.0, 50.0, 100.0, 0.0}) {
    const double threshold = SortedPercentile(d, p);
    Indices expected;
    for (std::size_t i = 0; i < subset.size(); ++i) {
      if (d[i] <= threshold) expected.push_back(subset[i]);
    }
    DensityFilterParams params;
    params.drop_percentile = p;
    EXPECT_EQ(DensityFilter(cloud, subset, params), expected) << "percentile " << p;
  }
  // The 99th percentile keeps the floor((n - 1) * 0.99) + 1 smallest distances, plus any tied
  // with the last of them (mutual nearest neighbours share a distance).
  const std::size_t n = subset.size();
  const std::size_t kept = DensityFilter(cloud, subset, DensityFilterParams{}).size();
  EXPECT_GE(kept, (n - 1) * 99 / 100 + 1);
  EXPECT_LE(kept, (n - 1) * 99 / 100 + 2);
  DensityFilterParams params;
  params.drop_percentile = 100.0;
  EXPECT_EQ(DensityFilter(cloud, subset, params), subset);
}

TEST(DensityFilter, EdgeCasesAndValidation) {
  PointCloud cloud;
  EXPECT_TRUE(DensityFilter(cloud, {}, DensityFilterParams{}).empty());
  cloud.points = {{1, 2, 3}};
  EXPECT_EQ(DensityFilter(cloud, {0}, DensityFilterParams{}), (Indices{0}));  // inf <= inf
  cloud.points.assign(50, Point3f(1, 1, 1));
  EXPECT_EQ(DensityFilter(cloud, AllIndices(50), DensityFilterParams{}), AllIndices(50));
  for (const double p : {-1.0, 100.5, std::numeric_limits<double>::quiet_NaN()}) {
    DensityFilterParams params;
    params.drop_percentile = p;
    try {
      (void)DensityFilter(cloud, AllIndices(50), params);
      FAIL() << "expected an error for " << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("drop_percentile"));
    }
  }
}

}  // namespace
}  // namespace lidarclust
