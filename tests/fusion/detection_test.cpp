// Box overlap, per-class non-maximum suppression and the class filter, on hand-built boxes.
#include "lidarclust/fusion/detection.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lidarclust::fusion {
namespace {

Detection Det(float l, float t, float r, float b, float score, int id = 2,
              const char* name = "car") {
  return {Eigen::Vector4f(l, t, r, b), id, name, score};
}

TEST(Detection, AreaAndIouByHand) {
  EXPECT_FLOAT_EQ(BoxArea({0, 0, 10, 5}), 50.0F);
  EXPECT_FLOAT_EQ(BoxArea({10, 0, 0, 5}), 0.0F);  // inverted: empty
  // Two 10x10 boxes shifted by 5 in x: intersection 50, union 150.
  EXPECT_FLOAT_EQ(BoxIou({0, 0, 10, 10}, {5, 0, 15, 10}), 50.0F / 150.0F);
  EXPECT_FLOAT_EQ(BoxIou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0F);
  EXPECT_FLOAT_EQ(BoxIou({0, 0, 10, 10}, {10, 0, 20, 10}), 0.0F);  // touching
  EXPECT_FLOAT_EQ(BoxIou({0, 0, 0, 0}, {0, 0, 0, 0}), 0.0F);       // both empty
  // A box inside another: IoU = inner / outer area.
  EXPECT_FLOAT_EQ(BoxIou({0, 0, 10, 10}, {2, 2, 7, 7}), 25.0F / 100.0F);
}

TEST(Detection, NmsKeepsTheBestOfEachOverlappingGroupPerClass) {
  const std::vector<Detection> dets = {
      Det(0, 0, 10, 10, 0.6F),               // IoU 0.82 with the 0.9 box: dropped
      Det(1, 0, 11, 10, 0.9F),               // best car
      Det(5, 0, 15, 10, 0.8F),               // IoU 0.43 with the 0.9 box: kept at 0.45
      Det(1, 0, 11, 10, 0.7F, 0, "person"),  // same box, other class: kept
      Det(100, 100, 110, 110, 0.1F),         // far away: kept
      Det(1.5F, 0, 11.5F, 10, 0.9F),         // ties 0.9: input order, dropped by the first
  };
  const std::vector<Detection> kept = NonMaxSuppression(dets, 0.45F);
  ASSERT_EQ(kept.size(), 4U);
  EXPECT_FLOAT_EQ(kept[0].box[0], 1.0F);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9F);
  EXPECT_FLOAT_EQ(kept[1].score, 0.8F);
  EXPECT_EQ(kept[2].class_name, "person");
  EXPECT_FLOAT_EQ(kept[3].score, 0.1F);
  // A stricter threshold also drops the 0.8 box (IoU 0.6 / 1.4 = 0.43 > 0.4).
  EXPECT_EQ(NonMaxSuppression(dets, 0.4F).size(), 3U);
  // Threshold 1 drops nothing (an IoU is never above 1).
  EXPECT_EQ(NonMaxSuppression(dets, 1.0F).size(), 6U);
  EXPECT_TRUE(NonMaxSuppression({}, 0.5F).empty());
  EXPECT_THROW((void)NonMaxSuppression(dets, 1.5F), std::invalid_argument);
  EXPECT_THROW((void)NonMaxSuppression(dets, -0.1F), std::invalid_argument);
}

TEST(Detection, KeepClassesIgnoresCase) {
  const std::vector<Detection> dets = {Det(0, 0, 1, 1, 0.5F, 2, "car"),
                                       Det(0, 0, 1, 1, 0.5F, 0, "person"),
                                       Det(0, 0, 1, 1, 0.5F, 9, "traffic light")};
  const auto kept = KeepClasses(dets, {"Car", "PERSON"});
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_EQ(kept[0].class_name, "car");
  EXPECT_EQ(kept[1].class_name, "person");
  EXPECT_EQ(KeepClasses(dets, {}).size(), 3U);
  EXPECT_TRUE(KeepClasses(dets, {"bus"}).empty());
}

}  // namespace
}  // namespace lidarclust::fusion
