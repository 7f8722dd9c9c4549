#include "lidarclust/core/cluster_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>

#include "geometry_test_data.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/voxel_grid.hpp"

namespace lidarclust {
namespace {

TEST(RelabelStable, OrdersByCountThenCentroid) {
  PointCloud cloud;
  Labels labels;
  auto add = [&](std::int32_t label, float x, float y, float z) {
    cloud.points.emplace_back(x, y, z);
    labels.push_back(label);
  };
  for (int i = 0; i < 3; ++i) add(5, 10, 0, 0);  // 3 points
  for (int i = 0; i < 5; ++i) add(2, 0, 1, 0);   // 5 points, x = 0
  for (int i = 0; i < 5; ++i) add(9, -3, 0, 0);  // 5 points, x = -3
  add(0, 7, 7, 7);                               // 1 point
  for (int i = 0; i < 5; ++i) add(7, 0, 0, 0);   // 5 points, x = 0, y = 0 < 1
  add(kGround, 1, 1, 1);
  add(kUnassigned, 2, 2, 2);
  const Labels out = RelabelStable(cloud, labels);
  const std::map<std::int32_t, std::int32_t> expected = {
      {9, 0}, {7, 1}, {2, 2}, {5, 3}, {0, 4}, {kGround, kGround}, {kUnassigned, kUnassigned}};
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(out[i], expected.at(labels[i])) << "point " << i;
  }
}

TEST(RelabelStable, DoesNotDependOnTheInputNumbering) {
  const PointCloud cloud = testing::RandomCloud(2000, 20.0F, 3);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> pick(-2, 40);
  Labels labels(cloud.size());
  for (auto& l : labels) l = pick(rng);
  std::vector<std::int32_t> permutation(41);
  for (int i = 0; i < 41; ++i) permutation[i] = 1000 - 7 * i;  // other ids, other order
  Labels renamed = labels;
  for (auto& l : renamed) {
    if (l >= 0) l = permutation[static_cast<std::size_t>(l)];
  }
  const Labels a = RelabelStable(cloud, labels);
  EXPECT_EQ(RelabelStable(cloud, renamed), a);
  EXPECT_EQ(*std::max_element(a.begin(), a.end()), 40);
  // Ids are dense and sizes decrease with id.
  std::vector<std::size_t> count(41, 0);
  for (const auto l : a) {
    if (l >= 0) ++count[static_cast<std::size_t>(l)];
  }
  for (std::size_t id = 1; id < count.size(); ++id) EXPECT_GE(count[id - 1], count[id]);
  EXPECT_EQ(RelabelStable(cloud, a), a);  // idempotent
}

TEST(RelabelStable, EmptyAndBadInputs) {
  PointCloud cloud;
  EXPECT_TRUE(RelabelStable(cloud, {}).empty());
  cloud.points = {{0, 0, 0}, {1, 1, 1}};
  EXPECT_EQ(RelabelStable(cloud, {kGround, kUnassigned}), (Labels{kGround, kUnassigned}));
  EXPECT_EQ(RelabelStable(cloud, {1, 1}), (Labels{0, 0}));
  EXPECT_THROW((void)RelabelStable(cloud, {0}), std::invalid_argument);
  EXPECT_THROW((void)RelabelStable(cloud, {0, 5}), std::invalid_argument);
  // A non-finite point in a cluster, also +inf and -inf in one (their sum is NaN, not inf).
  constexpr float kInf = std::numeric_limits<float>::infinity();
  cloud.points[1].y() = kInf;
  EXPECT_THROW((void)RelabelStable(cloud, {1, 1}), std::invalid_argument);
  EXPECT_EQ(RelabelStable(cloud, {1, kUnassigned}), (Labels{0, kUnassigned}));
  cloud.points[0].y() = -kInf;
  EXPECT_THROW((void)RelabelStable(cloud, {1, 1}), std::invalid_argument);
  EXPECT_THROW((void)SummarizeClusters(cloud, {0, 0}), std::invalid_argument);
}

// Clusters of a real scan: the points of each occupied 3 m voxel, numbered stably.
Labels VoxelClusters(const PointCloud& cloud) {
  const Indices all = AllIndices(cloud.size());
  const VoxelGrid grid = VoxelDownsample(cloud, all, VoxelGridParams{3.0F});
  Labels ids(grid.centroids.size());
  for (std::size_t v = 0; v < ids.size(); ++v) ids[v] = static_cast<std::int32_t>(v);
  Labels labels = LabelsFromVoxels(grid, ids, all, cloud.size());
  for (std::size_t i = 0; i < labels.size(); i += 5) labels[i] = kUnassigned;
  return RelabelStable(cloud, labels);
}

TEST(SummarizeClusters, MatchesBruteForceOnARealScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Labels labels = VoxelClusters(cloud);
  const std::vector<ClusterInfo> infos = SummarizeClusters(cloud, labels);
  std::map<std::int32_t, std::vector<Point3f>> clusters;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) clusters[labels[i]].push_back(cloud.points[i]);
  }
  ASSERT_EQ(infos.size(), clusters.size());
  ASSERT_GT(infos.size(), 100U);
  for (const auto& [id, points] : clusters) {
    const ClusterInfo& info = infos[static_cast<std::size_t>(id)];
    ASSERT_EQ(info.id, id);
    ASSERT_EQ(info.num_points, points.size());
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Point3f lo = points[0];
    Point3f hi = points[0];
    for (const Point3f& p : points) {
      sum += p.cast<double>();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d centroid = sum / static_cast<double>(points.size());
    // Summed in double in point order: the same floats, not only close ones.
    ASSERT_EQ(info.centroid_m, centroid.cast<float>());
    ASSERT_NEAR(info.distance_m, centroid.norm(), 1e-5 * (1 + centroid.norm()));
    ASSERT_EQ(info.aabb.min_m, lo);
    ASSERT_EQ(info.aabb.max_m, hi);
    ASSERT_NEAR(info.obb.center_m.z(), 0.5F * (lo.z() + hi.z()), 1e-4F);
    ASSERT_NEAR(info.obb.size_m.z(), hi.z() - lo.z(), 1e-4F);
    // The minimum-area footprint is never larger than the axis-aligned one.
    ASSERT_LE(info.obb.size_m.x() * info.obb.size_m.y(),
              (hi.x() - lo.x()) * (hi.y() - lo.y()) * (1 + 1e-5F) + 1e-6F);
  }
}

TEST(SummarizeClusters, SameResultForAnyThreadCount) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  const Labels labels = VoxelClusters(cloud);
  auto with_threads = [&](int threads) {
    const parallel::ThreadLimit limit(threads);
    return SummarizeClusters(cloud, labels);
  };
  const std::vector<ClusterInfo> one = with_threads(1);
  const std::vector<ClusterInfo> two = with_threads(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].centroid_m, two[k].centroid_m);
    EXPECT_EQ(one[k].obb.center_m, two[k].obb.center_m);
    EXPECT_EQ(one[k].obb.size_m, two[k].obb.size_m);
    EXPECT_EQ(one[k].obb.yaw_rad, two[k].obb.yaw_rad);
  }
}

TEST(SummarizeClusters, KnownBoxAndEdgeCases) {
  PointCloud cloud;
  cloud.points = {{3, 4, 0}, {5, 4, 0}, {5, 5, 2}, {3, 5, 2}, {0, 0, -2}};
  const Labels labels = {0, 0, 0, 0, kGround};
  const std::vector<ClusterInfo> infos = SummarizeClusters(cloud, labels);
  ASSERT_EQ(infos.size(), 1U);
  EXPECT_EQ(infos[0].num_points, 4U);
  EXPECT_EQ(infos[0].centroid_m, Point3f(4.0F, 4.5F, 1.0F));
  EXPECT_NEAR(infos[0].distance_m, std::sqrt(16.0F + 20.25F + 1.0F), 1e-5F);
  EXPECT_EQ(infos[0].aabb.min_m, Point3f(3, 4, 0));
  EXPECT_EQ(infos[0].aabb.max_m, Point3f(5, 5, 2));
  EXPECT_NEAR(infos[0].obb.size_m.x(), 2.0F, 1e-5F);
  EXPECT_NEAR(infos[0].obb.size_m.y(), 1.0F, 1e-5F);
  EXPECT_NEAR(std::abs(infos[0].obb.yaw_rad), 0.0F, 1e-6F);
  EXPECT_TRUE(SummarizeClusters(PointCloud{}, {}).empty());
  EXPECT_TRUE(SummarizeClusters(cloud, Labels(5, kUnassigned)).empty());
  // A gap in the ids is an error, and so is a label out of range.
  EXPECT_THROW((void)SummarizeClusters(cloud, {0, 0, 2, 2, kGround}), std::invalid_argument);
  EXPECT_THROW((void)SummarizeClusters(cloud, {0, 0, 0, 0}), std::invalid_argument);
  cloud.points[0].x() = std::numeric_limits<float>::infinity();
  EXPECT_THROW((void)SummarizeClusters(cloud, labels), std::invalid_argument);
  // Equal bounds keep the first point's value, as std::min and std::max do: a -0 stays -0.
  PointCloud zeros;
  zeros.points = {{-0.0F, 0.0F, 1.0F}, {0.0F, -0.0F, 1.0F}};
  const std::vector<ClusterInfo> signed_zeros = SummarizeClusters(zeros, {0, 0});
  ASSERT_EQ(signed_zeros.size(), 1U);
  EXPECT_TRUE(std::signbit(signed_zeros[0].aabb.min_m.x()));
  EXPECT_TRUE(std::signbit(signed_zeros[0].aabb.max_m.x()));
  EXPECT_FALSE(std::signbit(signed_zeros[0].aabb.min_m.y()));
  EXPECT_FALSE(std::signbit(signed_zeros[0].aabb.max_m.y()));
}

void ExpectSameInfo(const ClusterInfo& a, const ClusterInfo& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.num_points, b.num_points);
  EXPECT_EQ(a.centroid_m, b.centroid_m);
  EXPECT_EQ(a.aabb.min_m, b.aabb.min_m);
  EXPECT_EQ(a.aabb.max_m, b.aabb.max_m);
  EXPECT_EQ(a.obb.center_m, b.obb.center_m);
  EXPECT_EQ(a.obb.size_m, b.obb.size_m);
  EXPECT_EQ(a.obb.yaw_rad, b.obb.yaw_rad);
  EXPECT_EQ(a.distance_m, b.distance_m);
}

TEST(RelabelAndSummarize, SameAsTheTwoCallsOnARealScan) {
  const PointCloud cloud = testing::LoadKittiObjectFrame("000008");
  // Unstable ids with gaps: the 3 m voxels' own numbering, every seventh voxel left out.
  const Indices all = AllIndices(cloud.size());
  const VoxelGrid grid = VoxelDownsample(cloud, all, VoxelGridParams{3.0F});
  Labels ids(grid.centroids.size());
  for (std::size_t v = 0; v < ids.size(); ++v) {
    ids[v] = v % 7 == 3 ? kGround : static_cast<std::int32_t>(3 * v);
  }
  const Labels labels = LabelsFromVoxels(grid, ids, all, cloud.size());
  const Labels stable = RelabelStable(cloud, labels);
  const std::vector<ClusterInfo> expected = SummarizeClusters(cloud, stable);
  for (const int threads : {1, 2}) {
    const parallel::ThreadLimit limit(threads);
    const StableClusters both = RelabelAndSummarize(cloud, labels);
    ASSERT_EQ(both.labels, stable);
    ASSERT_EQ(both.clusters.size(), expected.size());
    ASSERT_GT(expected.size(), 100U);
    for (std::size_t k = 0; k < expected.size(); ++k) ExpectSameInfo(both.clusters[k], expected[k]);
  }
}

TEST(RelabelAndSummarize, EmptyAndBadInputs) {
  PointCloud cloud;
  const StableClusters none = RelabelAndSummarize(cloud, {});
  EXPECT_TRUE(none.labels.empty());
  EXPECT_TRUE(none.clusters.empty());
  cloud.points = {{0, 0, 0}, {1, 1, 1}, {2, 0, 0}};
  const StableClusters one = RelabelAndSummarize(cloud, {2, kGround, 2});
  EXPECT_EQ(one.labels, (Labels{0, kGround, 0}));
  ASSERT_EQ(one.clusters.size(), 1U);
  EXPECT_EQ(one.clusters[0].num_points, 2U);
  EXPECT_EQ(one.clusters[0].centroid_m, Point3f(1, 0, 0));
  EXPECT_THROW((void)RelabelAndSummarize(cloud, {0}), std::invalid_argument);
  EXPECT_THROW((void)RelabelAndSummarize(cloud, {0, 5, 0}), std::invalid_argument);
  cloud.points[0].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)RelabelAndSummarize(cloud, {0, 0, 0}), std::invalid_argument);
  // An infinite coordinate too, named with its point; a non-finite point outside every cluster
  // is no error.
  cloud.points[0].x() = 0.0F;
  cloud.points[2].z() = -std::numeric_limits<float>::infinity();
  try {
    (void)RelabelAndSummarize(cloud, {0, 0, 0});
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 2 of cluster 0 has a non-finite coordinate"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(RelabelAndSummarize(cloud, {1, 1, kUnassigned}).labels, (Labels{0, 0, kUnassigned}));
}

}  // namespace
}  // namespace lidarclust
