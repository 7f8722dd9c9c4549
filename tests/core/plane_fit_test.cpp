#include "lidarclust/core/plane_fit.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "geometry_test_data.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

using ::testing::HasSubstr;

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double c = std::abs(a.cast<double>().normalized().dot(b.cast<double>().normalized()));
  return std::acos(std::min(1.0, c)) * 180.0 / std::numbers::pi;
}

double Distance(const Eigen::Vector4f& plane, const Point3f& p) {
  return std::abs(plane.head<3>().cast<double>().dot(p.cast<double>()) + plane[3]);
}

// The plane through (0, 0, -1.7) tilted 10 degrees about (1, 1, 0), 1 cm noise, ten boxes
// standing on it (points 0.3-1.6 m above it) and 30 % uniform outliers in the volume.
struct TiltedScene {
  PointCloud cloud;
  Eigen::Vector4f plane;
  Indices plane_points;
};

TiltedScene MakeTiltedScene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::Vector3f normal = Eigen::AngleAxisf(10.0F * std::numbers::pi_v<float> / 180.0F,
                                                   Eigen::Vector3f(1, 1, 0).normalized()) *
                                 Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f origin(0, 0, -1.7F);
  const Eigen::Vector3f e1 = normal.cross(Eigen::Vector3f::UnitY()).normalized();
  const Eigen::Vector3f e2 = normal.cross(e1);
  std::uniform_real_distribution<float> span(-25.0F, 25.0F);
  std::normal_distribution<float> noise(0.0F, 0.01F);
  TiltedScene scene;
  scene.plane = Eigen::Vector4f(normal.x(), normal.y(), normal.z(), -normal.dot(origin));
  for (int i = 0; i < 14000; ++i) {
    scene.plane_points.push_back(static_cast<std::uint32_t>(scene.cloud.size()));
    scene.cloud.points.push_back(origin + span(rng) * e1 + span(rng) * e2 + noise(rng) * normal);
  }
  std::uniform_real_distribution<float> unit(0.0F, 1.0F);
  for (int box = 0; box < 10; ++box) {
    const float u0 = span(rng) * 0.8F;
    const float v0 = span(rng) * 0.8F;
    for (int i = 0; i < 300; ++i) {
      const float height = 0.3F + 1.3F * unit(rng);
      const float u = u0 + 4.0F * unit(rng);
      const float v = v0 + (i % 2 == 0 ? 0.0F : 2.0F * unit(rng));
      scene.cloud.points.push_back(origin + u * e1 + v * e2 + height * normal);
    }
  }
  const std::size_t inliers_and_boxes = scene.cloud.size();
  const auto outliers =
      static_cast<std::size_t>(0.3 / 0.7 * static_cast<double>(inliers_and_boxes));
  std::uniform_real_distribution<float> height(-6.0F, 4.0F);
  for (std::size_t i = 0; i < outliers; ++i) {
    scene.cloud.points.emplace_back(span(rng), span(rng), height(rng));
  }
  return scene;
}

void ExpectInliersMatchPlane(const PointCloud& cloud, const Indices& subset,
                             const PlaneFitResult& fit, float threshold) {
  std::size_t next = 0;
  for (const auto i : subset) {
    const double d = Distance(fit.plane, cloud.points[i]);
    const bool inlier = next < fit.inliers.size() && fit.inliers[next] == i;
    if (inlier) ++next;
    if (std::abs(d - threshold) > 1e-5) {
      ASSERT_EQ(inlier, d < threshold) << "point " << i << " at " << d;
    }
  }
  ASSERT_EQ(next, fit.inliers.size());
}

TEST(FitGroundPlane, RecoversATiltedPlaneWithBoxesAndOutliers) {
  const TiltedScene scene = MakeTiltedScene(1);
  const Indices all = AllIndices(scene.cloud.size());
  for (const PlaneCost cost : {PlaneCost::kRansac, PlaneCost::kMsac}) {
    PlaneFitParams params;
    params.cost = cost;
    const PlaneFitResult fit = FitGroundPlane(scene.cloud, all, params);
    ASSERT_TRUE(fit.found);
    EXPECT_NEAR(fit.plane.head<3>().norm(), 1.0F, 1e-5F);
    EXPECT_GE(fit.plane.z(), 0.0F);
    EXPECT_LT(AngleDeg(fit.plane.head<3>(), scene.plane.head<3>()), 0.5);
    EXPECT_NEAR(fit.plane[3], scene.plane[3], 0.02F);
    EXPECT_GT(fit.iterations, 0);
    EXPECT_LE(fit.iterations, params.max_iterations);
    // Every point of the plane is an inlier, and the inliers are exactly the points near it.
    for (const auto i : scene.plane_points) {
      ASSERT_TRUE(std::binary_search(fit.inliers.begin(), fit.inliers.end(), i)) << i;
    }
    ExpectInliersMatchPlane(scene.cloud, all, fit, params.distance_threshold_m);
    EXPECT_LT(fit.inliers.size(), scene.plane_points.size() * 11 / 10);
  }
}

TEST(FitGroundPlane, ReportsTheCostOfThePlaneOverAllPoints) {
  const TiltedScene scene = MakeTiltedScene(2);
  const Indices subset = testing::EveryNth(scene.cloud.size(), 2);
  for (const PlaneCost cost : {PlaneCost::kRansac, PlaneCost::kMsac}) {
    PlaneFitParams params;
    params.cost = cost;
    const PlaneFitResult fit = FitGroundPlane(scene.cloud, subset, params);
    ASSERT_TRUE(fit.found);
    double expected = 0.0;
    const double t = params.distance_threshold_m;
    for (const auto i : subset) {
      const double d = Distance(fit.plane, scene.cloud.points[i]);
      expected += cost == PlaneCost::kRansac ? (d < t ? 0.0 : 1.0) : std::min(d * d, t * t);
    }
    EXPECT_NEAR(fit.cost, expected, 1e-4 * expected + 2.0);
    ExpectInliersMatchPlane(scene.cloud, subset, fit, params.distance_threshold_m);
  }
}

// A large vertical wall (x = 10, from 2.2 m above the ground up) and a small patch of ground
// (z = -1.7): the ground has a fifth of the points, so only the tilt limit makes it win. (The
// gap keeps the answer sharp: with the wall's foot on the ground, a plane tilted by a degree
// towards the wall rightly scores better by taking in a band of the wall.)
PointCloud WallAndGround() {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> unit(0.0F, 1.0F);
  std::normal_distribution<float> noise(0.0F, 0.01F);
  PointCloud cloud;
  for (int i = 0; i < 2000; ++i) {
    cloud.points.emplace_back(8.0F * unit(rng), -4.0F + 8.0F * unit(rng), -1.7F + noise(rng));
  }
  for (int i = 0; i < 8000; ++i) {
    cloud.points.emplace_back(10.0F + noise(rng), -30.0F + 60.0F * unit(rng),
                              0.5F + 14.5F * unit(rng));
  }
  return cloud;
}

TEST(FitGroundPlane, TiltLimitPicksTheGroundNotTheWall) {
  const PointCloud cloud = WallAndGround();
  for (const PlaneCost cost : {PlaneCost::kRansac, PlaneCost::kMsac}) {
    PlaneFitParams params;
    params.cost = cost;
    const PlaneFitResult ground = FitGroundPlane(cloud, AllIndices(cloud.size()), params);
    ASSERT_TRUE(ground.found);
    EXPECT_LT(AngleDeg(ground.plane.head<3>(), Eigen::Vector3f::UnitZ()), 0.5);
    EXPECT_NEAR(ground.plane[3], 1.7F, 0.02F);
    EXPECT_GE(ground.inliers.size(), 2000U);
    EXPECT_LT(ground.inliers.size(), 2200U);

    params.max_tilt_deg = 90.0F;  // no limit: the wall has the most points
    const PlaneFitResult wall = FitGroundPlane(cloud, AllIndices(cloud.size()), params);
    ASSERT_TRUE(wall.found);
    EXPECT_LT(AngleDeg(wall.plane.head<3>(), Eigen::Vector3f::UnitX()), 0.5);
    EXPECT_GE(wall.inliers.size(), 7900U);
  }
}

TEST(FitGroundPlane, KittiFrame000008GroundIsNearTheSensorHeight) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  for (const PlaneCost cost : {PlaneCost::kRansac, PlaneCost::kMsac}) {
    PlaneFitParams params;
    params.cost = cost;
    const PlaneFitResult fit = FitGroundPlane(cloud, AllIndices(cloud.size()), params);
    ASSERT_TRUE(fit.found);
    // The HDL-64E is mounted 1.73 m above the road (KITTI setup).
    EXPECT_LT(AngleDeg(fit.plane.head<3>(), Eigen::Vector3f::UnitZ()), 2.0);
    EXPECT_NEAR(-fit.plane[3] / fit.plane[2], -1.73F, 0.1F);
    EXPECT_GT(fit.inliers.size(), cloud.size() / 3);
    EXPECT_LT(fit.inliers.size(), cloud.size() * 3 / 4);
    ExpectInliersMatchPlane(cloud, AllIndices(cloud.size()), fit, params.distance_threshold_m);
  }
}

TEST(FitGroundPlane, KittiFrame000008GoldenNumbers) {
  // Seed 0, defaults; MSAC's truncated cost settles a little lower than RANSAC's count.
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  PlaneFitParams params;
  const PlaneFitResult msac = FitGroundPlane(cloud, AllIndices(cloud.size()), params);
  EXPECT_NEAR(-msac.plane[3] / msac.plane[2], -1.7257F, 0.005F);
  EXPECT_NEAR(static_cast<double>(msac.inliers.size()), 49040.0, 250.0);
  params.cost = PlaneCost::kRansac;
  const PlaneFitResult ransac = FitGroundPlane(cloud, AllIndices(cloud.size()), params);
  EXPECT_NEAR(-ransac.plane[3] / ransac.plane[2], -1.7013F, 0.005F);
  EXPECT_NEAR(static_cast<double>(ransac.inliers.size()), 48734.0, 250.0);
}

TEST(FitGroundPlane, SameSeedSameResultForAnyThreadCount) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Indices all = AllIndices(cloud.size());
  PlaneFitParams params;
  params.seed = 42;
  params.probability = 1.0;  // all 1000 iterations: many parallel batches
  auto fit_with_threads = [&](int threads) {
    const parallel::ThreadLimit limit(threads);
    return FitGroundPlane(cloud, all, params);
  };
  const PlaneFitResult one = fit_with_threads(1);
  for (const int threads : {2, 4}) {
    const PlaneFitResult other = fit_with_threads(threads);
    EXPECT_EQ(other.plane, one.plane);
    EXPECT_EQ(other.inliers, one.inliers);
    EXPECT_EQ(other.iterations, one.iterations);
    EXPECT_EQ(other.cost, one.cost);
  }
  EXPECT_EQ(one.iterations, 1000);
  // Another seed draws other hypotheses but finds the same ground.
  params.seed = 43;
  const PlaneFitResult reseeded = FitGroundPlane(cloud, all, params);
  EXPECT_LT(AngleDeg(reseeded.plane.head<3>(), one.plane.head<3>()), 0.5);
  EXPECT_NEAR(reseeded.plane[3], one.plane[3], 0.05F);
}

TEST(FitGroundPlane, StopsEarlyOnceConfident) {
  PointCloud cloud;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) cloud.points.emplace_back(i * 0.5F, j * 0.5F, -1.0F);
  }
  PlaneFitParams params;
  const PlaneFitResult fit = FitGroundPlane(cloud, AllIndices(cloud.size()), params);
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.iterations, 32);  // every point is an inlier: one batch is enough
  EXPECT_EQ(fit.inliers.size(), cloud.size());
  EXPECT_NEAR(fit.plane[2], 1.0F, 1e-6F);
  EXPECT_NEAR(fit.plane[3], 1.0F, 1e-5F);
  EXPECT_NEAR(fit.cost, 0.0, 1e-9);
  params.probability = 1.0;
  params.max_iterations = 77;
  EXPECT_EQ(FitGroundPlane(cloud, AllIndices(cloud.size()), params).iterations, 77);
  params.max_score_points = 0;  // score on every point
  EXPECT_EQ(FitGroundPlane(cloud, AllIndices(cloud.size()), params).inliers.size(), cloud.size());
}

TEST(FitGroundPlane, DegenerateInputs) {
  PointCloud cloud;
  PlaneFitParams params;
  params.max_iterations = 50;
  PlaneFitResult fit = FitGroundPlane(cloud, {}, params);
  EXPECT_FALSE(fit.found);
  EXPECT_EQ(fit.iterations, 0);
  EXPECT_EQ(fit.plane, Eigen::Vector4f::Zero());
  cloud.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(FitGroundPlane(cloud, {0}, params).found);
  EXPECT_FALSE(FitGroundPlane(cloud, {0, 1}, params).found);
  fit = FitGroundPlane(cloud, {0, 1, 2}, params);  // collinear
  EXPECT_FALSE(fit.found);
  EXPECT_EQ(fit.iterations, 50);
  EXPECT_TRUE(fit.inliers.empty());
  fit = FitGroundPlane(cloud, {0, 1, 3}, params);
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.inliers, (Indices{0, 1, 3}));
  EXPECT_NEAR(fit.plane[2], 1.0F, 1e-6F);
  EXPECT_NEAR(fit.plane[3], 0.0F, 1e-6F);
  // All points the same: no plane.
  PointCloud same;
  same.points.assign(10, Point3f(1, 2, 3));
  EXPECT_FALSE(FitGroundPlane(same, AllIndices(10), params).found);
  // A vertical plane only, with the tilt limit: no plane.
  PointCloud wall;
  for (int i = 0; i < 100; ++i) wall.points.emplace_back(5.0F, i % 10, i / 10);
  EXPECT_FALSE(FitGroundPlane(wall, AllIndices(100), params).found);
}

TEST(FitGroundPlane, BadInputsAreErrors) {
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::numeric_limits<float>::quiet_NaN()}};
  EXPECT_THROW((void)FitGroundPlane(cloud, {0, 1, 3}, PlaneFitParams{}), std::invalid_argument);
  EXPECT_THROW((void)FitGroundPlane(cloud, {0, 1, 4}, PlaneFitParams{}), std::invalid_argument);
  auto message = [](const PlaneFitParams& p) -> std::string {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(PlaneFitParams{}), "");
  PlaneFitParams p;
  p.distance_threshold_m = 0.0F;
  EXPECT_THAT(message(p), HasSubstr("distance_threshold_m"));
  p = {};
  p.distance_threshold_m = std::numeric_limits<float>::infinity();
  EXPECT_THAT(message(p), HasSubstr("distance_threshold_m"));
  p = {};
  p.max_iterations = 0;
  EXPECT_THAT(message(p), HasSubstr("max_iterations"));
  p = {};
  p.max_tilt_deg = 91.0F;
  EXPECT_THAT(message(p), HasSubstr("max_tilt_deg"));
  p = {};
  p.max_tilt_deg = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(message(p), HasSubstr("max_tilt_deg"));
  p = {};
  p.probability = 0.0;
  EXPECT_THAT(message(p), HasSubstr("probability"));
  p = {};
  p.max_score_points = 2;
  EXPECT_THAT(message(p), HasSubstr("max_score_points"));
  p = {};
  p.cost = static_cast<PlaneCost>(7);
  EXPECT_THAT(message(p), HasSubstr("cost"));
}

TEST(GroundFromPlane, SplitsTheSubset) {
  PlaneFitResult fit;
  fit.found = true;
  fit.inliers = {2, 5, 9};
  const GroundSegmentation split = GroundFromPlane(fit, {1, 2, 3, 5, 8, 9});
  EXPECT_EQ(split.ground, (Indices{2, 5, 9}));
  EXPECT_EQ(split.non_ground, (Indices{1, 3, 8}));
  EXPECT_THROW((void)GroundFromPlane(fit, {1, 2, 3}), std::invalid_argument);
  const GroundSegmentation none = GroundFromPlane(PlaneFitResult{}, {4, 6});
  EXPECT_TRUE(none.ground.empty());
  EXPECT_EQ(none.non_ground, (Indices{4, 6}));
  EXPECT_TRUE(GroundFromPlane(PlaneFitResult{}, {}).non_ground.empty());
}

TEST(GroundFromPlane, MatchesTheFitOnARealScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Indices subset = testing::EveryNth(cloud.size(), 2);
  const PlaneFitResult fit = FitGroundPlane(cloud, subset, PlaneFitParams{});
  const GroundSegmentation split = GroundFromPlane(fit, subset);
  EXPECT_EQ(split.ground, fit.inliers);
  EXPECT_EQ(split.ground.size() + split.non_ground.size(), subset.size());
  for (const auto i : split.non_ground) {
    ASSERT_GE(Distance(fit.plane, cloud.points[i]), 0.2 - 1e-5);
  }
}

}  // namespace
}  // namespace lidarclust
