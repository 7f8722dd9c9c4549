// The detection-seeded K-means on synthetic scenes whose answer is known: a wall behind a car
// (the background model), a pedestrian in front of a car (claimed modes, gates), a pole in
// front of a car (mode coverage), duplicate boxes, and degenerate inputs.
#include "lidarclust/fusion/seeded_kmeans.hpp"

#include <gtest/gtest.h>

#include "fusion_test_scene.hpp"

namespace lidarclust::fusion {
namespace {

using testing::AddBlock;
using testing::BlockBox;
using testing::ForwardCamera;

const Point3f kCarLo(10.0F, -2.0F, -1.5F), kCarHi(11.6F, 2.0F, 0.0F);

struct Scene {
  PointCloud cloud;
  std::vector<Detection> detections;
  Frustums frustums;

  void Detect(const Eigen::Vector4f& box, const char* cls) {
    detections.push_back({box, 0, cls, 1.0F});
  }
  void Project() {
    std::vector<Eigen::Vector4f> boxes;
    for (const auto& d : detections) boxes.push_back(d.box);
    frustums = ComputeFrustums(cloud, AllIndices(cloud.size()), ForwardCamera(), boxes, {});
  }
  /// The cloud indices labelled `k`.
  [[nodiscard]] Indices Cluster(const Labels& labels, std::int32_t k) const {
    Indices out;
    for (std::size_t j = 0; j < labels.size(); ++j) {
      if (labels[j] == k) out.push_back(frustums.points[j]);
    }
    return out;
  }
};

TEST(SeededKMeans, TheNoiseClusterKeepsAWallBehindACarOut) {
  Scene s;
  const Indices car = AddBlock(s.cloud, kCarLo, kCarHi, 0.2F);
  const Indices wall = AddBlock(s.cloud, {16.0F, -6.0F, -1.5F}, {16.2F, 6.0F, 3.0F}, 0.2F);
  s.Detect(BlockBox(kCarLo, kCarHi), "Car");
  s.Project();
  ASSERT_GT(s.frustums.points.size(), car.size() + 100);  // wall points in the frustum
  const SeededKMeansResult r = SeededKMeans(s.cloud, s.frustums, s.detections, {});
  ASSERT_TRUE(r.seeds[0].seeded);
  EXPECT_FLOAT_EQ(r.seeds[0].depth_min_m, 10.0F);
  EXPECT_FLOAT_EQ(r.seeds[0].scale_m, 4.5F);
  EXPECT_EQ(s.Cluster(r.labels, 0), car);
  EXPECT_GE(r.iterations, 1);
  // Without the background model (no noise cluster, no depth gate) K-means has nowhere else to
  // put the wall and absorbs it.
  SeededKMeansParams no_background;
  no_background.background_scales = 100.0F;
  no_background.gate_back_scales = 100.0F;
  no_background.space_outlier_mads = 0.0F;
  const SeededKMeansResult absorbed =
      SeededKMeans(s.cloud, s.frustums, s.detections, no_background);
  EXPECT_EQ(s.Cluster(absorbed.labels, 0).size(), s.frustums.points.size());
}

TEST(SeededKMeans, ANearerDetectionClaimsItsModeAndTheGatesSplitTheOverlap) {
  Scene s;
  const Indices car = AddBlock(s.cloud, kCarLo, kCarHi, 0.2F);
  const Point3f ped_lo(6.0F, -0.25F, -1.5F), ped_hi(6.4F, 0.25F, 0.0F);
  const Indices ped = AddBlock(s.cloud, ped_lo, ped_hi, 0.05F);
  s.Detect(BlockBox(kCarLo, kCarHi), "Car");  // listed first, yet farther: seeded second
  s.Detect(BlockBox(ped_lo, ped_hi), "Pedestrian");
  s.Project();
  const SeededKMeansResult r = SeededKMeans(s.cloud, s.frustums, s.detections, {});
  EXPECT_FLOAT_EQ(r.seeds[0].depth_min_m, 10.0F);  // the car skips the pedestrian's mode
  EXPECT_FLOAT_EQ(r.seeds[1].depth_min_m, 6.0F);
  EXPECT_EQ(s.Cluster(r.labels, 0), car);
  EXPECT_EQ(s.Cluster(r.labels, 1), ped);
  // Without the pedestrian's detection (so without its claim) the car takes the nearest dense
  // mode of its central region: the pedestrian.
  Scene alone = s;
  alone.detections.pop_back();
  alone.Project();
  EXPECT_FLOAT_EQ(SeedDetections(alone.cloud, alone.frustums, alone.detections, {})[0].depth_min_m,
                  6.0F);
}

TEST(SeededKMeans, ANarrowPoleInFrontIsNotTakenForTheObject) {
  Scene s;
  const Indices car = AddBlock(s.cloud, kCarLo, kCarHi, 0.2F);
  AddBlock(s.cloud, {8.0F, -0.1F, -1.5F}, {8.2F, 0.1F, 1.0F}, 0.05F);
  s.Detect(BlockBox(kCarLo, kCarHi), "Car");
  s.Project();
  const SeededKMeansResult r = SeededKMeans(s.cloud, s.frustums, s.detections, {});
  EXPECT_FLOAT_EQ(r.seeds[0].depth_min_m, 10.0F);
  EXPECT_EQ(s.Cluster(r.labels, 0), car);  // the depth gate leaves the pole out
  SeededKMeansParams any_coverage;
  any_coverage.min_mode_coverage = 0.0F;
  EXPECT_FLOAT_EQ(SeedDetections(s.cloud, s.frustums, s.detections, any_coverage)[0].depth_min_m,
                  8.0F);
}

TEST(SeededKMeans, ADuplicateBoxGetsNoCluster) {
  Scene s;
  const Indices car = AddBlock(s.cloud, kCarLo, kCarHi, 0.2F);
  s.Detect(BlockBox(kCarLo, kCarHi), "Car");
  s.Detect(BlockBox(kCarLo, kCarHi), "Car");
  s.Project();
  const SeededKMeansResult r = SeededKMeans(s.cloud, s.frustums, s.detections, {});
  EXPECT_TRUE(r.seeds[0].seeded);
  EXPECT_FALSE(r.seeds[1].seeded);  // same bottom edge: input order, the first takes the car
  EXPECT_EQ(s.Cluster(r.labels, 0), car);
  EXPECT_TRUE(s.Cluster(r.labels, 1).empty());
}

TEST(SeededKMeans, OutlierCutsInSpaceAndDepth) {
  Scene s;
  const Indices body = AddBlock(s.cloud, {10.0F, -0.5F, -1.0F}, {11.0F, 0.5F, 0.0F}, 0.1F);
  // A stray point inside the depth gate and the noise radius (4.5 m), 2.1 m below the centre.
  s.cloud.points.emplace_back(10.5F, 0.0F, -2.6F);
  s.Detect({80.0F, 40.0F, 120.0F, 80.0F}, "Car");
  s.Project();
  ASSERT_EQ(s.frustums.points.size(), body.size() + 1);
  SeededKMeansParams keep;
  keep.space_outlier_mads = 0.0F;
  EXPECT_EQ(s.Cluster(SeededKMeans(s.cloud, s.frustums, s.detections, keep).labels, 0).size(),
            body.size() + 1);
  // Body distances from the median point: median ~0.5 m, robust deviation ~0.2 m; the cut at
  // 0.5 + max(2 x 0.2, 0.45) m keeps the body (at most 0.87 m) and drops the stray.
  SeededKMeansParams cut;
  cut.space_outlier_mads = 2.0F;
  cut.space_outlier_floor_scales = 0.1F;
  EXPECT_EQ(s.Cluster(SeededKMeans(s.cloud, s.frustums, s.detections, cut).labels, 0), body);
  // Depth: median 10.5 m, median absolute deviation 0.3 m (x 1.4826 = 0.44 m); one deviation
  // cuts the slices at 10.0 and 11.0 m (2 of 11), and the stray's depth (10.5) stays.
  SeededKMeansParams depth;
  depth.space_outlier_mads = 0.0F;
  depth.depth_outlier_mads = 1.0F;
  depth.depth_outlier_floor_scales = 0.01F;
  EXPECT_EQ(s.Cluster(SeededKMeans(s.cloud, s.frustums, s.detections, depth).labels, 0).size(),
            body.size() / 11 * 9 + 1);
}

TEST(SeededKMeans, DegenerateInputs) {
  Scene s;
  s.Project();
  const SeededKMeansResult none = SeededKMeans(s.cloud, s.frustums, s.detections, {});
  EXPECT_TRUE(none.labels.empty());
  EXPECT_TRUE(none.seeds.empty());
  // A box over nothing, and a box over one point.
  s.cloud.points.emplace_back(10.0F, 0.0F, 0.0F);
  s.Detect({0.0F, 0.0F, 10.0F, 10.0F}, "Car");
  s.Detect({95.0F, 45.0F, 105.0F, 55.0F}, "unknown-class");
  s.Project();
  SeededKMeansResult r = SeededKMeans(s.cloud, s.frustums, s.detections, {});
  EXPECT_FALSE(r.seeds[0].seeded);
  EXPECT_FALSE(r.seeds[1].seeded);  // one point is below min_mode_points
  EXPECT_EQ(r.labels, (Labels{kUnassigned}));
  SeededKMeansParams one;
  one.min_mode_points = 1;
  r = SeededKMeans(s.cloud, s.frustums, s.detections, one);
  EXPECT_TRUE(r.seeds[1].seeded);
  EXPECT_FLOAT_EQ(r.seeds[1].scale_m, 2.0F);  // default_scale_m
  EXPECT_EQ(r.labels, (Labels{1}));
  EXPECT_EQ(r.centers_m[1], Eigen::Vector3f(10.0F, 0.0F, 0.0F));
  // Frustums of other detections.
  std::vector<Detection> three = s.detections;
  three.push_back(three.front());
  EXPECT_THROW((void)SeededKMeans(s.cloud, s.frustums, three, {}), std::invalid_argument);
}

TEST(SeededKMeans, ParamsAreValidatedByName) {
  const auto message = [](SeededKMeansParams p) -> std::string {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({}), "");
  SeededKMeansParams p;
  p.central_margin = 0.5F;
  EXPECT_NE(message(p).find("central_margin"), std::string::npos);
  p = {};
  p.mode_gap_m = NAN;
  EXPECT_NE(message(p).find("mode_gap_m"), std::string::npos);
  p = {};
  p.background_scales = 0.0F;
  EXPECT_NE(message(p).find("background_scales"), std::string::npos);
  p = {};
  p.max_iterations = 0;
  EXPECT_NE(message(p).find("max_iterations"), std::string::npos);
  p = {};
  p.class_scales.push_back({"Bad", -1.0F});
  EXPECT_NE(message(p).find("class_scales"), std::string::npos);
  p = {};
  EXPECT_FLOAT_EQ(p.ScaleOf("car"), 4.5F);  // COCO spelling of the KITTI type
  EXPECT_FLOAT_EQ(p.ScaleOf("PEDESTRIAN"), 0.9F);
  EXPECT_FLOAT_EQ(p.ScaleOf("giraffe"), p.default_scale_m);
}

}  // namespace
}  // namespace lidarclust::fusion
