#include "lidarclust/viz/study_renders.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>

#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/viz/png.hpp"
#include "test_paths.hpp"

namespace lidarclust::viz {
namespace {

/// Flat ground and three boxes standing on it (their surfaces every 0.1 m).
PointCloud Scene() {
  PointCloud cloud;
  for (float x = -20.0F; x < 20.0F; x += 0.25F) {
    for (float y = -20.0F; y < 20.0F; y += 0.25F) cloud.points.emplace_back(x, y, -1.73F);
  }
  const std::vector<std::pair<Point3f, Point3f>> boxes = {{{5, 2, -1.6F}, {9, 4, -0.2F}},
                                                          {{-8, -6, -1.6F}, {-7, -5, 0.2F}},
                                                          {{3, -12, -1.6F}, {6, -10, 0.5F}}};
  for (const auto& [lo, hi] : boxes) {
    for (float x = lo.x(); x <= hi.x() + 1e-4F; x += 0.1F) {
      for (float y = lo.y(); y <= hi.y() + 1e-4F; y += 0.1F) {
        cloud.points.emplace_back(x, y, hi.z());
        cloud.points.emplace_back(x, y, 0.5F * (lo.z() + hi.z()));
      }
    }
  }
  cloud.intensity.assign(cloud.size(), 0.5F);
  return cloud;
}

PipelineConfig Euclidean() {
  PipelineConfig config;
  config.cluster = ClusterMethod::kEuclidean;
  config.euclidean.tolerance_m = 1.2F;
  config.outliers_enabled = false;
  config.density_enabled = false;
  return config;
}

TEST(NearestClusters, OrdersByDistanceThenId) {
  std::vector<ClusterInfo> clusters(4);
  const float distances[] = {9.0F, 3.0F, 3.0F, 1.0F};
  for (int i = 0; i < 4; ++i) {
    clusters[static_cast<std::size_t>(i)].id = i;
    clusters[static_cast<std::size_t>(i)].distance_m = distances[i];
  }
  EXPECT_EQ(NearestClusters(clusters, 3), (std::vector<std::int32_t>{3, 1, 2}));
  EXPECT_EQ(NearestClusters(clusters, 10).size(), 4U);
  EXPECT_TRUE(NearestClusters({}, 3).empty());
}

TEST(StudyRenders, WritesTheWholeSequence) {
  const PointCloud cloud = Scene();
  const PipelineResult result = RunPipeline(cloud, Euclidean());
  ASSERT_EQ(result.clusters.size(), 3U);
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("lidarclust_study_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  StudyRenderSettings settings;
  settings.width_px = 480;
  settings.height_px = 270;
  settings.zoom_nearest = 3;
  settings.zoom.tile_width_px = 200;
  settings.zoom.tile_height_px = 120;
  settings.frame = "synthetic";
  const auto written = WriteStudyRenders(dir, cloud, result, settings);
  const std::vector<std::string> names = {
      "01_raw.png",       "02_filtered.png", "03_clusters.png",       "04_boxes.png",
      "05_distances.png", "06_zoom.png",     "points_vs_distance.png"};
  ASSERT_EQ(written.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(written[i], dir / names[i]);
    const cv::Mat image = cv::imread(written[i].string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << names[i];
    if (i < 5) {
      EXPECT_EQ(image.cols, 480);
      EXPECT_EQ(image.rows, 270);
    }
  }
  // Three tiles, two per row: two rows with a 2-pixel gap.
  const cv::Mat zoom = cv::imread((dir / "06_zoom.png").string());
  EXPECT_EQ(zoom.cols, 2 * 200 + 2);
  EXPECT_EQ(zoom.rows, 2 * 120 + 2);
  // The same input renders the same pixels.
  const auto again = RenderStudySequence(cloud, result, settings);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const cv::Mat stored = cv::imread(written[i].string(), cv::IMREAD_COLOR);
    EXPECT_EQ(cv::norm(again[i].image, stored, cv::NORM_INF), 0.0) << names[i];
  }
  std::filesystem::remove_all(dir);
}

TEST(StudyRenders, RejectsAResultOfAnotherCloudAndBadSettings) {
  const PointCloud cloud = Scene();
  PipelineResult result = RunPipeline(cloud, Euclidean());
  result.labels.pop_back();
  EXPECT_THROW((void)RenderStudySequence(cloud, result), std::invalid_argument);
  StudyRenderSettings bad;
  bad.fov_deg = 0.0F;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.zoom.columns = 0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

/// The golden picture: the sample frame's raw scan from the study's perspective camera and from
/// above, at a small size (renderer only: no pipeline result, so clustering changes cannot move
/// it). Regenerate with LIDARCLUST_UPDATE_GOLDEN=1 build/tests/test_viz
/// --gtest_filter='*Golden*' after a deliberate change to the renderer.
cv::Mat3b SampleRawPicture() {
  const PointCloud cloud =
      io::ReadKittiBin(lidarclust::testing::SampleDir() / "kitti/velodyne/000008.bin").cloud;
  const Labels none(cloud.size(), kUnassigned);
  SceneStyle style;
  style.color_by = ColorBy::kHeight;
  style.splat.depth_fade = 0.45F;
  style.text_scale = 0.35;
  style.title = "000008";
  StudyRenderSettings settings;
  settings.width_px = 320;
  settings.height_px = 180;
  const cv::Mat3b perspective = RenderScene(cloud, none, {}, StudyCamera(settings), style);
  settings.birds_eye = true;
  style.splat.depth_fade = 0.0F;
  style.splat.point_size_m = 0.15F;
  const cv::Mat3b above = RenderScene(cloud, none, {}, StudyCamera(settings), style);
  cv::Mat3b both;
  cv::vconcat(perspective, above, both);
  return both;
}

TEST(StudyRenders, SampleFrameMatchesTheGoldenPicture) {
  const cv::Mat3b picture = SampleRawPicture();
  const auto golden_path = lidarclust::testing::FixturesDir() / "viz/sample_000008_raw.png";
  if (const char* update = std::getenv("LIDARCLUST_UPDATE_GOLDEN"); update && *update == '1') {
    WritePng(golden_path, picture);
  }
  const cv::Mat golden = cv::imread(golden_path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(golden.empty()) << golden_path;
  ASSERT_EQ(golden.size(), picture.size());
  // Tolerance for other OpenCV builds (anti-aliased text and lines may differ slightly): mean
  // absolute difference under 1 level, and under 0.5 % of the pixels off by more than 48.
  cv::Mat diff;
  cv::absdiff(picture, golden, diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT((mean[0] + mean[1] + mean[2]) / 3.0, 1.0);
  cv::Mat channels_max;
  cv::Mat gray = diff.reshape(1, diff.rows * diff.cols);
  cv::reduce(gray, channels_max, 1, cv::REDUCE_MAX);
  const int off = cv::countNonZero(channels_max > 48);
  EXPECT_LT(off, static_cast<int>(0.005 * picture.total())) << off << " pixels differ";
  // And the picture shows the scan: a good share of non-background pixels.
  int drawn = 0;
  for (int y = 0; y < picture.rows; ++y) {
    for (int x = 0; x < picture.cols; ++x) drawn += picture(y, x) != cv::Vec3b(20, 15, 14) ? 1 : 0;
  }
  EXPECT_GT(drawn, static_cast<int>(picture.total() / 10));
}

}  // namespace
}  // namespace lidarclust::viz
