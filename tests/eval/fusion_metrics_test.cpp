// METRICS.md section 4 summed over frames and class groups, and the class of detector names.
#include "lidarclust/eval/fusion_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lidarclust/eval/protocol.hpp"

namespace lidarclust::eval {
namespace {

DetectionRecord Record(std::int32_t target, std::int32_t group, bool ignored, bool correct) {
  DetectionRecord r;
  r.target = target;
  r.group_class = group;
  r.ignored = ignored;
  r.correct = correct;
  return r;
}

TEST(FusionMetrics, DetectorClassNamesMapToKittiGroups) {
  EXPECT_EQ(KittiClassOfDetectorClass("Car"), protocol::kCar);
  EXPECT_EQ(KittiClassOfDetectorClass("car"), protocol::kCar);
  EXPECT_EQ(KittiClassOfDetectorClass("bus"), protocol::kTruck);
  EXPECT_EQ(KittiClassOfDetectorClass("train"), protocol::kTram);
  EXPECT_EQ(KittiClassOfDetectorClass("person"), protocol::kPedestrian);
  EXPECT_EQ(KittiClassOfDetectorClass("Person_sitting"), protocol::kPersonSitting);
  EXPECT_EQ(KittiClassOfDetectorClass("MOTORBIKE"), protocol::kCyclist);
  EXPECT_EQ(KittiClassOfDetectorClass("traffic light"), protocol::kBackground);
}

TEST(FusionMetrics, GroupsSumCountsOverFramesBeforeDividing) {
  // Frame 1: a correct car, an incorrect pedestrian, a false detection of unknown class.
  FusionTally a;
  a.detections = {Record(0, protocol::kCar, false, true),
                  Record(1, protocol::kPedestrian, false, false),
                  Record(-1, protocol::kBackground, false, false)};
  a.instance_class = {protocol::kCar, protocol::kPedestrian};
  a.instance_points = {500, 80};
  a.associated = {1, 0};
  // Frame 2: an ignored cyclist (its instance has 30 points) and a correct pedestrian.
  FusionTally b;
  b.detections = {Record(0, protocol::kCyclist, true, false),
                  Record(1, protocol::kPedestrian, false, true)};
  b.instance_class = {protocol::kCyclist, protocol::kPedestrian};
  b.instance_points = {30, 120};
  b.associated = {0, 1};
  const auto groups = SummariseFusion({a, b});
  ASSERT_EQ(groups.size(), 4U);
  EXPECT_EQ(groups[0].group, "all");
  EXPECT_EQ(groups[0].counts.detections, 5);
  EXPECT_EQ(groups[0].counts.false_detections, 1);
  EXPECT_EQ(groups[0].counts.ignored, 1);
  EXPECT_EQ(groups[0].counts.correct, 2);
  EXPECT_DOUBLE_EQ(groups[0].accuracy, 2.0 / 4.0);
  EXPECT_EQ(groups[0].counts.instances, 3);  // the 30-point cyclist is not counted
  EXPECT_DOUBLE_EQ(groups[0].association_recall, 2.0 / 3.0);
  EXPECT_EQ(groups[1].group, "car-like");
  EXPECT_DOUBLE_EQ(groups[1].accuracy, 1.0);
  EXPECT_EQ(groups[2].group, "pedestrian");
  EXPECT_DOUBLE_EQ(groups[2].accuracy, 0.5);
  EXPECT_DOUBLE_EQ(groups[2].association_recall, 0.5);
  EXPECT_EQ(groups[3].group, "cyclist");
  EXPECT_TRUE(std::isnan(groups[3].accuracy));  // its only detection is ignored
  EXPECT_TRUE(std::isnan(groups[3].association_recall));
  const auto j = ToJson(groups);
  EXPECT_EQ(j[0]["counted"], 4);
  EXPECT_TRUE(j[3]["accuracy"].is_null());
  EXPECT_DOUBLE_EQ(j[2]["accuracy"].get<double>(), 0.5);
  EXPECT_TRUE(SummariseFusion({}).front().counts.detections == 0);
}

}  // namespace
}  // namespace lidarclust::eval
