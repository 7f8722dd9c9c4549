#include "lidarclust/core/validation_indices.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "kmeans_sklearn_fixture.hpp"
#include "lidarclust/core/kmeans.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/validation_indices_detail.hpp"

namespace lidarclust {
namespace {

using testing::Fixtures;
using testing::ReadLabels;
using testing::ReadPoints;

double Distance(const Point3f& a, const Point3f& b) {
  return (a.cast<double>() - b.cast<double>()).norm();
}

// Brute-force O(n^2) Dunn index over the labelled points.
double BruteDunn(const std::vector<Point3f>& points, const Labels& labels) {
  double separation = std::numeric_limits<double>::infinity();
  double diameter = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (labels[i] < 0) continue;
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      if (labels[j] < 0) continue;
      const double d = Distance(points[i], points[j]);
      if (labels[i] == labels[j]) {
        diameter = std::max(diameter, d);
      } else {
        separation = std::min(separation, d);
      }
    }
  }
  return separation / diameter;
}

// Brute-force Variety: mean over clusters of the mean squared distance to the centroid.
double BruteVariety(const std::vector<Point3f>& points, const Labels& labels) {
  std::map<std::int32_t, std::vector<Eigen::Vector3d>> clusters;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (labels[i] >= 0) clusters[labels[i]].push_back(points[i].cast<double>());
  }
  double total = 0.0;
  for (const auto& [label, members] : clusters) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : members) centroid += p;
    centroid /= static_cast<double>(members.size());
    double sum = 0.0;
    for (const auto& p : members) sum += (p - centroid).squaredNorm();
    total += sum / static_cast<double>(members.size());
  }
  return total / static_cast<double>(clusters.size());
}

// Brute-force silhouette in double, straight from the definition.
double BruteSilhouette(const std::vector<Point3f>& points, const Labels& labels) {
  std::map<std::int32_t, std::size_t> sizes;
  for (const auto l : labels) {
    if (l >= 0) ++sizes[l];
  }
  double total = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (labels[i] < 0) continue;
    ++n;
    if (sizes[labels[i]] == 1) continue;
    std::map<std::int32_t, double> sums;
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (labels[j] >= 0) sums[labels[j]] += Distance(points[i], points[j]);
    }
    const double a = sums[labels[i]] / static_cast<double>(sizes[labels[i]] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (const auto& [label, sum] : sums) {
      if (label != labels[i]) b = std::min(b, sum / static_cast<double>(sizes[label]));
    }
    total += std::max(a, b) > 0 ? (b - a) / std::max(a, b) : 0.0;
  }
  return total / static_cast<double>(n);
}

TEST(ValidationIndices, MatchSklearnOnRealPoints) {
  const auto fixtures = Fixtures();
  const auto points = ReadPoints("points_std.f32");
  for (const auto& c : fixtures["indices"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const Labels labels = ReadLabels(c["labels_file"].get<std::string>());
    const double ch = c["calinski_harabasz"].get<double>();
    const double db = c["davies_bouldin"].get<double>();
    const double sil = c["silhouette"].get<double>();
    EXPECT_NEAR(CalinskiHarabasz(points, labels), ch, 1e-6 * ch);
    EXPECT_NEAR(DaviesBouldin(points, labels), db, 1e-6 * db);
    EXPECT_NEAR(Silhouette(points, labels), sil, 1e-6 * std::abs(sil));
    const ValidationIndices all = ComputeValidationIndices(points, labels, ValidationParams{});
    EXPECT_NEAR(all.calinski_harabasz, ch, 1e-6 * ch);
    EXPECT_NEAR(all.davies_bouldin, db, 1e-6 * db);
    ASSERT_TRUE(all.silhouette.has_value());
    EXPECT_NEAR(*all.silhouette, sil, 1e-6 * std::abs(sil));
    ASSERT_TRUE(all.dunn.has_value());
    EXPECT_NEAR(*all.dunn, BruteDunn(points, labels), 1e-12 * *all.dunn);
    EXPECT_NEAR(all.variety, BruteVariety(points, labels), 1e-12 * all.variety);
  }
}

TEST(ValidationIndices, IgnoredPointsAndLabelNumberingDoNotMatter) {
  const auto points = ReadPoints("points_std.f32");
  const Labels labels = ReadLabels("kmeans_kpp20.i32");
  Labels renumbered = labels;
  for (auto& l : renumbered) l = 1000 - 7 * l;
  std::vector<Point3f> with_noise = points;
  with_noise.emplace_back(1e6F, 1e6F, 1e6F);  // far away but ignored
  renumbered.push_back(kUnassigned);
  with_noise.emplace_back(-1e6F, 0.0F, 0.0F);
  renumbered.push_back(kGround);
  const auto a = ComputeValidationIndices(points, labels, ValidationParams{});
  const auto b = ComputeValidationIndices(with_noise, renumbered, ValidationParams{});
  EXPECT_EQ(b.num_points, points.size());
  EXPECT_EQ(b.num_clusters, 20U);
  EXPECT_NEAR(a.calinski_harabasz, b.calinski_harabasz, 1e-9 * a.calinski_harabasz);
  EXPECT_NEAR(a.davies_bouldin, b.davies_bouldin, 1e-9 * a.davies_bouldin);
  EXPECT_NEAR(*a.silhouette, *b.silhouette, 1e-9);
  EXPECT_DOUBLE_EQ(*a.dunn, *b.dunn);
  EXPECT_NEAR(a.variety, b.variety, 1e-12 * a.variety);
}

TEST(ValidationIndices, SilhouetteAgreesWithBruteForceInDouble) {
  const auto all = ReadPoints("points_raw.f32");  // metres, not standardised
  const std::vector<Point3f> points(all.begin(), all.begin() + 700);
  Labels labels(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) labels[i] = static_cast<std::int32_t>(i % 9);
  labels[5] = 42;  // a singleton cluster: s = 0
  labels[6] = kUnassigned;
  EXPECT_NEAR(Silhouette(points, labels), BruteSilhouette(points, labels), 1e-6);
}

TEST(ValidationIndices, SilhouetteSampleIsTheSilhouetteOfTheSample) {
  const auto points = ReadPoints("points_std.f32");
  const Labels labels = ReadLabels("indices_noisy.i32");
  const Indices sample = detail::SilhouetteSample(labels, 500, 11);
  ASSERT_EQ(sample.size(), 500U);
  std::vector<Point3f> sub_points;
  Labels sub_labels;
  for (const auto i : sample) {
    EXPECT_GE(labels[i], 0);
    sub_points.push_back(points[i]);
    sub_labels.push_back(labels[i]);
  }
  EXPECT_TRUE(std::is_sorted(sample.begin(), sample.end()));
  EXPECT_EQ(std::adjacent_find(sample.begin(), sample.end()), sample.end());
  const double sampled = Silhouette(points, labels, 500, 11);
  EXPECT_NEAR(sampled, BruteSilhouette(sub_points, sub_labels), 1e-6);
  EXPECT_EQ(Silhouette(points, labels, 500, 11), sampled);  // same seed, same sample
  EXPECT_NE(Silhouette(points, labels, 500, 12), sampled);
  // A sample at least as large as the labelled points is the exact silhouette.
  EXPECT_EQ(Silhouette(points, labels, points.size(), 3), Silhouette(points, labels));
  ValidationParams params;
  params.silhouette_sample_size = 500;
  params.seed = 11;
  params.dunn = false;
  const auto indices = ComputeValidationIndices(points, labels, params);
  EXPECT_EQ(indices.silhouette, sampled);
  EXPECT_FALSE(indices.dunn.has_value());
}

TEST(ValidationIndices, KnownAnswersOnASmallExample) {
  // Two clusters on a line: {0, 2} and {10, 12}.
  const std::vector<Point3f> points = {{0, 0, 0}, {2, 0, 0}, {10, 0, 0}, {12, 0, 0}};
  const Labels labels = {0, 0, 1, 1};
  // Centroids 1 and 11, mean 6: between = 2 * 25 * 2 = 100, within = 4 * 1 = 4.
  EXPECT_DOUBLE_EQ(CalinskiHarabasz(points, labels), 100.0 * (4 - 2) / (4.0 * (2 - 1)));
  // s_k = 1 each, centroid distance 10: DB = (1 + 1) / 10.
  EXPECT_DOUBLE_EQ(DaviesBouldin(points, labels), 0.2);
  // Point 0: a = 2, b = (10 + 12) / 2 = 11; point 1: a = 2, b = 9 (symmetric for the others).
  EXPECT_DOUBLE_EQ(Silhouette(points, labels), ((11.0 - 2.0) / 11.0 + (9.0 - 2.0) / 9.0) / 2.0);
  EXPECT_DOUBLE_EQ(DunnIndex(points, labels), 8.0 / 2.0);
  EXPECT_DOUBLE_EQ(VarietyIndex(points, labels), 1.0);
}

TEST(ValidationIndices, DunnMatchesBruteForceOnAKMeansClusteringOfARealScan) {
  const auto crop = testing::KittiCrop();
  const std::vector<Point3f> points(crop.begin(), crop.begin() + 6000);
  KMeansParams params;
  params.num_clusters = 40;
  const Labels labels = KMeans(points, params).labels;
  EXPECT_NEAR(DunnIndex(points, labels), BruteDunn(points, labels), 1e-12);
  EXPECT_NEAR(VarietyIndex(points, labels), BruteVariety(points, labels), 1e-9);
}

TEST(ValidationIndices, DegenerateClusters) {
  // Clusters of identical points: every diameter is 0, the clusters are apart.
  const std::vector<Point3f> points = {{1, 1, 1}, {1, 1, 1}, {5, 1, 1}, {5, 1, 1}, {5, 1, 1}};
  const Labels labels = {0, 0, 1, 1, 1};
  EXPECT_EQ(DunnIndex(points, labels), std::numeric_limits<double>::infinity());
  EXPECT_EQ(CalinskiHarabasz(points, labels), 1.0);  // no dispersion within the clusters
  EXPECT_EQ(DaviesBouldin(points, labels), 0.0);
  EXPECT_EQ(Silhouette(points, labels), 1.0);  // a = 0, b = 4 for every point
  EXPECT_EQ(VarietyIndex(points, labels), 0.0);
  // Two clusters sharing a position: Dunn 0.
  const Labels overlapping = {0, 1, 1, 0, 1};
  EXPECT_EQ(DunnIndex(points, overlapping), 0.0);
  // Singletons: K = n is allowed for Dunn, not for the sklearn indices.
  const std::vector<Point3f> three = {{0, 0, 0}, {3, 0, 0}, {0, 4, 0}};
  EXPECT_EQ(DunnIndex(three, {0, 1, 2}), std::numeric_limits<double>::infinity());
  EXPECT_THROW((void)Silhouette(three, {0, 1, 2}), std::invalid_argument);
  EXPECT_EQ(Silhouette(three, {0, 0, 1}), ((4.0 - 3.0) / 4.0 + (5.0 - 3.0) / 5.0 + 0.0) / 3.0);
}

TEST(ValidationIndices, IdenticalForEveryThreadCount) {
  const auto points = ReadPoints("points_std.f32");
  const Labels labels = ReadLabels("indices_noisy.i32");
  ValidationIndices reference;
  {
    const parallel::ThreadLimit one(1);
    reference = ComputeValidationIndices(points, labels, ValidationParams{});
  }
  for (const std::size_t threads : {2U, 8U}) {
    const parallel::ThreadLimit limit(static_cast<int>(threads));
    const auto r = ComputeValidationIndices(points, labels, ValidationParams{});
    EXPECT_EQ(r.calinski_harabasz, reference.calinski_harabasz);
    EXPECT_EQ(r.davies_bouldin, reference.davies_bouldin);
    EXPECT_EQ(r.silhouette, reference.silhouette);
    EXPECT_EQ(r.dunn, reference.dunn);
    EXPECT_EQ(r.variety, reference.variety);
  }
}

TEST(ValidationIndices, BadInputsAreClearErrors) {
  const std::vector<Point3f> points = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}, {6, 0, 0}};
  EXPECT_THROW((void)CalinskiHarabasz(points, {0, 0, 1}), std::invalid_argument);  // sizes
  try {
    (void)DaviesBouldin(points, {0, 0, 0, 0});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("2 to n - 1 clusters, got 1"));
  }
  EXPECT_THROW((void)Silhouette(points, {0, 1, 2, 3}), std::invalid_argument);  // K = n
  EXPECT_THROW((void)DunnIndex(points, {0, 0, 0, kUnassigned}), std::invalid_argument);
  EXPECT_THROW((void)VarietyIndex(points, {-1, -1, -1, -1}), std::invalid_argument);
  EXPECT_THROW((void)ComputeValidationIndices({}, {}, ValidationParams{}), std::invalid_argument);
  EXPECT_EQ(VarietyIndex(points, {0, 0, 0, 0}), (9.0 + 4.0 + 4.0 + 9.0) / 4);  // K = 1 is fine
  auto with_nan = points;
  with_nan[2].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)CalinskiHarabasz(with_nan, {0, 0, 1, 1}), std::invalid_argument);
  // A non-finite point that is not scored is ignored.
  EXPECT_NO_THROW((void)CalinskiHarabasz(with_nan, {0, 0, kUnassigned, 1}));
}

}  // namespace
}  // namespace lidarclust
