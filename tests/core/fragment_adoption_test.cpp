#include "lidarclust/core/fragment_adoption.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

namespace lidarclust {
namespace {

// The documented rule by brute force: the nearest clustered point (ties: smaller index) closer
// than radius_m + radius_growth_per_m * |p|, judged on the labels as given.
Labels Oracle(const PointCloud& cloud, const Labels& labels, const FragmentAdoptionParams& params) {
  Labels out = labels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Point3f& p = cloud.points[i];
    if (labels[i] != kUnassigned || !p.allFinite()) continue;
    const float reach = params.radius_m + params.radius_growth_per_m * p.norm();
    float best_sq = std::numeric_limits<float>::infinity();
    for (std::size_t j = 0; j < cloud.size(); ++j) {
      if (labels[j] < 0 || !cloud.points[j].allFinite()) continue;
      const Point3f d = cloud.points[j] - p;
      const float d_sq = d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
      if (d_sq < reach * reach && d_sq < best_sq) {
        best_sq = d_sq;
        out[i] = labels[j];
      }
    }
  }
  return out;
}

TEST(FragmentAdoption, MatchesBruteForceOnRandomLabelledClouds) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-20.0F, 20.0F);
    std::uniform_int_distribution<int> label(-2, 5);
    PointCloud cloud;
    Labels labels;
    for (int k = 0; k < 2000; ++k) {
      cloud.points.emplace_back(u(rng), u(rng), 0.1F * u(rng));
      labels.push_back(label(rng));
    }
    cloud.points[3] = Point3f(std::nanf(""), 0.0F, 0.0F);
    labels[3] = kUnassigned;
    // Non-finite clustered points attract nothing (one next to the loose point 10 in x and y).
    const float inf = std::numeric_limits<float>::infinity();
    cloud.points[4] = Point3f(cloud.points[10].x(), cloud.points[10].y(), std::nanf(""));
    cloud.points[5] = Point3f(cloud.points[10].x(), cloud.points[10].y(), inf);
    cloud.points[6] = Point3f(inf, cloud.points[10].y(), 0.0F);
    labels[4] = 0;
    labels[5] = 1;
    labels[6] = 2;
    labels[10] = kUnassigned;
    const FragmentAdoptionParams params{.radius_m = 0.3F, .radius_growth_per_m = 0.02F};
    const Labels expected = Oracle(cloud, labels, params);
    Labels got = labels;
    AdoptFragments(cloud, params, got);
    EXPECT_EQ(got, expected) << "seed " << seed;
    int adopted = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      adopted += got[i] != labels[i] ? 1 : 0;
      if (labels[i] == kGround) {
        EXPECT_EQ(got[i], kGround);
      }
    }
    EXPECT_GT(adopted, 20) << "seed " << seed;
    EXPECT_EQ(got[3], kUnassigned);
  }
}

TEST(FragmentAdoption, ARoofRingCutOffByWindowsJoinsItsCarAndAFarFragmentStaysAlone) {
  // A car 30 m away: body rings at 0.3 to 0.9 m, a roof ring 0.8 m above the body (the windows
  // gave no returns), reach 0.45 + 0.0225 * 30 = 1.1 m. A fragment 3 m behind stays loose.
  PointCloud cloud;
  Labels labels;
  for (float y = 0.0F; y <= 1.8F; y += 0.1F) {
    for (const float z : {-1.4F, -1.2F, -1.0F, -0.8F}) {
      cloud.points.emplace_back(30.0F, y, z);
      labels.push_back(0);
    }
    cloud.points.emplace_back(30.2F, y, 0.0F);  // roof ring
    labels.push_back(kUnassigned);
    cloud.points.emplace_back(33.0F, y, -1.0F);  // something behind
    labels.push_back(kUnassigned);
  }
  Labels got = labels;
  AdoptFragments(cloud, FragmentAdoptionParams{}, got);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool behind = cloud.points[i].x() == 33.0F;
    EXPECT_EQ(got[i], behind ? kUnassigned : 0) << cloud.points[i].transpose();
  }
}

TEST(FragmentAdoption, FarAwayPointsEmptyCloudsAndBadInput) {
  PointCloud cloud;
  cloud.points = {Point3f(0, 0, 0), Point3f(0.2F, 0, 0), Point3f(1e30F, 0, 0),
                  Point3f(-3e38F, 3e38F, 0)};
  Labels labels = {0, kUnassigned, kUnassigned, kUnassigned};
  AdoptFragments(cloud, FragmentAdoptionParams{}, labels);
  EXPECT_EQ(labels[1], 0);
  // The far points' reach spans the grid, but the cluster is farther still (or at infinity).
  EXPECT_EQ(labels, Oracle(cloud, {0, kUnassigned, kUnassigned, kUnassigned}, {}));
  Labels no_clusters = {kUnassigned, kGround, kUnassigned, kUnassigned};
  AdoptFragments(cloud, FragmentAdoptionParams{}, no_clusters);
  EXPECT_EQ(no_clusters, (Labels{kUnassigned, kGround, kUnassigned, kUnassigned}));
  Labels short_labels = {0};
  EXPECT_THROW(AdoptFragments(cloud, FragmentAdoptionParams{}, short_labels),
               std::invalid_argument);
  EXPECT_THROW(AdoptFragments(cloud, FragmentAdoptionParams{.radius_m = 0.0F}, labels),
               std::invalid_argument);
  EXPECT_THROW(AdoptFragments(cloud, FragmentAdoptionParams{.radius_growth_per_m = -1.0F}, labels),
               std::invalid_argument);
  PointCloud empty;
  Labels none;
  AdoptFragments(empty, FragmentAdoptionParams{}, none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace lidarclust
