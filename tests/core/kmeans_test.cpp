#include "lidarclust/core/kmeans.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "kmeans_sklearn_fixture.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

using testing::Fixtures;
using testing::ReadPoints;
using testing::ToCenters;

std::vector<Point3f> Line(const std::vector<float>& xs) {
  std::vector<Point3f> points;
  for (const float x : xs) points.emplace_back(x, 0.0F, 0.0F);
  return points;
}

std::vector<Eigen::Vector3d> LineCenters(const std::vector<double>& xs) {
  std::vector<Eigen::Vector3d> centers;
  for (const double x : xs) centers.emplace_back(x, 0.0, 0.0);
  return centers;
}

double BruteInertia(const std::vector<Point3f>& points, const KMeansResult& r) {
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    sum +=
        (points[i].cast<double>() - r.centers[static_cast<std::size_t>(r.labels[i])]).squaredNorm();
  }
  return sum;
}

// Every label is that of a nearest centre (ties allowed), by brute force.
void ExpectNearestCentres(const std::vector<Point3f>& points, const KMeansResult& r) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    double best = std::numeric_limits<double>::infinity();
    for (const auto& c : r.centers) best = std::min(best, (p - c).squaredNorm());
    EXPECT_EQ((p - r.centers[static_cast<std::size_t>(r.labels[i])]).squaredNorm(), best) << i;
  }
}

// Every centre with points is their mean (true after a run that stopped on unchanged labels).
void ExpectCentresAreMeans(const std::vector<Point3f>& points, const KMeansResult& r) {
  std::vector<Eigen::Vector3d> sums(r.centers.size(), Eigen::Vector3d::Zero());
  std::vector<int> counts(r.centers.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    sums[static_cast<std::size_t>(r.labels[i])] += points[i].cast<double>();
    ++counts[static_cast<std::size_t>(r.labels[i])];
  }
  for (std::size_t j = 0; j < r.centers.size(); ++j) {
    if (counts[j] == 0) continue;
    EXPECT_LT((sums[j] / counts[j] - r.centers[j]).norm(), 1e-9) << j;
  }
}

void ExpectMatchesSklearn(const std::vector<Point3f>& points, const nlohmann::json& c,
                          const Labels& expected_labels) {
  KMeansParams params;
  params.max_iterations = c.value("max_iter", 300);
  params.tolerance = c.value("tol", 1e-4);
  const KMeansResult r = KMeansFromCenters(points, ToCenters(c["init_centers"]), params);
  ASSERT_EQ(r.labels.size(), expected_labels.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < r.labels.size(); ++i) differing += r.labels[i] != expected_labels[i];
  EXPECT_EQ(differing, 0U);
  const auto centers = ToCenters(c["centers"]);
  ASSERT_EQ(r.centers.size(), centers.size());
  for (std::size_t j = 0; j < centers.size(); ++j) {
    EXPECT_LT((r.centers[j] - centers[j]).cwiseAbs().maxCoeff(), 1e-6) << "centre " << j;
  }
  const double inertia = c["inertia"].get<double>();
  EXPECT_NEAR(r.inertia, inertia, 1e-6 * inertia);
  EXPECT_NEAR(r.inertia, BruteInertia(points, r), 1e-9 * inertia);
  EXPECT_EQ(r.iterations, c["n_iter"].get<int>());
  EXPECT_EQ(r.converged, r.iterations < params.max_iterations);
}

// Lloyd with scikit-learn 1.2's semantics, written the plain way (every distance, every
// iteration): the oracle for the bounded and searched assignments of KMeansFromCenters.
KMeansResult NaiveLloyd(const std::vector<Point3f>& points, std::vector<Eigen::Vector3d> centers,
                        int max_iterations, double tolerance) {
  const std::size_t n = points.size(), k = centers.size();
  std::vector<Eigen::Vector3d> x(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += (x[i] = points[i].cast<double>());
  mean /= static_cast<double>(n);
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& p : x) var += (p - mean).cwiseAbs2();
  const double tol = tolerance * (var / static_cast<double>(n)).mean();
  const auto assign = [&](Labels& labels) {
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) {
        const double d = (centers[j] - x[i]).squaredNorm();
        if (d < best) {
          best = d;
          labels[i] = static_cast<std::int32_t>(j);
        }
      }
    }
  };
  KMeansResult r;
  Labels labels(n, -1), old(n, -1);
  bool strict = false;
  for (int it = 0; it < max_iterations; ++it) {
    r.iterations = it + 1;
    assign(labels);
    std::vector<Eigen::Vector3d> sums(k, Eigen::Vector3d::Zero());
    std::vector<std::int64_t> counts(k, 0);
    for (std::size_t i = 0; i < n; ++i) {
      sums[static_cast<std::size_t>(labels[i])] += x[i];
      ++counts[static_cast<std::size_t>(labels[i])];
    }
    std::vector<std::size_t> empty, order(n);
    for (std::size_t j = 0; j < k; ++j) {
      if (counts[j] == 0) empty.push_back(j);
    }
    std::iota(order.begin(), order.end(), 0U);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return (x[a] - centers[static_cast<std::size_t>(labels[a])]).squaredNorm() >
             (x[b] - centers[static_cast<std::size_t>(labels[b])]).squaredNorm();
    });
    for (std::size_t e = 0; e < empty.size(); ++e) {
      const auto from = static_cast<std::size_t>(labels[order[e]]);
      sums[from] -= x[order[e]];
      --counts[from];
      sums[empty[e]] = x[order[e]];
      counts[empty[e]] = 1;
    }
    double shift = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      const Eigen::Vector3d next =
          counts[j] > 0 ? Eigen::Vector3d(sums[j] * (1.0 / static_cast<double>(counts[j]))) : mean;
      shift += (next - centers[j]).squaredNorm();
      centers[j] = next;
    }
    if (labels == old) {
      strict = true;
      r.converged = true;
      break;
    }
    old = labels;
    if (shift <= tol) {
      r.converged = true;
      break;
    }
  }
  if (!strict) assign(labels);
  r.labels = labels;
  r.centers = centers;
  return r;
}

TEST(KMeans, MatchesANaiveLloydForManyK) {
  // Covers neighbour lists shorter than, equal to and longer than their sorted head, and k above
  // CenterTable::kMaxNeighbourTable (searches over every centre); start: distinct input points.
  const auto points = ReadPoints("points_std.f32");
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0U);
  std::mt19937 shuffle(4);
  std::shuffle(order.begin(), order.end(), shuffle);
  for (const std::size_t k : {2U, 3U, 17U, 18U, 32U, 33U, 40U, 150U, 1100U}) {
    SCOPED_TRACE(k);
    std::vector<Eigen::Vector3d> start;
    for (std::size_t j = 0; j < k; ++j) start.push_back(points[order[j]].cast<double>());
    if (k == 40) {
      // Empty clusters at the first step: a duplicated centre and three far away.
      start[7] = start[3];
      start[20] = Eigen::Vector3d(90, 0, 0);
      start[21] = Eigen::Vector3d(0, -90, 0);
      start[30] = Eigen::Vector3d(0, 0, 90);
    }
    KMeansParams params;
    params.max_iterations = 40;
    const KMeansResult r = KMeansFromCenters(points, start, params);
    const KMeansResult naive = NaiveLloyd(points, start, 40, params.tolerance);
    EXPECT_EQ(r.labels, naive.labels);
    EXPECT_EQ(r.iterations, naive.iterations);
    EXPECT_EQ(r.converged, naive.converged);
    ASSERT_EQ(r.centers.size(), naive.centers.size());
    double worst = 0.0;
    for (std::size_t j = 0; j < k; ++j)
      worst = std::max(worst, (r.centers[j] - naive.centers[j]).norm());
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(KMeans, MatchesSklearnLloydFromTheSameCentres) {
  const auto fixtures = Fixtures();
  const auto points = ReadPoints("points_std.f32");
  ASSERT_EQ(points.size(), fixtures["num_points"].get<std::size_t>());
  for (const auto& c : fixtures["kmeans"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    ExpectMatchesSklearn(points, c, testing::ReadLabels(c["labels_file"].get<std::string>()));
  }
}

TEST(KMeans, MatchesSklearnOnAFullKittiCropWithTwoHundredClusters) {
  const auto c = Fixtures()["kitti000008_k200"];
  const auto points = testing::KittiCrop();
  ASSERT_EQ(points.size(), c["num_points"].get<std::size_t>());
  const auto raw = testing::ReadRaw<std::uint8_t>(c["labels_file"].get<std::string>());
  ExpectMatchesSklearn(points, c, Labels(raw.begin(), raw.end()));
}

TEST(KMeans, RelocatesAnEmptyClusterToTheFarthestPoint) {
  // Centre 100 gets no point; point 2 (farthest from its centre 0) moves to it. Checked with
  // scikit-learn 1.2: labels [0 0 1 2 2 2], centres [0.5 2 11], inertia 2.5, n_iter 2.
  const KMeansResult r =
      KMeansFromCenters(Line({0, 1, 2, 10, 11, 12}), LineCenters({0, 100, 11}), KMeansParams{});
  EXPECT_THAT(r.labels, ::testing::ElementsAre(0, 0, 1, 2, 2, 2));
  EXPECT_DOUBLE_EQ(r.centers[0].x(), 0.5);
  EXPECT_DOUBLE_EQ(r.centers[1].x(), 2.0);
  EXPECT_DOUBLE_EQ(r.centers[2].x(), 11.0);
  EXPECT_DOUBLE_EQ(r.inertia, 2.5);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_TRUE(r.converged);
}

TEST(KMeans, ACentreThatLosesItsOnlyPointGoesToTheDataMean) {
  // Point 10 is alone and farthest: it moves to the empty centre 50, centre 7 is left with no
  // point and jumps to the data mean 11/3, as in scikit-learn (labels [1 0 2], centres
  // [1 0 10], n_iter 3).
  const KMeansResult r =
      KMeansFromCenters(Line({0, 1, 10}), LineCenters({0.5, 7, 50}), KMeansParams{});
  EXPECT_THAT(r.labels, ::testing::ElementsAre(1, 0, 2));
  EXPECT_DOUBLE_EQ(r.centers[0].x(), 1.0);
  EXPECT_DOUBLE_EQ(r.centers[1].x(), 0.0);
  EXPECT_DOUBLE_EQ(r.centers[2].x(), 10.0);
  EXPECT_EQ(r.inertia, 0.0);
  EXPECT_EQ(r.iterations, 3);
}

TEST(KMeans, IdenticalForEveryThreadCount) {
  const auto points = testing::KittiCrop();
  KMeansParams params;
  params.num_clusters = 200;
  params.seed = 42;
  KMeansResult reference;
  {
    const parallel::ThreadLimit one(1);
    reference = KMeans(points, params);
  }
  for (const std::size_t threads : {2U, 8U}) {
    const parallel::ThreadLimit limit(static_cast<int>(threads));
    const KMeansResult r = KMeans(points, params);
    EXPECT_EQ(r.labels, reference.labels) << threads;
    EXPECT_EQ(r.centers, reference.centers) << threads;
    EXPECT_EQ(r.inertia, reference.inertia) << threads;
    EXPECT_EQ(r.iterations, reference.iterations) << threads;
  }
  ExpectNearestCentres(points, reference);
  EXPECT_TRUE(reference.converged);
}

TEST(KMeans, KEqualToNPutsEveryPointInItsOwnCluster) {
  const auto all = ReadPoints("points_std.f32");
  const std::vector<Point3f> points(all.begin(), all.begin() + 60);
  for (const auto init : {KMeansInit::kKMeansPlusPlus, KMeansInit::kRandom}) {
    KMeansParams params;
    params.num_clusters = 60;
    params.init = init;
    const KMeansResult r = KMeans(points, params);
    EXPECT_EQ(std::set<std::int32_t>(r.labels.begin(), r.labels.end()).size(), 60U);
    EXPECT_EQ(r.inertia, 0.0);
    EXPECT_EQ(r.iterations, 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(r.centers[static_cast<std::size_t>(r.labels[i])], points[i].cast<double>());
    }
  }
}

TEST(KMeans, OneClusterIsTheMean) {
  const auto points = ReadPoints("points_raw.f32");
  KMeansParams params;
  params.num_clusters = 1;
  const KMeansResult r = KMeans(points, params);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  EXPECT_LT((r.centers[0] - mean).norm(), 1e-9);
  EXPECT_THAT(r.labels, ::testing::Each(0));
  EXPECT_NEAR(r.inertia, BruteInertia(points, r), 1e-9 * r.inertia);
  EXPECT_EQ(r.iterations, 2);  // the second iteration sees unchanged labels
}

TEST(KMeans, DuplicatePoints) {
  // All points equal: every centre is that point, inertia 0, labels valid.
  const std::vector<Point3f> same(100, Point3f(1.0F, 2.0F, 3.0F));
  KMeansParams params;
  params.num_clusters = 3;
  for (const auto init : {KMeansInit::kKMeansPlusPlus, KMeansInit::kRandom}) {
    params.init = init;
    const KMeansResult r = KMeans(same, params);
    EXPECT_EQ(r.inertia, 0.0);
    // Centres are sums times the reciprocal count (as scikit-learn): equal up to rounding.
    for (const auto& c : r.centers) EXPECT_LT((c - Eigen::Vector3d(1.0, 2.0, 3.0)).norm(), 1e-14);
    EXPECT_THAT(r.labels, ::testing::Each(::testing::AllOf(::testing::Ge(0), ::testing::Lt(3))));
  }
  // Ten distinct positions, five copies each: k-means++ never picks a position twice (its
  // copies are at distance 0), so each position is one cluster.
  std::vector<Point3f> groups;
  for (int copy = 0; copy < 5; ++copy) {
    for (int g = 0; g < 10; ++g) groups.emplace_back(static_cast<float>(g * g), 0.5F * g, 1.0F);
  }
  params.init = KMeansInit::kKMeansPlusPlus;
  params.num_clusters = 10;
  const KMeansResult r = KMeans(groups, params);
  EXPECT_EQ(r.inertia, 0.0);
  for (std::size_t i = 10; i < groups.size(); ++i) EXPECT_EQ(r.labels[i], r.labels[i % 10]);
  EXPECT_EQ(std::set<std::int32_t>(r.labels.begin(), r.labels.end()).size(), 10U);
}

TEST(KMeans, SeparatedBlobsAreFoundByBothInitialisations) {
  // Five tight blobs 100 apart: the blob partition is the only good 5-means.
  std::vector<Point3f> points;
  const auto all = ReadPoints("points_std.f32");
  for (std::size_t i = 0; i < 500; ++i) {
    const float offset = 100.0F * static_cast<float>(i % 5);
    points.push_back(all[i] * 0.1F + Point3f(offset, -offset, 0.5F * offset));
  }
  for (const auto init : {KMeansInit::kKMeansPlusPlus, KMeansInit::kRandom}) {
    KMeansParams params;
    params.num_clusters = 5;
    params.init = init;
    params.n_init = 10;
    params.seed = 7;
    const KMeansResult r = KMeans(points, params);
    for (std::size_t i = 5; i < points.size(); ++i) EXPECT_EQ(r.labels[i], r.labels[i % 5]);
    EXPECT_EQ(std::set<std::int32_t>(r.labels.begin(), r.labels.begin() + 5).size(), 5U);
    ExpectNearestCentres(points, r);
    ExpectCentresAreMeans(points, r);
  }
}

TEST(KMeans, MoreInitialisationsNeverRaiseTheInertia) {
  const auto points = ReadPoints("points_std.f32");
  KMeansParams params;
  params.num_clusters = 25;
  params.init = KMeansInit::kRandom;
  params.seed = 3;
  params.tolerance = 0.0;  // stop only on unchanged labels: a Lloyd fixed point
  const double one = KMeans(points, params).inertia;
  params.n_init = 6;  // the first of the six runs is the single run above
  const KMeansResult six = KMeans(points, params);
  EXPECT_LE(six.inertia, one);
  EXPECT_NEAR(six.inertia, BruteInertia(points, six), 1e-9 * six.inertia);
  ExpectNearestCentres(points, six);
  ExpectCentresAreMeans(points, six);
}

TEST(KMeans, SameSeedSameResultOtherSeedOtherStart) {
  const auto points = ReadPoints("points_std.f32");
  KMeansParams params;
  params.num_clusters = 30;
  const KMeansResult a = KMeans(points, params);
  const KMeansResult b = KMeans(points, params);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.centers, b.centers);
  params.seed = 1;
  EXPECT_NE(KMeans(points, params).centers, a.centers);
}

TEST(KMeans, MaxIterationsStopsWithoutConvergence) {
  const auto points = ReadPoints("points_std.f32");
  KMeansParams params;
  params.num_clusters = 40;
  params.max_iterations = 1;
  const KMeansResult r = KMeans(points, params);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.converged);
  ExpectNearestCentres(points, r);  // the final E-step
}

TEST(KMeans, OddButValidParameters) {
  const auto points = ReadPoints("points_std.f32");
  KMeansParams params;
  params.num_clusters = 12;
  params.tolerance = 1e30;  // any shift is within tolerance: one iteration, then the E-step
  const KMeansResult loose = KMeans(points, params);
  EXPECT_EQ(loose.iterations, 1);
  EXPECT_TRUE(loose.converged);
  ExpectNearestCentres(points, loose);
  params.tolerance = 0.0;
  params.max_iterations = 1000000;  // stops on unchanged labels long before
  const KMeansResult exact = KMeans(points, params);
  EXPECT_TRUE(exact.converged);
  EXPECT_LT(exact.iterations, 1000);
  ExpectCentresAreMeans(points, exact);
  params.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_NO_THROW((void)KMeans(points, params));
  // A single point.
  params = KMeansParams{};
  params.num_clusters = 1;
  const KMeansResult one = KMeans({Point3f(1.5F, -2.0F, 3.0F)}, params);
  EXPECT_THAT(one.labels, ::testing::ElementsAre(0));
  EXPECT_EQ(one.centers[0], Eigen::Vector3d(1.5, -2.0, 3.0));
  EXPECT_EQ(one.inertia, 0.0);
}

TEST(KMeans, BadInputsAreClearErrors) {
  const auto points = Line({0, 1, 2});
  KMeansParams params;
  params.num_clusters = 4;
  try {
    (void)KMeans(points, params);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("more clusters (k = 4) than points (n = 3)"));
  }
  EXPECT_THROW((void)KMeansFromCenters(points, LineCenters({0, 1, 2, 3}), KMeansParams{}),
               std::invalid_argument);
  params.num_clusters = 0;
  EXPECT_THROW((void)KMeans(points, params), std::invalid_argument);
  params = KMeansParams{};
  params.num_clusters = 1;
  EXPECT_THROW((void)KMeans({}, params), std::invalid_argument);
  params.n_init = 0;
  EXPECT_THROW((void)KMeans(points, params), std::invalid_argument);
  params = KMeansParams{};
  params.num_clusters = 1;
  params.max_iterations = 0;
  EXPECT_THROW((void)KMeans(points, params), std::invalid_argument);
  params.max_iterations = 10;
  params.tolerance = -1.0;
  EXPECT_THROW((void)KMeans(points, params), std::invalid_argument);
  params.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)KMeans(points, params), std::invalid_argument);
  params = KMeansParams{};
  params.num_clusters = 1;
  auto with_nan = points;
  with_nan[1].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)KMeans(with_nan, params), std::invalid_argument);
  EXPECT_THROW((void)KMeansFromCenters(points, {}, params), std::invalid_argument);
  EXPECT_THROW((void)KMeansFromCenters(points, {Eigen::Vector3d::Constant(INFINITY)}, params),
               std::invalid_argument);
  EXPECT_THROW((void)KMeansInertia(points, {0, 1, 0}, LineCenters({0})), std::invalid_argument);
}

}  // namespace
}  // namespace lidarclust
