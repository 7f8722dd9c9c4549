#include "lidarclust/core/ground_remnants.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

namespace lidarclust {
namespace {

// The documented rule written out by brute force: the nearest clustered point (ties: smaller
// index) closer than the radius, judged on the labels as given.
Labels Oracle(const PointCloud& cloud, const Labels& labels, float radius_m) {
  Labels out = labels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (labels[i] != kGround || !cloud.points[i].allFinite()) continue;
    float best_sq = std::numeric_limits<float>::infinity();
    std::int32_t best = kGround;
    for (std::size_t j = 0; j < cloud.size(); ++j) {
      if (labels[j] < 0) continue;
      const Point3f d = cloud.points[j] - cloud.points[i];
      const float d_sq = d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
      if (d_sq < radius_m * radius_m && d_sq < best_sq) {
        best_sq = d_sq;
        best = labels[j];
      }
    }
    out[i] = best;
  }
  return out;
}

TEST(GroundRemnants, MatchesBruteForceOnRandomLabelledClouds) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-6.0F, 6.0F);
    std::uniform_int_distribution<int> label(-2, 4);
    PointCloud cloud;
    Labels labels;
    for (int k = 0; k < 1500; ++k) {
      cloud.points.emplace_back(u(rng), u(rng), 0.1F * u(rng));
      labels.push_back(label(rng));
    }
    cloud.points[7] = Point3f(std::nanf(""), 0.0F, 0.0F);
    labels[7] = kGround;
    const Labels expected = Oracle(cloud, labels, 0.3F);
    Labels got = labels;
    AttachGroundRemnants(cloud, GroundRemnantParams{0.3F}, got);
    EXPECT_EQ(got, expected) << "seed " << seed;
    int changed = 0;
    for (std::size_t i = 0; i < got.size(); ++i) changed += got[i] != labels[i] ? 1 : 0;
    EXPECT_GT(changed, 50) << "seed " << seed;
    EXPECT_EQ(got[7], kGround);
  }
}

TEST(GroundRemnants, TyreBandJoinsTheCarAndTheRoadStaysGround) {
  PointCloud cloud;
  Labels labels;
  // A car side at x = 10 m from 0.1 m to 1.5 m above the road (z = -1.73), 5 cm spacing; its
  // tyre band below 0.1 m taken by the ground model; the road from 0.5 m away on.
  for (float y = 0.0F; y <= 4.0F; y += 0.05F) {
    for (float h = 0.0F; h <= 1.5F; h += 0.05F) {
      cloud.points.emplace_back(10.0F, y, -1.73F + h);
      labels.push_back(h < 0.1F ? kGround : 0);
    }
    for (float x = 10.5F; x <= 14.0F; x += 0.1F) {
      cloud.points.emplace_back(x, y, -1.73F);
      labels.push_back(kGround);
    }
  }
  Labels got = labels;
  AttachGroundRemnants(cloud, GroundRemnantParams{}, got);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool tyre = cloud.points[i].x() == 10.0F;
    EXPECT_EQ(got[i], tyre ? 0 : kGround) << cloud.points[i].transpose();
  }
}

TEST(GroundRemnants, NoClustersOrBadInput) {
  PointCloud cloud;
  cloud.points = {Point3f(0, 0, 0), Point3f(0.1F, 0, 0)};
  Labels labels = {kGround, kUnassigned};
  AttachGroundRemnants(cloud, GroundRemnantParams{}, labels);
  EXPECT_EQ(labels, (Labels{kGround, kUnassigned}));
  Labels short_labels = {kGround};
  EXPECT_THROW(AttachGroundRemnants(cloud, GroundRemnantParams{}, short_labels),
               std::invalid_argument);
  EXPECT_THROW(AttachGroundRemnants(cloud, GroundRemnantParams{-1.0F}, labels),
               std::invalid_argument);
  PointCloud empty;
  Labels none;
  AttachGroundRemnants(empty, GroundRemnantParams{}, none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace lidarclust
