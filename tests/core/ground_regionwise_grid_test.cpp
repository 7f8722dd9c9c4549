// The pieces of the region-wise ground model against brute force: the fast azimuth against
// std::atan2, the zone grid's bins against a direct computation, the counting sort against
// std::stable_sort, and the per-bin plane fit against planes with a known answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "lidarclust/core/ground_regionwise.hpp"
#include "lidarclust/core/ground_regionwise_binned.hpp"
#include "lidarclust/core/ground_regionwise_grid.hpp"
#include "lidarclust/core/ground_regionwise_plane.hpp"

namespace lidarclust::detail {
namespace {

constexpr double kPi = std::numbers::pi;

double Azimuth(double y, double x) {
  const double a = std::atan2(y, x);
  return a < 0.0 ? a + 2.0 * kPi : a;
}

TEST(FastAzimuth, MatchesAtan2Within2e5Radians) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> coord(-100.0F, 100.0F);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float x = coord(rng);
    const float y = coord(rng);
    const double err = std::fabs(FastAzimuth(y, x) - Azimuth(y, x));
    worst = std::max(worst, std::min(err, 2.0 * kPi - err));
  }
  EXPECT_LT(worst, 2e-5);
  // The axes and the diagonals.
  EXPECT_NEAR(FastAzimuth(0.0F, 1.0F), 0.0, 1e-6);
  EXPECT_NEAR(FastAzimuth(1.0F, 0.0F), 0.5 * kPi, 2e-5);
  EXPECT_NEAR(FastAzimuth(0.0F, -1.0F), kPi, 2e-5);
  EXPECT_NEAR(FastAzimuth(-1.0F, 0.0F), 1.5 * kPi, 2e-5);
  EXPECT_NEAR(FastAzimuth(-1.0F, -1.0F), 1.25 * kPi, 2e-5);
  EXPECT_GE(FastAzimuth(0.0F, 0.0F), 0.0F);
}

/// The bin of (x, y) computed directly from the definition of the zone model.
std::uint32_t DirectBin(const RegionGroundParams& p, double x, double y, bool& near_edge) {
  const double r = std::hypot(x, y);
  near_edge = false;
  if (r < p.min_range_m || r >= p.max_range_m) return ConcentricZoneGrid::kNoBin;
  const double starts[5] = {p.min_range_m, p.zone_start_m[0], p.zone_start_m[1], p.zone_start_m[2],
                            p.max_range_m};
  std::uint32_t first = 0;
  for (int z = 0; z < 4; ++z) {
    if (r < starts[z + 1]) {
      const double width = (starts[z + 1] - starts[z]) / p.zone_rings[z];
      const double ring_f = (r - starts[z]) / width;
      const double sector_f = Azimuth(y, x) / (2.0 * kPi) * p.zone_sectors[z];
      const auto ring = std::min(static_cast<std::uint32_t>(ring_f), p.zone_rings[z] - 1);
      const auto sector = std::min(static_cast<std::uint32_t>(sector_f), p.zone_sectors[z] - 1);
      near_edge = std::fabs(ring_f - std::round(ring_f)) * width < 1e-3 ||
                  std::fabs(sector_f - std::round(sector_f)) < 1e-3 ||
                  std::fabs(r - starts[z]) < 1e-3;
      return first + ring * p.zone_sectors[z] + sector;
    }
    first += p.zone_rings[z] * p.zone_sectors[z];
  }
  return ConcentricZoneGrid::kNoBin;
}

TEST(ConcentricZoneGrid, BinsMatchTheDirectDefinition) {
  for (const char* sensor : {"HDL-64E", "VLP-16", "VLP-32"}) {
    const auto params = RegionGroundParams::ForSensor(sensor);
    const ConcentricZoneGrid grid(params);
    std::uint32_t expected_bins = 0;
    for (int z = 0; z < 4; ++z) expected_bins += params.zone_rings[z] * params.zone_sectors[z];
    ASSERT_EQ(grid.BinCount(), expected_bins);
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> coord(-90.0F, 90.0F);
    int checked = 0;
    for (int i = 0; i < 100000; ++i) {
      const float x = coord(rng);
      const float y = coord(rng);
      bool near_edge = false;
      const std::uint32_t direct = DirectBin(params, x, y, near_edge);
      if (near_edge) continue;
      ASSERT_EQ(grid.BinOf(x, y), direct) << sensor << " at " << x << ", " << y;
      if (direct != ConcentricZoneGrid::kNoBin) {
        const ZoneBin& bin = grid.Bin(direct);
        const double r = std::hypot(x, y);
        EXPECT_GE(r, bin.range_begin_m - 1e-4);
        EXPECT_LT(r, bin.range_end_m + 1e-4);
        EXPECT_EQ(grid.BinAt(bin.global_ring, static_cast<float>(Azimuth(y, x))), direct);
      }
      ++checked;
    }
    EXPECT_GT(checked, 99000);
  }
}

TEST(ConcentricZoneGrid, OutsideTheGridAndNaNHaveNoBin) {
  const ConcentricZoneGrid grid(RegionGroundParams{});
  EXPECT_EQ(grid.BinOf(1.0F, 1.0F), ConcentricZoneGrid::kNoBin);   // inside min_range_m
  EXPECT_EQ(grid.BinOf(80.0F, 0.0F), ConcentricZoneGrid::kNoBin);  // at max_range_m
  EXPECT_EQ(grid.BinOf(std::nanf(""), 5.0F), ConcentricZoneGrid::kNoBin);
  EXPECT_EQ(grid.BinOf(INFINITY, 0.0F), ConcentricZoneGrid::kNoBin);
  EXPECT_EQ(grid.BinOf(2.7F, 0.0F), 0U);  // the first bin starts at min_range_m
  EXPECT_EQ(grid.RingCount(), 14U);
}

TEST(BinnedPoints, IsAStableCountingSortOfTheSubset) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coord(-85.0F, 85.0F);
  PointCloud cloud;
  for (int i = 0; i < 20000; ++i) cloud.points.emplace_back(coord(rng), coord(rng), coord(rng));
  cloud.points[5].z() = std::nanf("");
  Indices subset;
  for (std::uint32_t i = 0; i < cloud.size(); i += 2) subset.push_back(i);
  const ConcentricZoneGrid grid(RegionGroundParams{});
  BinnedPoints binned;
  // Filled twice, a larger subset first: the second fill must not keep anything of the first.
  binned.Fill(grid, cloud, AllIndices(cloud.size()));
  binned.Fill(grid, cloud, subset);
  // Brute force: (bin, position) pairs sorted stably by bin.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> expected;
  for (std::uint32_t k = 0; k < subset.size(); ++k) {
    const Point3f& p = cloud.points[subset[k]];
    const std::uint32_t bin = std::isfinite(p.z()) ? grid.BinOf(p.x(), p.y()) : grid.kNoBin;
    if (bin != grid.kNoBin) expected.emplace_back(bin, k);
  }
  std::stable_sort(expected.begin(), expected.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  ASSERT_EQ(binned.position.size(), expected.size());
  ASSERT_EQ(binned.begin.size(), grid.BinCount() + 1U);
  EXPECT_EQ(binned.begin.front(), 0U);
  EXPECT_EQ(binned.begin.back(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(binned.position[i], expected[i].second);
    const std::uint32_t bin = expected[i].first;
    ASSERT_GE(i, binned.begin[bin]);
    ASSERT_LT(i, binned.begin[bin + 1]);
    const Point3f& p = cloud.points[subset[expected[i].second]];
    ASSERT_EQ(binned.x[i], p.x());
    ASSERT_EQ(binned.z[i], p.z());
  }
}

/// LowestMedian's definition by sorting: the (min(kept, lowest) / 2)-th smallest kept value.
float SortedLowestMedian(std::vector<float> kept, std::uint32_t lowest) {
  if (kept.empty()) return std::nanf("");
  std::sort(kept.begin(), kept.end());
  return kept[std::min<std::size_t>(kept.size(), lowest) / 2];
}

TEST(LowestMedian, EqualsTheSortedOrderStatisticWithTies) {
  // Sizes below and above the 16 lanes of the bounding pass, up to a few thousand values; ties,
  // values sorted either way (every low value in one lane, or in the last ones), NaNs and values
  // rejected by index, order statistics below and above 16.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> coarse(-6, 6);  // many ties
  std::uniform_real_distribution<float> fine(-2.0F, 2.0F);
  std::vector<float> spill;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = static_cast<std::size_t>(trial % 97) + (trial % 7 == 0 ? 2000 : 0);
    std::vector<float> values(n);
    for (auto& v : values) {
      v = trial % 2 == 0 ? static_cast<float>(coarse(rng)) * 0.25F : fine(rng);
    }
    if (trial % 5 == 0) std::sort(values.begin(), values.end(), std::greater<>());
    if (trial % 5 == 1) std::sort(values.begin(), values.end());
    if (trial % 4 == 0) {
      for (std::size_t i = 0; i < n; i += 11) values[i] = std::nanf("");
    }
    const float floor = trial % 3 == 0 ? -1.0F : -1e30F;
    const std::size_t skip = trial % 8 == 3 ? 3 : 0;  // every third value rejected by index
    const std::uint32_t lowest = std::array<std::uint32_t, 7>{1, 2, 10, 20, 31, 63, 64}[trial % 7];
    const auto accept = [&](std::size_t i, float v) {
      return v >= floor && (skip == 0 || i % skip != 0);
    };
    std::vector<float> kept;
    for (std::size_t i = 0; i < n; ++i) {
      if (accept(i, values[i])) kept.push_back(values[i]);
    }
    const float got = LowestMedian(
        n, [&](std::size_t i) { return values[i]; }, accept, lowest, spill);
    const float want = SortedLowestMedian(kept, lowest);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << trial;
    } else {
      EXPECT_EQ(got, want) << trial << " n " << n << " lowest " << lowest;
    }
  }
}

struct PlanePoints {
  std::vector<float> x, y, z;
  void Add(float px, float py, float pz) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
  }
};

/// Points on z = -1.7 + 0.05 x - 0.02 y over a 4 x 3 m patch far from the sensor, 1 cm noise.
PlanePoints TiltedPatch(int count) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  std::normal_distribution<float> noise(0.0F, 0.01F);
  PlanePoints pts;
  for (int i = 0; i < count; ++i) {
    const float x = 60.0F + 4.0F * u(rng);
    const float y = -20.0F + 3.0F * u(rng);
    pts.Add(x, y, -1.7F + 0.05F * x - 0.02F * y + noise(rng));
  }
  return pts;
}

TEST(FitBinPlane, RecoversAKnownPlaneFarFromTheSensor) {
  const PlanePoints pts = TiltedPatch(2000);
  FitScratch scratch;
  const BinPlane plane =
      FitBinPlane(pts.x.data(), pts.y.data(), pts.z.data(), pts.x.size(), {}, scratch);
  ASSERT_TRUE(plane.valid);
  const Eigen::Vector3f truth = Eigen::Vector3f(-0.05F, 0.02F, 1.0F).normalized();
  EXPECT_GT(plane.normal.dot(truth), std::cos(0.5 * kPi / 180.0));
  EXPECT_NEAR(plane.eigenvalues.x(), 1e-4, 3e-5);  // (1 cm)^2
  // Heights above the fitted plane of points on the true plane are ~0.
  EXPECT_NEAR(plane.Distance(61.0F, -19.0F, -1.7F + 0.05F * 61.0F + 0.02F * 19.0F), 0.0, 0.005);
}

// Points that no fit selects (5 m above the patch) add exact zeros to the plane's sums: inserted
// in runs of 8 and 16 at multiples of 8 (so that every patch point keeps its place in the
// 8-lane sums), they leave the plane bit for bit the same, whether their blocks are skipped or
// summed, and a skipped block that held a selected point would show.
TEST(FitBinPlane, UnselectedBlocksLeaveThePlaneBitForBitTheSame) {
  const PlanePoints patch = TiltedPatch(2000);
  PlanePoints padded;
  for (std::size_t i = 0; i < patch.x.size(); ++i) {
    if (i > 0 && i % 8 == 0 && i % 24 != 8) {  // (point 0 stays first: the moments' origin)
      const int run = i % 48 == 0 ? 16 : 8;
      for (int k = 0; k < run; ++k) padded.Add(patch.x[i], patch.y[i], patch.z[i] + 5.0F);
    }
    padded.Add(patch.x[i], patch.y[i], patch.z[i]);
  }
  ASSERT_GT(padded.x.size(), patch.x.size() * 3 / 2);
  FitScratch scratch;
  const BinPlane a =
      FitBinPlane(patch.x.data(), patch.y.data(), patch.z.data(), patch.x.size(), {}, scratch);
  const BinPlane b =
      FitBinPlane(padded.x.data(), padded.y.data(), padded.z.data(), padded.x.size(), {}, scratch);
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.eigenvalues, b.eigenvalues);
  EXPECT_EQ(a.fitted_points, b.fitted_points);
}

TEST(FitBinPlane, ReflectionsFarBelowDoNotTiltIt) {
  PlanePoints pts = TiltedPatch(2000);
  // A few points 2.5 m under the ground (mirror images from a wet road).
  for (int i = 0; i < 8; ++i) pts.Add(61.0F + 0.3F * i, -19.0F, -1.7F + 0.05F * 61.0F - 2.5F);
  FitScratch scratch;
  BinFitSettings settings;
  settings.seed_floor_z_m = -1e30F;  // no floor: the median seed height must cope alone
  const BinPlane plane =
      FitBinPlane(pts.x.data(), pts.y.data(), pts.z.data(), pts.x.size(), settings, scratch);
  ASSERT_TRUE(plane.valid);
  const Eigen::Vector3f truth = Eigen::Vector3f(-0.05F, 0.02F, 1.0F).normalized();
  EXPECT_GT(plane.normal.dot(truth), std::cos(1.0 * kPi / 180.0));
}

TEST(FitBinPlane, OneRingOnLevelGroundGivesTheLevelPlane) {
  // One laser ring: an arc at z = -1.73, 10 m out, 20 degrees wide; its roll is undetermined.
  PlanePoints pts;
  for (int i = 0; i < 200; ++i) {
    const float a = 0.35F * static_cast<float>(i) / 200.0F;
    pts.Add(10.0F * std::cos(a), 10.0F * std::sin(a), -1.73F + 0.002F * ((i % 3) - 1.0F));
  }
  FitScratch scratch;
  const BinPlane plane =
      FitBinPlane(pts.x.data(), pts.y.data(), pts.z.data(), pts.x.size(), {}, scratch);
  ASSERT_TRUE(plane.valid);
  EXPECT_GT(plane.normal.z(), std::cos(1.0 * kPi / 180.0));
}

TEST(FitBinPlane, TooFewPointsGiveNoPlane) {
  PlanePoints pts;
  pts.Add(5.0F, 0.0F, -1.7F);
  pts.Add(5.1F, 0.0F, -1.7F);
  FitScratch scratch;
  EXPECT_FALSE(FitBinPlane(pts.x.data(), pts.y.data(), pts.z.data(), 2, {}, scratch).valid);
  EXPECT_FALSE(FitBinPlane(pts.x.data(), pts.y.data(), pts.z.data(), 0, {}, scratch).valid);
}

TEST(FitUpperPlane, FindsTheSidewalkAboveTheRoad) {
  // Road z = -1.73 for y < 2, sidewalk 15 cm higher beyond; a wall (vertical) behind it.
  PlanePoints pts;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  for (int i = 0; i < 3000; ++i) {
    const float x = 10.0F + 4.0F * u(rng);
    const float y = 4.0F * u(rng);
    pts.Add(x, y, y < 2.0F ? -1.73F : -1.58F);
  }
  for (int i = 0; i < 500; ++i) pts.Add(10.0F + 4.0F * u(rng), 4.0F, -1.58F + 2.0F * u(rng));
  FitScratch scratch;
  const BinPlane road =
      FitBinPlane(pts.x.data(), pts.y.data(), pts.z.data(), pts.x.size(), {}, scratch);
  ASSERT_TRUE(road.valid);
  EXPECT_NEAR(road.mean.z(), -1.73F, 0.01F);
  const BinPlane walk = FitUpperPlane(pts.x.data(), pts.y.data(), pts.z.data(), pts.x.size(), road,
                                      0.2F, {}, scratch);
  ASSERT_TRUE(walk.valid);
  EXPECT_NEAR(walk.mean.z(), -1.58F, 0.01F);
  EXPECT_GT(walk.normal.z(), 0.999F);
}

}  // namespace
}  // namespace lidarclust::detail
