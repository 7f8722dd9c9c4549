// Degenerate and extreme inputs through the whole pipeline, every clustering method: empty
// cloud, one point, all points identical, all on one line, coordinates of 1e7 m, voxel sizes of
// 1e-9 m and 1e9 m, more clusters than points. Each gives its known result or a clear
// std::invalid_argument naming the setting; none crashes or hangs.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/pipeline/config.hpp"
#include "lidarclust/pipeline/pipeline.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

/// Settings with no ground model and no filters, so that the clustering alone decides.
PipelineConfig Bare(ClusterMethod method) {
  PipelineConfig config = PresetConfig("default");
  config.ground = GroundMethod::kNone;
  config.cluster = method;
  config.outliers_enabled = false;
  config.density_enabled = false;
  config.indices_enabled = true;
  config.euclidean.tolerance_growth_per_m = 0.0F;
  config.euclidean.tolerance_m = 0.5F;
  config.dbscan.eps_m = 0.5F;
  config.kmeans.num_clusters = 1;
  return config;
}

std::size_t Clustered(const PipelineResult& r) {
  std::size_t n = 0;
  for (const auto label : r.labels) n += label >= 0 ? 1 : 0;
  return n;
}

PointCloud Repeated(const Point3f& p, std::size_t n) {
  PointCloud cloud;
  cloud.points.assign(n, p);
  return cloud;
}

TEST(EdgeInputs, EmptyCloudGivesNoClusterForEveryMethodButKMeans) {
  const PointCloud empty;
  for (const auto method :
       {ClusterMethod::kEuclidean, ClusterMethod::kDbscan, ClusterMethod::kRangeImage}) {
    const PipelineResult r = RunPipeline(empty, Bare(method));
    EXPECT_TRUE(r.labels.empty());
    EXPECT_TRUE(r.clusters.empty());
  }
  const PipelineResult r = RunPipeline(empty, PresetConfig("default"));
  EXPECT_TRUE(r.clusters.empty());
  // K-means of nothing: nothing to cluster is not an error, there are simply no points.
  const PipelineResult k = RunPipeline(empty, Bare(ClusterMethod::kKMeans));
  EXPECT_TRUE(k.clusters.empty());
}

TEST(EdgeInputs, OnePoint) {
  const PointCloud one = Repeated({10, 2, 0}, 1);
  // Too small for a Euclidean or DBSCAN cluster (at least 10 points).
  for (const auto method : {ClusterMethod::kEuclidean, ClusterMethod::kDbscan}) {
    const PipelineResult r = RunPipeline(one, Bare(method));
    ASSERT_EQ(r.labels.size(), 1U);
    EXPECT_EQ(r.labels[0], kUnassigned);
  }
  PipelineConfig kmeans = Bare(ClusterMethod::kKMeans);
  const PipelineResult r = RunPipeline(one, kmeans);
  ASSERT_EQ(r.clusters.size(), 1U);
  EXPECT_EQ(r.labels[0], 0);
  EXPECT_EQ(r.clusters[0].centroid_m, Point3f(10, 2, 0));
  kmeans.kmeans.num_clusters = 2;
  EXPECT_THROW((void)RunPipeline(one, kmeans), std::invalid_argument);
}

TEST(EdgeInputs, AllPointsIdenticalAreOneCluster) {
  const PointCloud same = Repeated({12.5F, -3.25F, 0.5F}, 1000);
  for (const auto method : {ClusterMethod::kEuclidean, ClusterMethod::kDbscan,
                            ClusterMethod::kKMeans, ClusterMethod::kRangeImage}) {
    SCOPED_TRACE(static_cast<int>(method));
    const PipelineResult r = RunPipeline(same, Bare(method));
    ASSERT_EQ(r.clusters.size(), 1U);
    EXPECT_EQ(r.clusters[0].num_points, 1000U);
    EXPECT_EQ(r.clusters[0].centroid_m, same.points[0]);
    EXPECT_EQ(r.clusters[0].aabb.min_m, same.points[0]);
    EXPECT_EQ(r.clusters[0].aabb.max_m, same.points[0]);
  }
  // K-means asked for 3 clusters of one distinct point: every point in one cluster.
  PipelineConfig kmeans = Bare(ClusterMethod::kKMeans);
  kmeans.kmeans.num_clusters = 3;
  const PipelineResult r = RunPipeline(same, kmeans);
  EXPECT_EQ(Clustered(r), 1000U);
  EXPECT_EQ(r.clusters.size(), 1U);
  // The ground models and the filters of both presets take it without a crash.
  for (const auto& preset : PresetNames()) {
    PipelineConfig config = PresetConfig(preset);
    config.kmeans.num_clusters = 3;
    const PipelineResult p = RunPipeline(same, config);
    EXPECT_EQ(p.labels.size(), 1000U);
  }
}

TEST(EdgeInputs, PointsOnOneLine) {
  PointCloud line;
  for (int i = 0; i < 1000; ++i) line.points.emplace_back(10.0F + 0.1F * i, 0.0F, 0.0F);
  for (const auto method : {ClusterMethod::kEuclidean, ClusterMethod::kDbscan}) {
    const PipelineResult r = RunPipeline(line, Bare(method));
    ASSERT_EQ(r.clusters.size(), 1U);
    EXPECT_EQ(r.clusters[0].num_points, 1000U);
    EXPECT_NEAR(r.clusters[0].aabb.max_m.x() - r.clusters[0].aabb.min_m.x(), 99.9, 1e-3);
  }
  // K-means, k = 4: four runs of consecutive points (a line's clusters are intervals).
  PipelineConfig kmeans = Bare(ClusterMethod::kKMeans);
  kmeans.kmeans.num_clusters = 4;
  const PipelineResult r = RunPipeline(line, kmeans);
  ASSERT_EQ(r.clusters.size(), 4U);
  std::size_t changes = 0;
  for (std::size_t i = 1; i < r.labels.size(); ++i) changes += r.labels[i] != r.labels[i - 1];
  EXPECT_EQ(changes, 3U);
  for (const auto& c : r.clusters) EXPECT_NEAR(c.num_points, 250.0, 60.0);
  for (const auto& preset : PresetNames()) {
    PipelineConfig config = PresetConfig(preset);
    config.kmeans.num_clusters = 4;
    const PipelineResult p = RunPipeline(line, config);
    EXPECT_EQ(p.labels.size(), 1000U);
  }
}

/// Two 10 x 10 grids of points 1 m apart (float32 resolves 1 m at 1e7 m), 100 m apart in x.
PointCloud FarAway() {
  PointCloud cloud;
  for (const float x0 : {1.0e7F, 1.0e7F + 100.0F}) {
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 10; ++j) {
        cloud.points.emplace_back(x0 + static_cast<float>(i), 1.0e7F + static_cast<float>(j), 0.0F);
      }
    }
  }
  return cloud;
}

TEST(EdgeInputs, CoordinatesOfTenMillionMetres) {
  const PointCloud far = FarAway();
  for (const auto method : {ClusterMethod::kEuclidean, ClusterMethod::kDbscan}) {
    SCOPED_TRACE(static_cast<int>(method));
    PipelineConfig config = Bare(method);
    config.euclidean.tolerance_m = 1.5F;
    config.dbscan.eps_m = 2.1F;  // 1 m grid: 13 points within 2.1 m, at least 10 needed
    const PipelineResult r = RunPipeline(far, config);
    ASSERT_EQ(r.clusters.size(), 2U);
    EXPECT_EQ(r.clusters[0].num_points, 100U);
    EXPECT_EQ(r.clusters[1].num_points, 100U);
    EXPECT_EQ(r.clusters[0].aabb.min_m, Point3f(1.0e7F, 1.0e7F, 0.0F));
  }
  PipelineConfig kmeans = Bare(ClusterMethod::kKMeans);
  kmeans.kmeans.num_clusters = 2;
  const PipelineResult r = RunPipeline(far, kmeans);
  ASSERT_EQ(r.clusters.size(), 2U);
  EXPECT_EQ(r.clusters[0].num_points, 100U);
  // A voxel grid of 0.1 m there: 2e8 voxels per axis, exact in the 64-bit keys.
  PipelineConfig voxel = Bare(ClusterMethod::kEuclidean);
  voxel.euclidean.tolerance_m = 1.5F;
  voxel.voxel_enabled = true;
  voxel.voxel.leaf_size_m = 0.1F;
  EXPECT_EQ(RunPipeline(far, voxel).clusters.size(), 2U);
  // Both presets: the default's tolerance grows with range (0.015 m per m: 200 km there), so
  // the two grids are one cluster; the study's plane takes every point of the flat grids as
  // ground, leaving K-means nothing to cluster.
  const PipelineResult d = RunPipeline(far, PresetConfig("default"));
  ASSERT_EQ(d.clusters.size(), 1U);
  EXPECT_EQ(d.clusters[0].num_points, 200U);
  const PipelineResult s = RunPipeline(far, PresetConfig("study"));
  EXPECT_EQ(s.ground_points, 200U);
  EXPECT_TRUE(s.clusters.empty());
}

TEST(EdgeInputs, VoxelSizesOfANanometreAndAMillionKilometres) {
  const PointCloud scan =
      io::ReadKittiBin(testing::SampleDir() / "kitti/velodyne/000008.bin").cloud;
  PipelineConfig config = PresetConfig("default");
  config.voxel_enabled = true;
  config.voxel.leaf_size_m = 1e-9F;
  try {
    (void)RunPipeline(scan, config);
    ADD_FAILURE() << "a 1e-9 m voxel grid over a scan cannot be keyed in 64 bits";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaf_size_m"), std::string::npos) << e.what();
  }
  // A 1e9 m leaf: one voxel per occupied octant of the sensor frame (floor(x / leaf) is 0 or
  // -1). With min_points 1 each voxel is a cluster, and its label goes to all of its points.
  config.voxel.leaf_size_m = 1e9F;
  config.ground = GroundMethod::kNone;
  config.euclidean.min_points = 1;
  const PipelineResult r = RunPipeline(scan, config);
  ASSERT_EQ(r.labels.size(), scan.size());
  // The 8 octant centroids are far more than 0.3 m apart: one cluster per occupied octant.
  std::set<int> octants;
  for (const auto& p : scan.points) {
    octants.insert((p.x() < 0) * 4 + (p.y() < 0) * 2 + (p.z() < 0));
  }
  EXPECT_EQ(r.clusters.size(), octants.size());
  EXPECT_EQ(Clustered(r), scan.size());
}

TEST(EdgeInputs, MoreClustersThanPointsNamesTheSetting) {
  PointCloud few;
  for (int i = 0; i < 50; ++i) few.points.emplace_back(static_cast<float>(i), 1.0F, 0.0F);
  PipelineConfig config = Bare(ClusterMethod::kKMeans);
  config.kmeans.num_clusters = 51;
  try {
    (void)RunPipeline(few, config);
    ADD_FAILURE() << "k = 51 > 50 points";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("num_clusters"), std::string::npos) << e.what();
  }
  // k = n: every point its own cluster; the validation indices are undefined, not an error.
  config.kmeans.num_clusters = 50;
  const PipelineResult r = RunPipeline(few, config);
  EXPECT_EQ(r.clusters.size(), 50U);
  EXPECT_FALSE(r.indices.has_value());
  EXPECT_NE(r.indices_note.find("undefined"), std::string::npos);
}

}  // namespace
}  // namespace lidarclust
