// Region-wise ground model on synthetic scans with a known answer: a simulated 64-beam sensor
// (HDL-64E elevations, 0.2 degree azimuth steps, 1 cm range noise, fixed seed) cast against
// ground surfaces (flat, a 10 % slope, a 15 cm curb) and boxes (cars, a wall). Every point
// knows whether it hit ground.
#include "lidarclust/core/ground_regionwise.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace lidarclust {
namespace {

constexpr float kSensorHeight = 1.73F;

/// A ground piece: the plane z = z0 + gx * x + gy * y where a * x + b * y >= c (a half-plane;
/// a = b = 0, c = 0 means everywhere).
struct GroundPiece {
  float z0, gx, gy;
  float a = 0, b = 0, c = 0;
};

/// An axis-aligned box (a car, a wall, a curb face).
struct Box {
  Eigen::Vector3f lo, hi;
};

/// Ground pieces (the nearest hit wins) and boxes; steps such as a curb face are thin boxes.
struct Scene {
  std::vector<GroundPiece> ground;
  std::vector<Box> boxes;
};

struct Scan {
  PointCloud cloud;
  std::vector<std::uint8_t> is_ground;  // truth per point
  std::vector<int> box_of;              // box index per point, -1 for ground
};

std::optional<float> HitGround(const GroundPiece& g, const Eigen::Vector3f& d) {
  // Ray p = t d from the origin; plane z = z0 + gx x + gy y.
  const float denom = d.z() - g.gx * d.x() - g.gy * d.y();
  if (std::fabs(denom) < 1e-9F) return std::nullopt;
  const float t = g.z0 / denom;
  if (t <= 0.0F) return std::nullopt;
  const Eigen::Vector3f p = t * d;
  if (g.a * p.x() + g.b * p.y() < g.c) return std::nullopt;
  return t;
}

std::optional<float> HitBox(const Box& box, const Eigen::Vector3f& d) {
  float t0 = 0.0F;
  float t1 = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(d[k]) < 1e-12F) {
      if (0.0F < box.lo[k] || 0.0F > box.hi[k]) return std::nullopt;
      continue;
    }
    float a = box.lo[k] / d[k];
    float b = box.hi[k] / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 0.0F) return std::nullopt;
  return t0;
}

/// Casts the beams of a 64-beam sensor (elevations -24.9 to +2 degrees) at the scene.
Scan CastScan(const Scene& scene, float max_range = 100.0F) {
  Scan scan;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0F, 0.01F);
  constexpr int kBeams = 64;
  constexpr int kSteps = 1800;
  for (int beam = 0; beam < kBeams; ++beam) {
    const float elevation = (-24.9F + 26.9F * static_cast<float>(beam) / (kBeams - 1)) *
                            std::numbers::pi_v<float> / 180.0F;
    for (int step = 0; step < kSteps; ++step) {
      const float azimuth = 2.0F * std::numbers::pi_v<float> * static_cast<float>(step) / kSteps;
      const Eigen::Vector3f d(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      float best = max_range;
      int best_box = -2;
      for (const GroundPiece& g : scene.ground) {
        if (const auto t = HitGround(g, d); t && *t < best) {
          best = *t;
          best_box = -1;
        }
      }
      for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
        if (const auto t = HitBox(scene.boxes[i], d); t && *t < best) {
          best = *t;
          best_box = static_cast<int>(i);
        }
      }
      if (best_box == -2) continue;
      const float range = best + noise(rng);
      scan.cloud.points.emplace_back(range * d);
      scan.is_ground.push_back(best_box == -1 ? 1 : 0);
      scan.box_of.push_back(best_box);
    }
  }
  return scan;
}

GroundPiece Flat() { return {-kSensorHeight, 0.0F, 0.0F}; }

/// A car (4.5 x 1.8 x 1.5 m) standing on flat ground, centred at (x, y).
Box Car(float x, float y) {
  return {{x - 2.25F, y - 0.9F, -kSensorHeight}, {x + 2.25F, y + 0.9F, -kSensorHeight + 1.5F}};
}

struct Score {
  std::size_t truth = 0, predicted = 0, hit = 0;
  [[nodiscard]] double Recall() const { return truth ? double(hit) / double(truth) : 1.0; }
  [[nodiscard]] double Precision() const {
    return predicted ? double(hit) / double(predicted) : 1.0;
  }
};

std::vector<std::uint8_t> Mask(std::size_t n, const GroundSegmentation& seg) {
  std::vector<std::uint8_t> mask(n, 0);
  for (const auto i : seg.ground) mask[i] = 1;
  return mask;
}

/// Ground recall and precision over the points the predicate selects.
template <typename Select>
Score ScoreWhere(const Scan& scan, const std::vector<std::uint8_t>& mask, Select select) {
  Score s;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!select(i)) continue;
    s.truth += scan.is_ground[i];
    s.predicted += mask[i];
    s.hit += scan.is_ground[i] & mask[i];
  }
  return s;
}

bool InGrid(const Point3f& p, const RegionGroundParams& params = {}) {
  const float r = std::hypot(p.x(), p.y());
  return r >= params.min_range_m && r < params.max_range_m;
}

GroundSegmentation SegmentAll(const PointCloud& cloud, const RegionGroundParams& params = {}) {
  return SegmentGroundRegionwise(cloud, AllIndices(cloud.size()), params);
}

/// Points of boxes more than `above` over the flat ground that were taken for ground.
std::size_t BoxPointsAsGround(const Scan& scan, const std::vector<std::uint8_t>& mask,
                              float above) {
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (scan.box_of[i] >= 0 && scan.cloud.points[i].z() > -kSensorHeight + above) {
      wrong += mask[i];
    }
  }
  return wrong;
}

TEST(RegionGround, FlatGroundWithCarsAndAWall) {
  Scene scene;
  scene.ground = {Flat()};
  scene.boxes = {Car(8.0F, -3.0F),
                 Car(15.0F, 3.5F),
                 Car(-12.0F, -3.0F),
                 Car(25.0F, -3.2F),
                 // A wall 2.5 m tall along the road, 7 m to the left.
                 {{-40.0F, 7.0F, -kSensorHeight}, {40.0F, 7.3F, -kSensorHeight + 2.5F}}};
  const Scan scan = CastScan(scene);
  const auto mask = Mask(scan.cloud.size(), SegmentAll(scan.cloud));
  // Precision leaves out the lowest 0.2 m of the boxes, which touch the ground here (the
  // labelling ambiguity SemanticKITTI has at wheels and wall bases too).
  const Score ground = ScoreWhere(scan, mask, [&](std::size_t i) {
    const Point3f& p = scan.cloud.points[i];
    return InGrid(p) && (scan.box_of[i] < 0 || p.z() > -kSensorHeight + 0.2F);
  });
  EXPECT_GT(ground.truth, 50000U);
  EXPECT_GE(ground.Recall(), 0.99);
  EXPECT_GE(ground.Precision(), 0.999);
  // Nothing of a car or the wall more than 0.3 m above the ground (the real-scan check too).
  EXPECT_EQ(BoxPointsAsGround(scan, mask, 0.3F), 0U);
}

TEST(RegionGround, TenPercentSlopeRoadIsKept) {
  // Flat for x < 5 m, then rising 10 % ahead (it is 5.5 m up at 60 m).
  Scene scene;
  scene.ground = {{-kSensorHeight, 0.0F, 0.0F, -1.0F, 0.0F, -5.0F},
                  {-kSensorHeight - 0.5F, 0.1F, 0.0F, 1.0F, 0.0F, 5.0F}};
  const Scan scan = CastScan(scene);
  const auto mask = Mask(scan.cloud.size(), SegmentAll(scan.cloud));
  const Score slope = ScoreWhere(scan, mask, [&](std::size_t i) {
    return InGrid(scan.cloud.points[i]) && scan.cloud.points[i].x() > 5.0F;
  });
  EXPECT_GT(slope.truth, 20000U);
  EXPECT_GE(slope.Recall(), 0.99);
  const Score far = ScoreWhere(scan, mask, [&](std::size_t i) {
    return InGrid(scan.cloud.points[i]) && scan.cloud.points[i].x() > 40.0F;
  });
  EXPECT_GT(far.truth, 100U);
  EXPECT_GE(far.Recall(), 0.95);
}

TEST(RegionGround, DownhillSlopeIsKept) {
  Scene scene;
  scene.ground = {{-kSensorHeight, 0.0F, 0.0F, -1.0F, 0.0F, -5.0F},
                  {-kSensorHeight + 0.4F, -0.08F, 0.0F, 1.0F, 0.0F, 5.0F}};
  const Scan scan = CastScan(scene);
  const auto mask = Mask(scan.cloud.size(), SegmentAll(scan.cloud));
  const Score slope = ScoreWhere(scan, mask, [&](std::size_t i) {
    return InGrid(scan.cloud.points[i]) && scan.cloud.points[i].x() > 5.0F;
  });
  EXPECT_GT(slope.truth, 10000U);
  EXPECT_GE(slope.Recall(), 0.99);
}

TEST(RegionGround, CurbToSidewalkBothSidesAreGround) {
  // Road for y < 4 m, a 15 cm curb, the sidewalk beyond; a parked car on the road.
  constexpr float kCurb = 0.15F;
  Scene scene;
  scene.ground = {{-kSensorHeight, 0.0F, 0.0F, 0.0F, -1.0F, -4.0F},
                  {-kSensorHeight + kCurb, 0.0F, 0.0F, 0.0F, 1.0F, 4.0F}};
  // The curb face: a thin box from the road up to the sidewalk.
  scene.boxes = {{{-100.0F, 4.0F, -kSensorHeight}, {100.0F, 4.01F, -kSensorHeight + kCurb}},
                 Car(10.0F, 2.8F)};
  Scan scan = CastScan(scene);
  for (std::size_t i = 0; i < scan.box_of.size(); ++i) {
    if (scan.box_of[i] == 0) scan.is_ground[i] = 1;  // the curb face counts as ground
  }
  const auto mask = Mask(scan.cloud.size(), SegmentAll(scan.cloud));
  const auto& pts = scan.cloud.points;
  const Score road = ScoreWhere(scan, mask, [&](std::size_t i) {
    return InGrid(pts[i]) && pts[i].y() < 3.8F && scan.box_of[i] != 1;
  });
  const Score sidewalk = ScoreWhere(scan, mask, [&](std::size_t i) {
    return InGrid(pts[i]) && pts[i].y() > 4.2F && scan.box_of[i] != 1;
  });
  EXPECT_GT(sidewalk.truth, 10000U);
  EXPECT_GE(road.Recall(), 0.99);
  EXPECT_GE(sidewalk.Recall(), 0.98);
  std::size_t car_as_ground = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    car_as_ground += scan.box_of[i] == 1 && pts[i].z() > -kSensorHeight + 0.35F ? mask[i] : 0;
  }
  EXPECT_EQ(car_as_ground, 0U);
}

TEST(RegionGround, CarRoofsAreNeverGround) {
  // Cars at many ranges and bearings, one right beside the sensor, a queue ahead, and a van
  // (2.5 m) whose roof the sensor cannot see.
  Scene scene;
  scene.ground = {Flat()};
  for (const float x : {6.0F, 11.0F, 16.0F, 22.0F, 30.0F, 45.0F}) {
    scene.boxes.push_back(Car(x, 0.0F));
    scene.boxes.push_back(Car(-x, -3.5F));
  }
  scene.boxes.push_back(Car(0.0F, 3.2F));
  scene.boxes.push_back({{9.0F, -9.0F, -kSensorHeight}, {15.0F, -7.0F, -kSensorHeight + 2.5F}});
  const Scan scan = CastScan(scene);
  const auto mask = Mask(scan.cloud.size(), SegmentAll(scan.cloud));
  std::size_t roof_points = 0;
  std::size_t roof_as_ground = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (scan.box_of[i] < 0) continue;
    const auto& box = scene.boxes[static_cast<std::size_t>(scan.box_of[i])];
    if (scan.cloud.points[i].z() > box.hi.z() - 0.05F) {
      ++roof_points;
      roof_as_ground += mask[i];
    }
  }
  EXPECT_GT(roof_points, 1000U);
  EXPECT_EQ(roof_as_ground, 0U);
  EXPECT_EQ(BoxPointsAsGround(scan, mask, 0.3F), 0U);
}

TEST(RegionGround, FlatRoadInTheBinsOfAnEmbankmentFootIsGroundThroughBorrowedPlanes) {
  // The road ends 15 m ahead at the foot of an embankment (30 and 45 degrees). The bins of the
  // ring holding the foot are too steep for a plane of their own, so without borrowing the road
  // in them is lost; the flat bins inwards lend their plane, which runs through those bins'
  // lowest points. (Measured: recall 0.936 / 0.932 without, 1.000 with.)
  for (const float slope : {0.58F, 1.0F}) {
    constexpr float kFoot = 15.0F;
    Scene scene;
    scene.ground = {Flat(), {-kSensorHeight - slope * kFoot, slope, 0.0F, 1.0F, 0.0F, kFoot}};
    const Scan scan = CastScan(scene);
    RegionGroundParams without;
    without.borrow_neighbour_ground = false;
    const auto off = Mask(scan.cloud.size(), SegmentAll(scan.cloud, without));
    const auto on = Mask(scan.cloud.size(), SegmentAll(scan.cloud));
    const auto road_before_foot = [&](std::size_t i) {
      const Point3f& p = scan.cloud.points[i];
      return p.x() > kFoot - 4.0F && p.x() < kFoot && std::fabs(p.y()) < 4.0F;
    };
    const Score before = ScoreWhere(scan, off, road_before_foot);
    const Score after = ScoreWhere(scan, on, road_before_foot);
    EXPECT_GT(after.truth, 900U);
    EXPECT_LT(before.Recall(), 0.95) << "slope " << slope;
    EXPECT_GE(after.Recall(), 0.999) << "slope " << slope;
    EXPECT_GE(after.Precision(), 0.999) << "slope " << slope;
  }
}

TEST(RegionGround, AllGroundCloudIsGround) {
  Scene scene;
  scene.ground = {Flat()};
  const Scan scan = CastScan(scene);
  const auto seg = SegmentAll(scan.cloud);
  std::size_t in_grid = 0;
  for (const auto& p : scan.cloud.points) in_grid += InGrid(p) ? 1 : 0;
  EXPECT_GE(static_cast<double>(seg.ground.size()), 0.995 * static_cast<double>(in_grid));
  // Outside [min_range, max_range) nothing is ground.
  for (const auto i : seg.ground) EXPECT_TRUE(InGrid(scan.cloud.points[i]));
}

TEST(RegionGround, EmptyCloudAndEmptySubset) {
  const PointCloud empty;
  const auto seg = SegmentGroundRegionwise(empty, {}, RegionGroundParams{});
  EXPECT_TRUE(seg.ground.empty());
  EXPECT_TRUE(seg.non_ground.empty());
  PointCloud one;
  one.points = {{5.0F, 0.0F, -kSensorHeight}};
  const auto none = SegmentGroundRegionwise(one, {}, RegionGroundParams{});
  EXPECT_TRUE(none.ground.empty());
  EXPECT_TRUE(none.non_ground.empty());
}

TEST(RegionGround, SinglePointIsNotGround) {
  // One point cannot make a plane (min_bin_points), even lying exactly on the ground.
  PointCloud one;
  one.points = {{5.0F, 0.0F, -kSensorHeight}};
  const auto seg = SegmentAll(one);
  EXPECT_TRUE(seg.ground.empty());
  EXPECT_EQ(seg.non_ground, (Indices{0}));
}

TEST(RegionGround, NonFinitePointsAreNonGroundAndHarmless) {
  Scene scene;
  scene.ground = {Flat()};
  const Scan scan = CastScan(scene);
  const auto clean = SegmentAll(scan.cloud);
  PointCloud dirty = scan.cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  dirty.points.emplace_back(nan, 5.0F, -kSensorHeight);
  dirty.points.emplace_back(5.0F, 0.0F, nan);
  dirty.points.emplace_back(inf, 0.0F, -kSensorHeight);
  dirty.points.emplace_back(6.0F, 1.0F, -inf);
  const auto seg = SegmentAll(dirty);
  EXPECT_EQ(seg.ground, clean.ground);
  const std::size_t n = scan.cloud.size();
  EXPECT_THAT(seg.non_ground,
              ::testing::IsSupersetOf(
                  {static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(n + 1),
                   static_cast<std::uint32_t>(n + 2), static_cast<std::uint32_t>(n + 3)}));
}

TEST(RegionGround, SubsetIsSplitExactlyAndInOrder) {
  Scene scene;
  scene.ground = {Flat()};
  scene.boxes = {Car(8.0F, -3.0F)};
  const Scan scan = CastScan(scene);
  Indices subset;
  for (std::uint32_t i = 0; i < scan.cloud.size(); i += 3) subset.push_back(i);
  const auto seg = SegmentGroundRegionwise(scan.cloud, subset, RegionGroundParams{});
  EXPECT_TRUE(std::is_sorted(seg.ground.begin(), seg.ground.end()));
  EXPECT_TRUE(std::is_sorted(seg.non_ground.begin(), seg.non_ground.end()));
  Indices all = seg.ground;
  all.insert(all.end(), seg.non_ground.begin(), seg.non_ground.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, subset);
  EXPECT_GT(seg.ground.size(), subset.size() / 2);
}

TEST(RegionGround, SubsetIndexOutsideTheCloudThrows) {
  PointCloud cloud;
  cloud.points = {{5.0F, 0.0F, -1.7F}};
  EXPECT_THROW((void)SegmentGroundRegionwise(cloud, {0, 1}, RegionGroundParams{}),
               std::invalid_argument);
}

TEST(RegionGround, DeterministicAcrossCallsAndThreads) {
  Scene scene;
  scene.ground = {Flat()};
  scene.boxes = {Car(8.0F, -3.0F), Car(15.0F, 3.5F)};
  const Scan scan = CastScan(scene);
  const auto first = SegmentAll(scan.cloud);
  // A smaller cloud in between must leave no trace in the reused per-thread storage.
  PointCloud small;
  small.points.assign(scan.cloud.points.begin(), scan.cloud.points.begin() + 1000);
  (void)SegmentAll(small);
  EXPECT_EQ(SegmentAll(scan.cloud).ground, first.ground);
  std::vector<GroundSegmentation> results(4);
  std::vector<std::thread> threads;
  for (auto& result : results) {
    threads.emplace_back([&result, &scan] { result = SegmentAll(scan.cloud); });
  }
  for (auto& t : threads) t.join();
  for (const auto& result : results) {
    EXPECT_EQ(result.ground, first.ground);
    EXPECT_EQ(result.non_ground, first.non_ground);
  }
}

TEST(RegionGround, OddButValidSettingsRun) {
  Scene scene;
  scene.ground = {Flat()};
  const Scan scan = CastScan(scene, 300.0F);
  RegionGroundParams coarse;
  coarse.zone_rings = {1, 1, 1, 1};
  coarse.zone_sectors = {1, 1, 1, 1};
  coarse.fit_iterations = 1;
  const auto one_bin_per_zone = SegmentAll(scan.cloud, coarse);
  EXPECT_GT(one_bin_per_zone.ground.size(), scan.cloud.size() / 2);
  RegionGroundParams fine;
  fine.max_range_m = 9000.0F;
  fine.zone_start_m = {3.0F, 4.0F, 5.0F};
  fine.zone_rings = {64, 64, 64, 64};
  fine.zone_sectors = {1024, 1024, 1024, 1024};  // 262144 bins, the most Validate allows
  const auto tiny_bins = SegmentAll(scan.cloud, fine);
  EXPECT_EQ(tiny_bins.ground.size() + tiny_bins.non_ground.size(), scan.cloud.size());
  RegionGroundParams low;
  low.sensor_height_m = 0.0F;  // every point is then far below the expected ground
  const auto shifted = SegmentAll(scan.cloud, low);
  EXPECT_EQ(shifted.ground.size() + shifted.non_ground.size(), scan.cloud.size());
}

}  // namespace
}  // namespace lidarclust
