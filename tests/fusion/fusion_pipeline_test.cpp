// The fusion pipeline: baseline clusters given to detections by hand, the labels it returns,
// and METRICS.md section 4 on the real KITTI object scans with oracle boxes (golden numbers).
#include "lidarclust/fusion/fusion_pipeline.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "fusion_test_scene.hpp"
#include "lidarclust/eval/dataset.hpp"
#include "lidarclust/eval/evaluate.hpp"
#include "lidarclust/eval/fusion_metrics.hpp"
#include "lidarclust/eval/kitti_boxes.hpp"
#include "lidarclust/fusion/detection_files.hpp"
#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

std::filesystem::path KittiDir() { return lidarclust::testing::SharedDataDir() / "kitti_object"; }

TEST(FusionPipeline, BaselineClustersGoToTheDetectionsHoldingMostOfThem) {
  // Five frustum points; boxes: 0 holds points 0-2, 1 holds points 1-4.
  Frustums f;
  f.points = {10, 11, 12, 13, 14};
  f.boxes.resize(2);
  f.box_points = {3, 4};
  f.box_offsets = {0, 1, 3, 5, 6, 7};
  f.box_ids = {0, 0, 1, 0, 1, 1, 1};
  // Cluster 7: points 0, 1 (2 in box 0, 1 in box 1); cluster 3: points 2, 3, 4 (1 in box 0,
  // 3 in box 1). Greedy: (3, box 1, 3 points), then (7, box 0, 2 points).
  const Labels assigned = AssignClustersToDetections(f, {7, 7, 3, 3, 3});
  EXPECT_EQ(assigned, (Labels{0, 0, 1, 1, 1}));
  // One cluster, two boxes: only the box holding more of it gets it, and only its points
  // inside that box.
  EXPECT_EQ(AssignClustersToDetections(f, {0, 0, 0, 0, 0}), (Labels{-1, 1, 1, 1, 1}));
  EXPECT_EQ(AssignClustersToDetections(f, {-1, -1, -1, -1, -1}), (Labels(5, -1)));
  EXPECT_THROW((void)AssignClustersToDetections(f, {0}), std::invalid_argument);
}

TEST(FusionPipeline, MethodNamesAndParams) {
  for (const FusionMethod m : AllFusionMethods()) {
    EXPECT_EQ(ParseFusionMethod(FusionMethodName(m)), m);
  }
  EXPECT_EQ(AllFusionMethods().front(), FusionMethod::kSeededKMeans);
  EXPECT_EQ(AllFusionMethods().size(), 5U);
  EXPECT_THROW((void)ParseFusionMethod("meanshift"), std::invalid_argument);
  FusionParams p;
  p.Validate();
  p.ground = GroundMethod::kRangeImage;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.frustum.shrink_x = -0.1F;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.method = FusionMethod::kDbscan;
  p.dbscan.eps_m = 0.0F;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(FusionPipeline, SyntheticSceneLabelsGroundObjectsAndTheRest) {
  PointCloud cloud;
  const Indices car = testing::AddBlock(cloud, {10.0F, -2.0F, -1.4F}, {11.6F, 2.0F, 0.0F}, 0.2F);
  const Indices road = testing::AddBlock(cloud, {4.0F, -8.0F, -1.73F}, {30.0F, 8.0F, -1.73F}, 0.5F);
  const Indices behind = testing::AddBlock(cloud, {-10.0F, -1.0F, 0.0F}, {-9.0F, 1.0F, 1.0F}, 0.5F);
  const std::vector<Detection> dets = {
      {testing::BlockBox({10.0F, -2.0F, -1.4F}, {11.6F, 2.0F, 0.0F}), 0, "Car", 0.9F}};
  FusionParams p;
  p.ground = GroundMethod::kMsac;
  const FusionResult r = RunFusion(cloud, dets, testing::ForwardCamera(), p);
  for (const auto i : car) EXPECT_EQ(r.labels[i], 0) << i;
  for (const auto i : road) EXPECT_EQ(r.labels[i], kGround) << i;
  for (const auto i : behind) EXPECT_EQ(r.labels[i], kUnassigned) << i;
  ASSERT_EQ(r.objects.size(), 1U);
  EXPECT_EQ(r.objects[0].cluster.num_points, car.size());
  EXPECT_NEAR(r.objects[0].cluster.centroid_m.x(), 10.8F, 1e-3F);
  EXPECT_NEAR(r.objects[0].cluster.obb.size_m.x(), 4.0F, 1e-3F);  // length along y
  EXPECT_NEAR(r.objects[0].cluster.distance_m, std::hypot(10.8F, 0.7F), 1e-3F);
  std::vector<std::string> stages;
  for (const auto& s : r.stages) stages.push_back(s.name);
  EXPECT_EQ(stages, (std::vector<std::string>{"roi", "ground", "frustum", "cluster", "boxes"}));
  // No detections: nothing clustered, ground still found.
  const FusionResult empty = RunFusion(cloud, {}, testing::ForwardCamera(), p);
  EXPECT_TRUE(empty.objects.empty());
  EXPECT_EQ(empty.labels[car.front()], kUnassigned);
  EXPECT_EQ(empty.labels[road.front()], kGround);
}

/// METRICS.md section 4 counts of one method over frames, oracle boxes.
eval::FusionCounts Score(const std::string& frames, FusionMethod method) {
  const eval::Dataset d = eval::DiscoverDataset(KittiDir());
  eval::FusionCounts total;
  for (const auto& ref : eval::SelectFrames(d, eval::ParseFrameSelection(frames))) {
    const eval::LoadedFrame f = eval::LoadFrame(ref);
    const auto& b = *f.boxes;
    const std::vector<Detection> dets = DetectionsFromKittiLabels(b.objects);
    std::vector<eval::Detection> scored;
    for (const auto& x : dets)
      scored.push_back({x.box, eval::KittiClassOfDetectorClass(x.class_name)});
    FusionParams p;
    p.method = method;
    const FusionResult r =
        RunFusion(f.scan.cloud, dets, CameraFromKittiObject(b.calib, b.image_size), p);
    total += eval::CountFusion(
        eval::ScoreFusionFrame(r.labels, f.scan.cloud, b.calib, b.objects, b.image_size, scored),
        nullptr);
  }
  return total;
}

TEST(FusionPipeline, OracleAccuracyOnTheFullScansGolden) {
  // 43 counted detections (METRICS.md 4); 41 is the ceiling (one box pair shares its target,
  // one tram has no in-image point). Baselines on the same frustum points, same assignment.
  const eval::FusionCounts seeded = Score("0-19", FusionMethod::kSeededKMeans);
  EXPECT_EQ(seeded.detections - seeded.ignored, 43);
  EXPECT_EQ(seeded.correct, 41);
  EXPECT_EQ(seeded.associated, seeded.instances);
  EXPECT_EQ(Score("0-19", FusionMethod::kEuclidean).correct, 35);  // METRICS.md: 0.814 = 35/43
  EXPECT_EQ(Score("0-19", FusionMethod::kDbscan).correct, 33);
  EXPECT_EQ(Score("0-19", FusionMethod::kKMeansRandom).correct, 25);
  EXPECT_EQ(Score("0-19", FusionMethod::kKMeansPlusPlus).correct, 29);
  // The camera-frustum scan 000134: 11 counted detections, 7 pedestrians and cyclists.
  const eval::FusionCounts frustum_scan = Score("134", FusionMethod::kSeededKMeans);
  EXPECT_EQ(frustum_scan.detections - frustum_scan.ignored, 11);
  EXPECT_EQ(frustum_scan.correct, 10);
}

TEST(FusionPipeline, Frame000008ObjectsSitWhereTheLabelsAre) {
  const auto calib = io::ReadKittiObjectCalib(KittiDir() / "calib" / "000008.txt");
  const auto objects = io::ReadKittiLabels(KittiDir() / "label_2" / "000008.txt");
  const eval::LoadedFrame f = eval::LoadFrame(
      eval::SelectFrames(eval::DiscoverDataset(KittiDir()), eval::ParseFrameSelection("8"))
          .front());
  const std::vector<Detection> dets = DetectionsFromKittiLabels(objects);
  const FusionResult r =
      RunFusion(f.scan.cloud, dets, CameraFromKittiObject(calib, f.boxes->image_size), {});
  ASSERT_EQ(r.objects.size(), 6U);
  const Eigen::Matrix4d T_cam_velo = calib.T_cam_velo();
  for (std::size_t k = 0; k < 6; ++k) {
    const ClusterInfo& c = r.objects[k].cluster;
    ASSERT_GT(c.num_points, 40U) << k;
    // The cluster's centroid lies in the labelled box (grown by 0.5 m: the centroid of the
    // visible surface is nearer than the box centre), and so does most of the cluster.
    const Eigen::Vector3d centroid_cam =
        (T_cam_velo * c.centroid_m.cast<double>().homogeneous()).head<3>();
    EXPECT_TRUE(eval::BoxContains(objects[k], centroid_cam, 0.5)) << k;
    const double label_range = eval::BoxCentreCam(objects[k]).norm();
    EXPECT_NEAR(c.distance_m, label_range, 1.5) << k;
  }
}

}  // namespace
}  // namespace lidarclust::fusion
