#include "lidarclust/eval/fusion_metrics.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <utility>

#include "lidarclust/eval/protocol.hpp"

namespace lidarclust::eval {
namespace {

/// COCO class names of road users and their KITTI class (for grouping only).
constexpr std::array<std::pair<std::string_view, protocol::KittiClass>, 8> kCocoToKitti{{
    {"car", protocol::kCar},
    {"truck", protocol::kTruck},
    {"bus", protocol::kTruck},
    {"train", protocol::kTram},
    {"person", protocol::kPedestrian},
    {"bicycle", protocol::kCyclist},
    {"motorbike", protocol::kCyclist},
    {"motorcycle", protocol::kCyclist},
}};

bool EqualNoCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

nlohmann::ordered_json Ratio(double v) {
  return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
}

}  // namespace

std::int32_t KittiClassOfDetectorClass(std::string_view class_name) {
  const std::int32_t kitti = protocol::KittiClassOf(class_name);
  if (kitti != protocol::kBackground) return kitti;
  for (const auto& [name, c] : kCocoToKitti) {
    if (EqualNoCase(name, class_name)) return c;
  }
  return protocol::kBackground;
}

std::vector<FusionGroupSummary> SummariseFusion(const std::vector<FusionTally>& tallies) {
  const std::array<std::pair<const char*, ClassFilter>, 4> groups{{
      {"all", nullptr},
      {"car-like", &protocol::IsCarLike},
      {"pedestrian", &protocol::IsPedestrian},
      {"cyclist", &protocol::IsCyclist},
  }};
  std::vector<FusionGroupSummary> out;
  for (const auto& [name, filter] : groups) {
    FusionGroupSummary g;
    g.group = name;
    for (const FusionTally& t : tallies) g.counts += CountFusion(t, filter);
    g.accuracy = FusionAccuracy(g.counts);
    g.association_recall = AssociationRecall(g.counts);
    out.push_back(std::move(g));
  }
  return out;
}

nlohmann::ordered_json ToJson(const std::vector<FusionGroupSummary>& groups) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const FusionGroupSummary& g : groups) {
    const FusionCounts& c = g.counts;
    j.push_back({{"group", g.group},
                 {"detections", c.detections},
                 {"false_detections", c.false_detections},
                 {"ignored", c.ignored},
                 {"counted", c.detections - c.ignored},
                 {"correct", c.correct},
                 {"accuracy", Ratio(g.accuracy)},
                 {"instances", c.instances},
                 {"associated", c.associated},
                 {"association_recall", Ratio(g.association_recall)}});
  }
  return j;
}

}  // namespace lidarclust::eval
