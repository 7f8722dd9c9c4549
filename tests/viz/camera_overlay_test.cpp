#include "lidarclust/viz/camera_overlay.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/pipeline/pipeline.hpp"
#include "lidarclust/viz/point_colors.hpp"
#include "lidarclust/viz/run_renders.hpp"
#include "test_paths.hpp"

namespace lidarclust::viz {
namespace {

io::KittiObjectCalib SampleCalib() {
  return io::ReadKittiObjectCalib(lidarclust::testing::SampleDir() / "kitti/calib/000008.txt");
}

/// Camera image_2 of the sample frame (1242 x 375).
fusion::CameraModel Camera(const io::KittiObjectCalib& calib) {
  return fusion::CameraFromKittiObject(calib, {1242, 375});
}

/// The devkit's projection written out by hand: P2 * R0_rect(4x4) * Tr_velo_to_cam(4x4) * p.
Eigen::Vector3d ByHand(const io::KittiObjectCalib& calib, const Point3f& p) {
  Eigen::Matrix4d R0 = Eigen::Matrix4d::Identity();
  R0.topLeftCorner<3, 3>() = calib.R0_rect;
  Eigen::Matrix4d Tr = Eigen::Matrix4d::Identity();
  Tr.topRows<3>() = calib.Tr_velo_to_cam;
  const Eigen::Vector3d h = calib.P2 * R0 * Tr * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  const Eigen::Vector4d rect = R0 * Tr * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  return {h.x() / h.z(), h.y() / h.z(), rect.z()};
}

TEST(CameraOverlay, APointLandsWhereTheDevkitProjectionSaysInItsDepthColour) {
  const auto calib = SampleCalib();
  const cv::Mat3b black(375, 1242, cv::Vec3b(0, 0, 0));
  PointCloud cloud;
  cloud.points = {{15.0F, 2.0F, -0.5F}};
  OverlayStyle style;
  style.point_radius_px = 0.0F;
  style.cluster_boxes = false;
  style.min_depth_m = 1.0F;
  style.max_depth_m = 41.0F;
  const cv::Mat3b out = RenderCameraOverlay(black, Camera(calib), cloud, {0}, {}, {}, {}, style);
  const Eigen::Vector3d expected = ByHand(calib, cloud.points[0]);
  const Eigen::Vector2d via_matrix =
      (VeloToImage2(calib) * Eigen::Vector4d(15.0, 2.0, -0.5, 1.0)).hnormalized();
  EXPECT_NEAR(via_matrix.x(), expected.x(), 1e-9);
  EXPECT_NEAR(via_matrix.y(), expected.y(), 1e-9);
  const int u = static_cast<int>(std::lround(expected.x()));
  const int v = static_cast<int>(std::lround(expected.y()));
  const Rgb c = TurboColor(1.0F - static_cast<float>((expected.z() - 1.0) / 40.0));
  EXPECT_EQ(out(v, u), cv::Vec3b(c[2], c[1], c[0]));
  EXPECT_EQ(cv::countNonZero(out.reshape(1) != 0), 3) << "exactly one pixel drawn";
  // The input image is not modified.
  EXPECT_EQ(cv::countNonZero(black.reshape(1) != 0), 0);
}

TEST(CameraOverlay, ClusterModeDrawsOnlyClusteredPointsInFrontOfTheCamera) {
  const auto calib = SampleCalib();
  const cv::Mat3b black(375, 1242, cv::Vec3b(0, 0, 0));
  PointCloud cloud;
  cloud.points = {{10, 0, -0.5F}, {12, 1, -0.5F}, {-10, 0, -0.5F}};
  OverlayStyle style;
  style.color_by = OverlayColorBy::kCluster;
  style.point_radius_px = 0.0F;
  style.cluster_boxes = false;
  const cv::Mat3b out =
      RenderCameraOverlay(black, Camera(calib), cloud, {4, kGround, 4}, {}, {}, {}, style);
  const Eigen::Vector3d p = ByHand(calib, cloud.points[0]);
  const Rgb c = ClusterColor(4);
  EXPECT_EQ(out(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x()))),
            cv::Vec3b(c[2], c[1], c[0]));
  EXPECT_EQ(cv::countNonZero(out.reshape(1) != 0), 3) << "the ground and the point behind: none";
  EXPECT_THROW((void)RenderCameraOverlay(black, Camera(calib), cloud, {4}, {}, {}, {}, style),
               std::invalid_argument);
}

TEST(CameraOverlay, KittiLabelBoxesProjectOntoTheirTwoDimensionalBoxes) {
  // A KITTI label's 2D box is the image bounds of its 3D box's projection (clipped to the
  // image): for the fully visible cars of frame 000008 the corners must agree within a few px.
  const auto calib = SampleCalib();
  const auto objects =
      io::ReadKittiLabels(lidarclust::testing::SampleDir() / "kitti/label_2/000008.txt");
  int checked = 0;
  for (const auto& object : objects) {
    if (object.type != "Car" || object.truncated > 0.0F) continue;
    const auto corners = KittiBoxCornersVelo(object, calib);
    double left = 1e9, top = 1e9, right = -1e9, bottom = -1e9;
    for (const auto& corner : corners) {
      const Eigen::Vector3d p = ByHand(calib, corner);
      left = std::min(left, p.x());
      right = std::max(right, p.x());
      top = std::min(top, p.y());
      bottom = std::max(bottom, p.y());
    }
    EXPECT_NEAR(left, object.box_2d[0], 6.0);
    EXPECT_NEAR(top, object.box_2d[1], 6.0);
    EXPECT_NEAR(right, object.box_2d[2], 6.0);
    EXPECT_NEAR(bottom, object.box_2d[3], 6.0);
    // Bottom corners (bits 2 clear) at the label's location height in the camera frame.
    const Eigen::Vector3d bottom_rect =
        (calib.T_cam_velo() * Eigen::Vector4d(corners[0].x(), corners[0].y(), corners[0].z(), 1.0))
            .head<3>();
    EXPECT_NEAR(bottom_rect.y(), object.location.y(), 1e-4);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(CameraOverlay, DistortedCameraDrawsAtTheDistortedPixel) {
  // A pinhole looking along +x (K = [100 0 100; 0 100 50]) with barrel distortion k1 = -0.5: the
  // point (10, 3, 0) has x' = -0.3 and r^2 = 0.09, so x'' = -0.3 * 0.955 and u = 71.35 (v = 50);
  // without distortion it would be at u = 70.
  fusion::CameraModel camera;
  camera.K << 100, 0, 100, 0, 100, 50, 0, 0, 1;
  camera.T_cam_lidar << 0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1;
  camera.image_size = {200, 100};
  camera.distortion(0) = -0.5;
  const cv::Mat3b black(100, 200, cv::Vec3b(0, 0, 0));
  PointCloud cloud;
  cloud.points = {{10.0F, 3.0F, 0.0F}};
  OverlayStyle style;
  style.point_radius_px = 0.0F;
  const cv::Mat3b out = RenderCameraOverlay(black, camera, cloud, {0}, {}, {}, {}, style);
  EXPECT_NE(out(50, 71), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(out(50, 70), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(cv::countNonZero(out.reshape(1) != 0), 3) << "exactly one pixel drawn";
  // An image of another size than the camera's is refused.
  const cv::Mat3b small(50, 100, cv::Vec3b(0, 0, 0));
  EXPECT_THROW((void)RenderCameraOverlay(small, camera, cloud, {0}, {}, {}, {}, style),
               std::invalid_argument);
}

TEST(CameraOverlay, BoxesAreDrawnOnTheRealImage) {
  const auto calib = SampleCalib();
  const cv::Mat3b image = cv::imread(
      (lidarclust::testing::SampleDir() / "kitti/image_2/000008.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  const auto objects =
      io::ReadKittiLabels(lidarclust::testing::SampleDir() / "kitti/label_2/000008.txt");
  std::vector<ImageBox> boxes_2d;
  std::vector<SceneBox> boxes_3d;
  for (const auto& object : objects) {
    if (object.type == "DontCare") continue;
    boxes_2d.push_back({object.box_2d, {255, 255, 0}, object.type});
    boxes_3d.push_back({KittiBoxCornersVelo(object, calib), {0, 255, 0}, ""});
  }
  ASSERT_FALSE(boxes_2d.empty());
  const cv::Mat3b out =
      RenderCameraOverlay(image, Camera(calib), PointCloud{}, {}, {}, boxes_3d, boxes_2d, {});
  // The 2D box's top-left corner is painted in its colour (BGR 0, 255, 255).
  const auto& b = boxes_2d.front().ltrb_px;
  const cv::Vec3b at =
      out(static_cast<int>(std::lround(b[1])), static_cast<int>(std::lround(b[0])));
  EXPECT_GT(at[1], 200);
  EXPECT_GT(at[2], 200);
  EXPECT_LT(at[0], 60);
  EXPECT_GT(cv::norm(out, image, cv::NORM_L1), 0.0);
}

TEST(RunRenders, FindsTheKittiFilesAndWritesTheCameraOverlays) {
  const auto scan = lidarclust::testing::SampleDir() / "kitti/velodyne/000008.bin";
  const auto files = FindKittiFrameFiles(scan);
  ASSERT_TRUE(files);
  EXPECT_EQ(files->calib, lidarclust::testing::SampleDir() / "kitti/calib/000008.txt");
  EXPECT_EQ(files->image, lidarclust::testing::SampleDir() / "kitti/image_2/000008.png");
  EXPECT_EQ(files->labels, lidarclust::testing::SampleDir() / "kitti/label_2/000008.txt");
  EXPECT_FALSE(FindKittiFrameFiles(std::filesystem::temp_directory_path() / "none/x/1.bin"));

  const PointCloud cloud = io::ReadKittiBin(scan).cloud;
  PipelineConfig config;
  config.cluster = ClusterMethod::kEuclidean;
  config.indices_enabled = false;
  const PipelineResult result = RunPipeline(cloud, config);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lidarclust_run_renders_" + std::to_string(getpid()));
  const auto written = WriteRunRenders(dir, scan, cloud, result);
  ASSERT_EQ(written.size(), 9U);
  EXPECT_EQ(written[7].filename(), "07_camera_depth.png");
  EXPECT_EQ(written[8].filename(), "08_camera_clusters.png");
  const cv::Mat overlay = cv::imread(written[7].string());
  const cv::Mat image = cv::imread(files->image.string());
  ASSERT_EQ(overlay.size(), image.size());
  EXPECT_GT(cv::norm(overlay, image, cv::NORM_L1), 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lidarclust::viz
