#include "lidarclust/core/roi.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_data.hpp"

namespace lidarclust {
namespace {

using ::testing::HasSubstr;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// The oracle: each criterion written out on its own, distances in double.
Indices BruteForceRoi(const PointCloud& cloud, const Indices& subset, const RoiParams& p) {
  Indices out;
  for (const auto i : subset) {
    const Point3f& q = cloud.points[i];
    if (!q.allFinite()) continue;
    bool keep = true;
    for (int a = 0; a < 3; ++a) keep = keep && q[a] >= p.box_min_m[a] && q[a] <= p.box_max_m[a];
    const double r =
        std::sqrt(static_cast<double>(q.x()) * q.x() + static_cast<double>(q.y()) * q.y() +
                  static_cast<double>(q.z()) * q.z());
    keep = keep && r >= p.min_range_m && r <= p.max_range_m;
    if (p.min_z_m) keep = keep && q.z() > *p.min_z_m;
    if (keep) out.push_back(i);
  }
  return out;
}

TEST(CropToRoi, DefaultsKeepEveryPointOfARealScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  ASSERT_GT(cloud.size(), 100000U);
  EXPECT_EQ(CropToRoi(cloud, AllIndices(cloud.size()), RoiParams{}), AllIndices(cloud.size()));
}

TEST(CropToRoi, MatchesBruteForceOnARealScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Indices subset = testing::EveryNth(cloud.size(), 3, 1);
  RoiParams params;
  params.box_min_m = {-40.0F, -20.0F, -3.0F};
  params.box_max_m = {60.0F, 25.0F, 1.0F};
  params.min_range_m = 3.0F;
  params.max_range_m = 50.0F;
  params.min_z_m = -1.2F;
  const Indices kept = CropToRoi(cloud, subset, params);
  EXPECT_EQ(kept, BruteForceRoi(cloud, subset, params));
  // The crop is not trivial: it keeps some of the points and drops some.
  EXPECT_GT(kept.size(), subset.size() / 10);
  EXPECT_LT(kept.size(), subset.size() * 9 / 10);

  RoiParams range_only;
  range_only.min_range_m = 5.0F;
  range_only.max_range_m = 20.0F;
  EXPECT_EQ(CropToRoi(cloud, subset, range_only), BruteForceRoi(cloud, subset, range_only));
}

TEST(CropToRoi, BoxAndRangeAreInclusiveHeightIsStrict) {
  PointCloud cloud;
  cloud.points = {{1, 0, 0}, {2, 0, 0}, {0, 0, -1.2F}, {0, 3, 0}, {0.5F, 0, 0}};
  RoiParams params;
  params.box_max_m = {2.0F, kInf, kInf};  // x = 2 is on the box: kept
  params.min_range_m = 0.5F;              // |(0.5, 0, 0)| = 0.5: kept
  params.max_range_m = 3.0F;              // |(0, 3, 0)| = 3: kept
  params.min_z_m = -1.2F;                 // z = -1.2 is not above -1.2: dropped
  EXPECT_EQ(CropToRoi(cloud, AllIndices(cloud.size()), params), (Indices{0, 1, 3, 4}));
  params.max_range_m = 2.999F;
  EXPECT_EQ(CropToRoi(cloud, AllIndices(cloud.size()), params), (Indices{0, 1, 4}));
}

// The whole-cloud form against the brute force over every point, for the default region with a
// height crop (the one pass) and a bounded one; non-finite points too.
TEST(CropToRoi, WholeCloudMatchesBruteForce) {
  PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  cloud.points[5].x() = kNan;
  cloud.points[700].z() = -kInf;
  const Indices all = AllIndices(cloud.size());
  RoiParams height;
  height.min_z_m = -1.2F;
  RoiParams bounded;
  bounded.box_min_m = {-40.0F, -20.0F, -3.0F};
  bounded.box_max_m = {60.0F, 25.0F, 1.0F};
  bounded.max_range_m = 50.0F;
  for (const RoiParams& params : {RoiParams{}, height, bounded}) {
    const Indices kept = CropToRoi(cloud, params);
    EXPECT_EQ(kept, BruteForceRoi(cloud, all, params));
    EXPECT_EQ(kept, CropToRoi(cloud, all, params));
    EXPECT_LT(kept.size(), cloud.size());
  }
  EXPECT_TRUE(CropToRoi(PointCloud{}, RoiParams{}).empty());
  RoiParams bad;
  bad.max_range_m = -1.0F;
  EXPECT_THROW((void)CropToRoi(cloud, bad), std::invalid_argument);
}

TEST(CropToRoi, NonFinitePointsAreNeverKept) {
  PointCloud cloud;
  cloud.points = {{kNan, 0, 0}, {0, kInf, 0}, {0, 0, -kInf}, {1, 1, 1}};
  EXPECT_EQ(CropToRoi(cloud, AllIndices(4), RoiParams{}), (Indices{3}));
}

TEST(CropToRoi, EmptyAndSinglePoint) {
  PointCloud cloud;
  EXPECT_TRUE(CropToRoi(cloud, {}, RoiParams{}).empty());
  cloud.points = {{1, 2, 3}};
  EXPECT_EQ(CropToRoi(cloud, {0}, RoiParams{}), (Indices{0}));
  RoiParams far;
  far.min_range_m = 10.0F;
  EXPECT_TRUE(CropToRoi(cloud, {0}, far).empty());
}

TEST(CropToRoi, HugeCoordinatesDoNotOverflowTheRange) {
  PointCloud cloud;
  cloud.points = {{3e38F, 3e38F, 3e38F}, {1e20F, 0, 0}};
  RoiParams params;
  params.max_range_m = 2e20F;  // its square overflows float, not double
  EXPECT_EQ(CropToRoi(cloud, AllIndices(2), params), (Indices{1}));
  EXPECT_EQ(CropToRoi(cloud, AllIndices(2), RoiParams{}), (Indices{0, 1}));
}

TEST(CropToRoi, SubsetIndexOutOfRangeIsAnError) {
  PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  EXPECT_THROW((void)CropToRoi(cloud, {0, 1}, RoiParams{}), std::invalid_argument);
}

TEST(RoiParams, ValidateNamesTheField) {
  auto message = [](const RoiParams& p) -> std::string {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(RoiParams{}), "");
  RoiParams p;
  p.box_min_m.y() = 5.0F;
  p.box_max_m.y() = 4.0F;
  EXPECT_THAT(message(p), HasSubstr("box_min_m.y"));
  p = {};
  p.box_max_m.z() = kNan;
  EXPECT_THAT(message(p), HasSubstr("box_max_m.z"));
  p = {};
  p.min_range_m = -1.0F;
  EXPECT_THAT(message(p), HasSubstr("min_range_m"));
  p = {};
  p.min_range_m = 5.0F;
  p.max_range_m = 4.0F;
  EXPECT_THAT(message(p), HasSubstr("max_range_m"));
  p = {};
  p.min_z_m = kNan;
  EXPECT_THAT(message(p), HasSubstr("min_z_m"));
  // CropToRoi validates too.
  PointCloud cloud;
  EXPECT_THROW((void)CropToRoi(cloud, {}, p), std::invalid_argument);
}

}  // namespace
}  // namespace lidarclust
