#include "lidarclust/core/ground_remnants.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

namespace lidarclust {
namespace {

// The documented rule written out by brute force: the nearest clustered point (ties: smaller
// index) closer than the radius, judged on the labels as given; the raised radius for a ground
// point at least raised_height_m above the lowest ground point of the 3 x 3 squares around its
// own (squares of side max(1 m, 1.01 x the larger radius) from the smallest ground x and y).
Labels Oracle(const PointCloud& cloud, const Labels& labels, const GroundRemnantParams& params) {
  Labels out = labels;
  const float search = std::max(params.radius_m, params.raised_radius_m);
  const double side = std::max(1.0, 1.01 * static_cast<double>(search));
  double low[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (labels[i] != kGround || !cloud.points[i].allFinite()) continue;
    for (int a = 0; a < 2; ++a) low[a] = std::min(low[a], static_cast<double>(cloud.points[i][a]));
  }
  const auto square = [&](const Point3f& p, int a) {
    return static_cast<std::int64_t>(std::floor((static_cast<double>(p[a]) - low[a]) / side));
  };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (labels[i] != kGround || !cloud.points[i].allFinite()) continue;
    float lowest = std::numeric_limits<float>::infinity();
    for (std::size_t j = 0; j < cloud.size(); ++j) {
      if (labels[j] != kGround || !cloud.points[j].allFinite()) continue;
      if (std::abs(square(cloud.points[j], 0) - square(cloud.points[i], 0)) <= 1 &&
          std::abs(square(cloud.points[j], 1) - square(cloud.points[i], 1)) <= 1) {
        lowest = std::min(lowest, cloud.points[j].z());
      }
    }
    const Point3f& p = cloud.points[i];
    const bool raised =
        params.raised_radius_m > 0.0F && p.z() - lowest >= params.raised_height_m &&
        p.x() * p.x() + p.y() * p.y() >= params.raised_min_range_m * params.raised_min_range_m;
    const float radius_m = raised ? params.raised_radius_m : params.radius_m;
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

// AttachGroundRemnants on a copy of `labels`, expected equal to the oracle and to relabel more
// than `min_changed` points; returns its labels.
Labels ExpectOracleResult(const PointCloud& cloud, const Labels& labels,
                          const GroundRemnantParams& params, std::uint32_t seed, int min_changed) {
  const Labels expected = Oracle(cloud, labels, params);
  Labels got = labels;
  AttachGroundRemnants(cloud, params, got);
  EXPECT_EQ(got, expected) << "seed " << seed;
  int changed = 0;
  for (std::size_t i = 0; i < got.size(); ++i) changed += got[i] != labels[i] ? 1 : 0;
  EXPECT_GT(changed, min_changed) << "seed " << seed;
  return got;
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
    const GroundRemnantParams plain{.radius_m = 0.3F};
    const GroundRemnantParams raised{.radius_m = 0.3F,
                                     .raised_radius_m = 0.45F,
                                     .raised_height_m = 0.9F,
                                     .raised_min_range_m = 2.0F};
    for (const GroundRemnantParams& params : {plain, raised}) {
      const Labels got = ExpectOracleResult(cloud, labels, params, seed, 50);
      EXPECT_EQ(got[7], kGround);
    }
    // The raised radius reaches points the plain one does not (and only those above the band).
    Labels with_plain = labels;
    Labels with_raised = labels;
    AttachGroundRemnants(cloud, plain, with_plain);
    AttachGroundRemnants(cloud, raised, with_raised);
    int only_raised = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (with_plain[i] != with_raised[i]) {
        ++only_raised;
        EXPECT_EQ(with_plain[i], kGround);
      }
    }
    EXPECT_GT(only_raised, 5) << "seed " << seed;
  }
}

TEST(GroundRemnants, MatchesBruteForceOnSquareEdgesAndOnAWideMap) {
  // Ground points on the height map's square edges (1 m squares from the smallest ground x and
  // y) with clustered points just across them; once in one patch (the map is small: squares in
  // float) and once in two patches 6 km apart (over 4096 squares along x: squares in double).
  for (const float gap_m : {0.0F, 6000.0F}) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> cell(0, 11);
    std::uniform_real_distribution<float> offset(-0.29F, 0.29F);
    std::uniform_real_distribution<float> height(-0.2F, 0.4F);
    PointCloud cloud;
    Labels labels;
    for (int k = 0; k < 1200; ++k) {
      const float patch = k % 2 == 0 ? 0.0F : gap_m;
      const auto x = static_cast<float>(cell(rng));
      const auto y = static_cast<float>(cell(rng));
      if (k % 3 == 0) {
        cloud.points.emplace_back(patch + x, y, 0.0F);  // on a square's corner
        labels.push_back(kGround);
      } else {
        cloud.points.emplace_back(patch + x + offset(rng), y + offset(rng), height(rng));
        labels.push_back(k % 5);
      }
    }
    const GroundRemnantParams params{.radius_m = 0.3F,
                                     .raised_radius_m = 0.45F,
                                     .raised_height_m = 0.1F,
                                     .raised_min_range_m = 2.0F};
    ExpectOracleResult(cloud, labels, params, static_cast<std::uint32_t>(gap_m), 50);
  }
}

TEST(GroundRemnants, MatchesBruteForceInScanOrderWithTies) {
  // Points in scan order (rings 0.25 m apart across the raised radius's minimum range, points
  // about 5 cm apart along a ring), so that runs of ground points share a cell and the search
  // reuses the clustered points it gathered for the run, raised and plain points alternating
  // within a run; clustered points sparse, so that the nearest is often beyond the next cell;
  // every tenth clustered point repeated at a later index with another cluster, so that nearest
  // points tie (the smaller index wins).
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> jitter(-0.02F, 0.02F);
    std::uniform_real_distribution<float> height(-0.3F, 0.3F);
    std::uniform_int_distribution<int> kind(0, 99);
    PointCloud cloud;
    Labels labels;
    for (int ring = 0; ring < 10; ++ring) {
      const float range_m = 9.0F + 0.25F * static_cast<float>(ring);
      for (int k = 0; k < 400; ++k) {
        const float angle = 0.005F * static_cast<float>(k);
        cloud.points.emplace_back(range_m * std::cos(angle) + jitter(rng),
                                  range_m * std::sin(angle) + jitter(rng), height(rng));
        const int u = kind(rng);
        labels.push_back(u < 75 ? kGround : u < 85 ? kUnassigned : u % 4);
      }
    }
    const std::size_t original = cloud.size();
    int repeated = 0;
    for (std::size_t i = 0; i < original; i += 10) {
      if (labels[i] < 0) continue;
      const Point3f copy = cloud.points[i];
      cloud.points.push_back(copy);
      labels.push_back(labels[i] + 1);
      ++repeated;
    }
    ASSERT_GT(repeated, 40);
    const GroundRemnantParams plain{.radius_m = 0.2F};
    const GroundRemnantParams raised{.radius_m = 0.2F,
                                     .raised_radius_m = 0.35F,
                                     .raised_height_m = 0.12F,
                                     .raised_min_range_m = 10.0F};
    for (const GroundRemnantParams& params : {plain, raised}) {
      (void)ExpectOracleResult(cloud, labels, params, seed, 300);
    }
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

TEST(GroundRemnants, RaisedRadiusTakesAFarCarsSillButNotTheRoadUnderIt) {
  // A far car: its lowest clustered ring 0.45 m above the road, the ring below it (a sill,
  // 0.2 m above the road, 0.25 m lower) in the ground band, and the road at 0.3 m below the
  // sill. The plain radius (0.2 m) reaches neither; the raised one (0.35 m) takes the sill,
  // which stands 0.2 m above the lowest ground around it, and not the road.
  PointCloud cloud;
  Labels labels;
  for (float y = 0.0F; y <= 4.0F; y += 0.1F) {
    cloud.points.emplace_back(30.0F, y, -1.73F + 0.45F);  // clustered
    labels.push_back(0);
    cloud.points.emplace_back(30.0F, y, -1.73F + 0.2F);  // sill, in the ground band
    labels.push_back(kGround);
    for (float x = 29.0F; x <= 31.0F; x += 0.25F) {  // road, 0.3 m or more away
      cloud.points.emplace_back(x, y, -1.73F);
      labels.push_back(kGround);
    }
  }
  Labels plain = labels;
  AttachGroundRemnants(cloud, GroundRemnantParams{}, plain);
  EXPECT_EQ(plain, labels);
  Labels raised = labels;
  AttachGroundRemnants(
      cloud,
      GroundRemnantParams{.radius_m = 0.2F, .raised_radius_m = 0.35F, .raised_height_m = 0.12F},
      raised);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float height = cloud.points[i].z() + 1.73F;
    const std::int32_t expected = height > 0.1F ? 0 : kGround;
    EXPECT_EQ(raised[i], expected) << cloud.points[i].transpose();
  }
}

TEST(GroundRemnants, RaisedRadiusOnlyBeyondItsMinimumRange) {
  // The sill scene of the test above at 5 m: nearer than raised_min_range_m (10 m), the sill
  // keeps the plain radius and stays ground.
  PointCloud cloud;
  Labels labels;
  for (float y = 0.0F; y <= 2.0F; y += 0.1F) {
    cloud.points.emplace_back(5.0F, y, -1.73F + 0.45F);
    labels.push_back(0);
    cloud.points.emplace_back(5.0F, y, -1.73F + 0.2F);
    labels.push_back(kGround);
    cloud.points.emplace_back(4.0F, y, -1.73F);
    labels.push_back(kGround);
  }
  Labels got = labels;
  AttachGroundRemnants(cloud, GroundRemnantParams{.raised_radius_m = 0.35F}, got);
  EXPECT_EQ(got, labels);
  Labels anywhere = labels;
  AttachGroundRemnants(
      cloud, GroundRemnantParams{.raised_radius_m = 0.35F, .raised_min_range_m = 0.0F}, anywhere);
  EXPECT_NE(anywhere, labels);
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
  EXPECT_THROW(AttachGroundRemnants(
                   cloud, GroundRemnantParams{.radius_m = 0.3F, .raised_radius_m = 0.2F}, labels),
               std::invalid_argument);
  EXPECT_THROW(
      AttachGroundRemnants(
          cloud, GroundRemnantParams{.raised_radius_m = 0.4F, .raised_height_m = -1.0F}, labels),
      std::invalid_argument);
  PointCloud empty;
  Labels none;
  AttachGroundRemnants(empty, GroundRemnantParams{}, none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace lidarclust
