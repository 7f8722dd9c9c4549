#include "lidarclust/fusion/extrinsic_refinement.hpp"

#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/io/kitti_object.hpp"
#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

using ::testing::HasSubstr;
constexpr double kDeg = M_PI / 180.0;

ExtrinsicFrame LoadKittiFrame(int id) {
  const auto dir = lidarclust::testing::SharedDataDir() / "kitti_object";
  const std::string name = fmt::format("{:06d}", id);
  ExtrinsicFrame frame;
  frame.cloud = io::ReadKittiBin(dir / "velodyne" / (name + ".bin")).cloud;
  frame.image = cv::imread((dir / "image_2" / (name + ".png")).string(), cv::IMREAD_GRAYSCALE);
  frame.camera = CameraFromKittiObject(io::ReadKittiObjectCalib(dir / "calib" / (name + ".txt")),
                                       {frame.image.cols, frame.image.rows});
  return frame;
}

/// The shared KITTI object frames 000000-000019 with their own calibrations (three drive dates).
const std::vector<ExtrinsicFrame>& KittiFrames() {
  static const std::vector<ExtrinsicFrame> frames = [] {
    std::vector<ExtrinsicFrame> all;
    for (int id = 0; id < 20; ++id) all.push_back(LoadKittiFrame(id));
    return all;
  }();
  return frames;
}

double AngleDeg(const Eigen::Matrix4d& T) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).angle() / kDeg;
}

/// Applies `delta` on the camera side of every frame's true extrinsic, refines, and returns
/// correction * delta: the identity when the perturbation is undone exactly.
Eigen::Matrix4d RecoveryResidual(const Eigen::Matrix4d& delta, ExtrinsicRefinement& result) {
  std::vector<ExtrinsicFrame> frames = KittiFrames();
  for (auto& frame : frames) frame.camera.T_cam_lidar = delta * frame.camera.T_cam_lidar;
  result = RefineExtrinsic(frames);
  return result.T_correction * delta;
}

void ExpectRecovered(const Eigen::Vector3d& rotation_rad, const Eigen::Vector3d& translation_m) {
  ExtrinsicRefinement result;
  const Eigen::Matrix4d residual =
      RecoveryResidual(RigidTransform(rotation_rad, translation_m), result);
  const double angle_deg = AngleDeg(residual);
  const double offset_m = residual.topRightCorner<3, 1>().norm();
  ::testing::Test::RecordProperty("residual_deg", std::to_string(angle_deg));
  ::testing::Test::RecordProperty("residual_cm", std::to_string(100 * offset_m));
  ::testing::Test::RecordProperty("score_before", std::to_string(result.score_before));
  ::testing::Test::RecordProperty("score_after", std::to_string(result.score_after));
  ::testing::Test::RecordProperty("evaluations", std::to_string(result.evaluations));
  EXPECT_LT(angle_deg, 0.5);
  EXPECT_LT(offset_m, 0.03);
  EXPECT_GT(result.score_after, result.score_before + 0.02);
  EXPECT_GT(result.edge_points, 10000U);
}

TEST(ExtrinsicRefinement, KittiRecoversTwoDegreesAndTenCentimetresMixedAxes) {
  ExpectRecovered(Eigen::Vector3d(1, -1, 1).normalized() * 2 * kDeg,
                  Eigen::Vector3d(1, 1, -1).normalized() * 0.10);
}

TEST(ExtrinsicRefinement, KittiRecoversYawAgainstSidewaysShift) {
  // Turning about the camera's y axis and shifting along x both move points sideways: the
  // pair the edges must tell apart by parallax.
  ExpectRecovered(Eigen::Vector3d(0, 2 * kDeg, 0), Eigen::Vector3d(-0.10, 0, 0));
}

/// A synthetic scan in a VLP-16-like sensor (rings every 2 degrees from -15 to +15, 1800
/// columns): a wall at x = 20 m over azimuths -30..30 degrees and, in front of it, a pole face at
/// x = 10 m over azimuths -2..2 degrees and the rings at or below -1 degree.
PointCloud PoleInFrontOfWall() {
  PointCloud cloud;
  for (int ring = 0; ring < 16; ++ring) {
    const double el = (15.0 - 2.0 * ring) * kDeg;
    for (int col = 0; col < 1800; ++col) {
      double az = (col + 0.5) * 0.2;
      if (az >= 180.0) az -= 360.0;
      if (std::abs(az) > 30.0) continue;
      const bool pole = std::abs(az) < 2.0 && el <= -0.9 * kDeg;
      const double x = pole ? 10.0 : 20.0;
      const double range = x / (std::cos(az * kDeg) * std::cos(el));
      cloud.points.emplace_back(range * std::cos(el) * std::cos(az * kDeg),
                                range * std::cos(el) * std::sin(az * kDeg), range * std::sin(el));
    }
  }
  return cloud;
}

LidarEdgeParams SyntheticEdgeParams() {
  LidarEdgeParams params;
  params.range_image.sensor = SensorPresetByName("VLP-16");
  params.range_image.ring_source = RingSource::kElevation;
  return params;
}

TEST(ExtrinsicRefinementFeatures, PoleOutlineEdgesAreExactlyTheBoundary) {
  const PointCloud cloud = PoleInFrontOfWall();
  const LidarEdges edges = FindLidarEdges(cloud, SyntheticEdgeParams());
  int along = 0;
  int across = 0;
  for (std::size_t k = 0; k < edges.indices.size(); ++k) {
    const Point3f& p = cloud.points[edges.indices[k]];
    EXPECT_NEAR(p.x(), 10.0F, 1e-4F) << "an edge point off the pole";
    const double az = std::atan2(p.y(), p.x()) / kDeg;
    const double el = std::atan2(p.z(), std::hypot(p.x(), p.y())) / kDeg;
    const Point3f& o = edges.outline_m[k];
    const double outline_az = std::atan2(o.y(), o.x()) / kDeg;
    const double outline_el = std::atan2(o.z(), std::hypot(o.x(), o.y())) / kDeg;
    EXPECT_NEAR(o.norm(), p.norm(), 1e-4F);
    EXPECT_NEAR(edges.weight[k], std::sqrt(5.0F), 0.05F);  // jumps of ~10 m weigh as 5 m
    if (edges.kind[k] == EdgeKind::kAlongRing) {
      ++along;
      EXPECT_NEAR(std::abs(az), 1.9, 1e-6);          // the outermost pole columns
      EXPECT_NEAR(std::abs(outline_az), 2.0, 1e-4);  // half way to the wall's column
      EXPECT_NEAR(outline_el, el, 1e-4);
    } else {
      ++across;
      EXPECT_NEAR(el, -1.0, 1e-6);         // the top ring of the pole
      EXPECT_NEAR(outline_el, 0.0, 1e-3);  // half way to the ring above
    }
  }
  EXPECT_EQ(along, 2 * 8);  // two sides on each of the eight pole rings
  EXPECT_EQ(across, 20);    // the 20 columns of the pole's top ring
  // Without the across-ring kind only the sides remain.
  LidarEdgeParams sides = SyntheticEdgeParams();
  sides.across_rings = false;
  EXPECT_EQ(FindLidarEdges(cloud, sides).indices.size(), 16U);
  // A jump threshold above 10 m finds nothing; an empty cloud has no edge.
  sides.min_jump_m = 10.5F;
  sides.max_jump_m = 20.0F;
  EXPECT_TRUE(FindLidarEdges(cloud, sides).indices.empty());
  EXPECT_TRUE(FindLidarEdges(PointCloud{}, SyntheticEdgeParams()).indices.empty());
}

TEST(ExtrinsicRefinementFeatures, IsolatedJumpsWithoutSupportAreRejected) {
  // One point of one ring pulled 5 m nearer: it jumps on both sides but has no smooth side.
  PointCloud cloud = PoleInFrontOfWall();
  const LidarEdgeParams params = SyntheticEdgeParams();
  const std::size_t before = FindLidarEdges(cloud, params).indices.size();
  cloud.points[40] *= 0.75F;  // ring 0, a wall point
  EXPECT_EQ(FindLidarEdges(cloud, params).indices.size(), before);
  LidarEdgeParams lax = params;
  lax.smooth_neighbours = 0;
  lax.support_pixels = 0;
  EXPECT_GT(FindLidarEdges(cloud, lax).indices.size(), before);
}

TEST(ExtrinsicRefinementFeatures, ImageEdgeDistancesSplitByOrientation) {
  // Left half dark, right half bright (a vertical edge between columns 99 and 100), and a
  // bright band over rows 80..119 of the left half (a horizontal edge at row 80 that meets
  // the bright half, so the vertical edge spans rows 0..79 only).
  cv::Mat image(120, 200, CV_8UC1, cv::Scalar(40));
  image.colRange(100, 200).setTo(200);
  image(cv::Rect(0, 80, 100, 40)).setTo(200);
  ImageEdgeParams params;
  params.blur_sigma_px = 0.0;
  const ImageEdgeDistances d = FindImageEdgeDistances(image, params);
  ASSERT_EQ(d.to_vertical_px.type(), CV_32F);
  // Canny puts the vertical edge on column 99 or 100; row 20 is far from the band.
  const float to_vertical = d.to_vertical_px.at<float>(20, 30);
  EXPECT_GE(to_vertical, 69.0F);
  EXPECT_LE(to_vertical, 70.0F);
  EXPECT_LE(d.to_vertical_px.at<float>(20, 99), 1.0F);
  // The horizontal map sees the band's top (row 79 or 80) but not the vertical edge.
  EXPECT_GE(d.to_horizontal_px.at<float>(20, 30), 59.0F);
  EXPECT_LE(d.to_horizontal_px.at<float>(20, 30), 60.0F);
  EXPECT_GT(d.to_horizontal_px.at<float>(20, 99), 50.0F);
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(cv::norm(FindImageEdgeDistances(bgr, params).to_vertical_px, d.to_vertical_px), 0.0);
  EXPECT_THROW((void)FindImageEdgeDistances(cv::Mat(), params), std::invalid_argument);
  EXPECT_THROW((void)FindImageEdgeDistances(cv::Mat(10, 10, CV_32F), params),
               std::invalid_argument);
}

TEST(ExtrinsicRefinement, SameResultForAnyThreadCount) {
  const std::vector<ExtrinsicFrame> frames(KittiFrames().begin() + 8, KittiFrames().begin() + 11);
  ExtrinsicRefinementParams params;
  params.rotation_grid_deg = 0.0;  // the compass search alone: quick
  std::vector<ExtrinsicFrame> perturbed = frames;
  for (auto& f : perturbed) {
    f.camera.T_cam_lidar =
        RigidTransform(Eigen::Vector3d(0.3, 0, 0) * kDeg, Eigen::Vector3d(0, 0.02, 0)) *
        f.camera.T_cam_lidar;
  }
  ExtrinsicRefinement one, two;
  {
    const parallel::ThreadLimit limit(1);
    one = RefineExtrinsic(perturbed, params);
  }
  {
    const parallel::ThreadLimit limit(2);
    two = RefineExtrinsic(perturbed, params);
  }
  EXPECT_EQ(one.T_correction, two.T_correction);
  EXPECT_EQ(one.score_after, two.score_after);
  EXPECT_EQ(one.evaluations, two.evaluations);
  EXPECT_GT(one.score_after, one.score_before);
  // The score of the identity correction is the score of the initial extrinsic.
  const ExtrinsicAlignment alignment(perturbed, params);
  EXPECT_EQ(alignment.Score(Eigen::Matrix4d::Identity(), 1), one.score_before);
  EXPECT_THROW((void)alignment.Score(Eigen::Matrix4d::Identity(), 2), std::out_of_range);
}

TEST(ExtrinsicRefinement, BadInputs) {
  EXPECT_THROW((void)RefineExtrinsic(std::vector<ExtrinsicFrame>{}), std::invalid_argument);
  ExtrinsicFrame frame = KittiFrames()[8];
  frame.image = cv::Mat(100, 100, CV_8UC1, cv::Scalar(0));
  try {
    (void)RefineExtrinsic(std::vector<ExtrinsicFrame>{frame});
    ADD_FAILURE() << "a wrong image size was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 0 has a 100 x 100 image, its camera is 1242 x 375"));
  }
  ExtrinsicFrame empty = KittiFrames()[8];
  empty.cloud = PointCloud{};
  EXPECT_THROW((void)RefineExtrinsic(std::vector<ExtrinsicFrame>{empty}), std::runtime_error);
  ExtrinsicRefinementParams bad;
  bad.sigma_levels_px = {};
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.sigma_levels_px = {8.0, -1.0};
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.rotation_grid_step_deg = 0.0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.max_evaluations = 0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.lidar_edges.min_jump_m = std::nanf("");
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.image_edges.canny_high = 1.0;  // below canny_low
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  EXPECT_EQ(RigidTransform(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3)).col(3),
            Eigen::Vector4d(1, 2, 3, 1));
}

}  // namespace
}  // namespace lidarclust::fusion
