// lidarclust eval --explain: the per-instance diagnosis on a hand-made SemanticKITTI frame.
#include "lidarclust/eval/explain.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "lidarclust/eval/frame_score.hpp"
#include "lidarclust/eval/semantic_kitti_score.hpp"

namespace lidarclust::eval {
namespace {

constexpr std::uint32_t kCar = 10, kPerson = 30, kBuilding = 50;

struct Frame {
  std::vector<std::uint32_t> gt;
  Labels pred;
  PointCloud cloud;
  Frame& Add(std::uint32_t semantic, std::uint32_t instance, int count, std::int32_t label) {
    for (int i = 0; i < count; ++i) {
      gt.push_back((instance << 16) | semantic);
      pred.push_back(label);
      cloud.points.emplace_back(5.0F, 0.01F * static_cast<float>(i), 0.0F);
    }
    return *this;
  }
};

// Car 1 all in cluster 0; car 2 over clusters 1 and 2 and the ground; car 3 mostly ground; car 4
// mostly in no cluster; car 5 in cluster 5 with a building; a person too small to score.
FrameScore Scored() {
  Frame f;
  f.Add(kCar, 1, 60, 0);
  f.Add(kCar, 2, 30, 1).Add(kCar, 2, 25, 2).Add(kCar, 2, 25, kGround);
  f.Add(kCar, 3, 50, kGround).Add(kCar, 3, 20, 3);
  f.Add(kCar, 4, 40, kUnassigned).Add(kCar, 4, 20, 4);
  f.Add(kCar, 5, 60, 5).Add(kBuilding, 0, 100, 5);
  f.Add(kPerson, 6, 20, 6);
  FrameScore s = ScoreSemanticKittiFrame(f.pred, f.gt, f.cloud);
  s.frame = "000000";
  return s;
}

// The record of instance `index` (instances are in (class, instance id) order: cars 1-5, then
// the person).
const InstanceRecord& Instance(const FrameScore& s, std::size_t index) {
  return s.instances.instances.at(index);
}

TEST(Explain, EachWayOfMissingAnInstance) {
  const FrameScore s = Scored();
  ASSERT_EQ(s.instances.instances.size(), 6U);
  std::vector<std::string> names;
  for (const InstanceRecord& r : s.instances.instances) {
    names.emplace_back(DiagnosisName(Diagnose(r)));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"matched", "split", "lost-to-ground", "unclustered",
                                             "merged", "ignored"}));
  const InstanceRecord& split = Instance(s, 1);
  EXPECT_EQ(split.points, 80U);
  EXPECT_EQ(split.ground_points, 25U);
  EXPECT_EQ(split.unassigned_points, 0U);
  EXPECT_EQ(split.main_shared_points, 30U);
  EXPECT_EQ(s.instances.segments.at(static_cast<std::size_t>(split.main_segment)).label, 1);
  const InstanceRecord& unclustered = Instance(s, 3);
  EXPECT_EQ(unclustered.unassigned_points, 40U);
  EXPECT_EQ(unclustered.main_shared_points, 20U);
  const InstanceRecord& merged = Instance(s, 4);
  EXPECT_EQ(merged.main_shared_points, 60U);
  EXPECT_EQ(s.instances.segments.at(static_cast<std::size_t>(merged.main_segment)).points, 160U);
  EXPECT_EQ(merged.matched_segment, -1);  // IoU 60 / 160
}

TEST(Explain, CsvHasEveryInstanceAndTheTerminalOnlyTheMisses) {
  MethodResult method;
  method.name = "mine";
  method.frames.push_back(FrameResult{"000000", Scored(), {}});
  method.frames.push_back(FrameResult{"000001", std::nullopt, {}});  // timing only: no rows
  const std::string csv = ExplainCsv({method});
  const std::string header =
      "method,frame,instance,class,class_name,points,range_m,diagnosis,iou,main_cluster,"
      "main_cluster_points,shared_points,ground_points,unassigned_points,parts,best_box_iou\n";
  ASSERT_EQ(csv.substr(0, header.size()), header);
  EXPECT_NE(csv.find("mine,000000,0,10,car,60,5.01,matched,1.000,0,60,60,0,0,1,\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("mine,000000,1,10,car,80,5.00,split,0.000,1,30,30,25,0,2,\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("mine,000000,4,10,car,60,5.01,merged,0.000,5,160,60,0,0,1,\n"),
            std::string::npos)
      << csv;
  std::size_t rows = 0;
  for (const char c : csv) rows += c == '\n' ? 1 : 0;
  EXPECT_EQ(rows, 1U + 6U);
  const std::vector<std::string> lines = MissedInstanceLines({method});
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_NE(lines[0].find("split: cluster 1 holds 30 of them and 0 other points; 25 in other "
                          "clusters, 25 ground, 0 in no cluster"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[3].find("merged: cluster 5 holds 60 of them and 100 other points"),
            std::string::npos)
      << lines[3];
}

}  // namespace
}  // namespace lidarclust::eval
