#include "lidarclust/core/kmeans_init.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "kmeans_sklearn_fixture.hpp"
#include "lidarclust/core/kmeans_random.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust::detail {
namespace {

std::vector<Eigen::Vector3d> FixturePoints() {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : testing::ReadPoints("points_std.f32")) out.push_back(p.cast<double>());
  return out;
}

std::set<std::vector<double>> AsSet(const std::vector<Eigen::Vector3d>& points) {
  std::set<std::vector<double>> out;
  for (const auto& p : points) out.insert({p.x(), p.y(), p.z()});
  return out;
}

double Potential(const std::vector<Eigen::Vector3d>& points,
                 const std::vector<Eigen::Vector3d>& centers) {
  double sum = 0.0;
  for (const auto& p : points) {
    double best = INFINITY;
    for (const auto& c : centers) best = std::min(best, (p - c).squaredNorm());
    sum += best;
  }
  return sum;
}

TEST(KMeansInit, CentresAreDistinctInputPoints) {
  const auto points = FixturePoints();
  const auto inputs = AsSet(points);
  ASSERT_EQ(inputs.size(), points.size());  // the fixture points are distinct
  for (const std::size_t k : {1U, 7U, 100U}) {
    std::mt19937_64 rng(5);
    for (const auto& centers :
         {KMeansPlusPlusCenters(points, k, rng), RandomCenters(points, k, rng)}) {
      ASSERT_EQ(centers.size(), k);
      const auto chosen = AsSet(centers);
      EXPECT_EQ(chosen.size(), k);
      for (const auto& c : chosen) EXPECT_TRUE(inputs.count(c)) << c[0];
    }
  }
}

TEST(KMeansInit, PlusPlusSpreadsCentresBetterThanRandom) {
  // Over ten seeds the greedy k-means++ potential is far below that of random distinct points
  // (a property of D^2 sampling; with these points the margin is large).
  const auto points = FixturePoints();
  double plus_plus = 0.0, random = 0.0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    std::mt19937_64 a(seed), b(seed);
    plus_plus += Potential(points, KMeansPlusPlusCenters(points, 30, a));
    random += Potential(points, RandomCenters(points, 30, b));
  }
  EXPECT_LT(plus_plus, 0.7 * random);
}

TEST(KMeansInit, PlusPlusIsAsGoodAsSklearns) {
  // Mean potential over seeds 0..9 (k = 30) against sklearn's kmeans_plusplus over
  // random_state 0..9 on the same points (make_fixtures.py): the RNGs differ, the quality not.
  const auto points = FixturePoints();
  double mean = 0.0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    std::mt19937_64 rng(seed);
    mean += Potential(points, KMeansPlusPlusCenters(points, 30, rng)) / 10.0;
  }
  const double sklearn = testing::Fixtures()["kmeans_plusplus_k30_mean_potential"].get<double>();
  EXPECT_LT(mean, 1.05 * sklearn);
  EXPECT_GT(mean, 0.8 * sklearn);  // a different potential would mean a different quantity
}

TEST(KMeansInit, PlusPlusIsTheSameForEveryThreadCount) {
  const auto points = FixturePoints();
  std::vector<Eigen::Vector3d> reference;
  {
    const parallel::ThreadLimit one(1);
    std::mt19937_64 rng(9);
    reference = KMeansPlusPlusCenters(points, 50, rng);
  }
  const parallel::ThreadLimit two(2);
  std::mt19937_64 rng(9);
  EXPECT_EQ(KMeansPlusPlusCenters(points, 50, rng), reference);
}

TEST(KMeansInit, PlusPlusPicksEveryBlobOfWellSeparatedBlobs) {
  // Six blobs 1000 apart: after the first centre, a D^2 draw lands in an unused blob with
  // probability ~1, so each blob gets exactly one centre.
  std::vector<Eigen::Vector3d> points;
  const auto base = FixturePoints();
  for (std::size_t i = 0; i < 600; ++i) {
    points.push_back(base[i] + Eigen::Vector3d(1000.0 * static_cast<double>(i % 6), 0, 0));
  }
  std::mt19937_64 rng(1);
  const auto centers = KMeansPlusPlusCenters(points, 6, rng);
  std::set<long> blobs;
  for (const auto& c : centers) blobs.insert(std::lround(c.x() / 1000.0));
  EXPECT_EQ(blobs.size(), 6U);
}

TEST(KMeansRandom, UniformBelowStaysInRangeAndCoversIt) {
  std::mt19937_64 rng(0);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const auto v = UniformBelow(rng, 7);
    ASSERT_LT(v, 7U);
    ++hits[v];
  }
  for (const int h : hits) EXPECT_NEAR(h, 1000, 150);  // ~5 sigma
  EXPECT_EQ(UniformBelow(rng, 1), 0U);
  for (int i = 0; i < 1000; ++i) {
    const double u = UniformUnit(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace lidarclust::detail
