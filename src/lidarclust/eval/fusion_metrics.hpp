#pragma once
/// METRICS.md section 4 aggregated over frames and class groups (all, car-like, pedestrian,
/// cyclist), for tables and JSON; the per-frame scoring is ScoreFusionFrame (fusion_score.hpp).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "lidarclust/eval/fusion_score.hpp"

namespace lidarclust::eval {

/// The section 3 class of a detector's class name, which groups a false detection: a label_2
/// type as protocol::KittiClassOf; COCO names car -> Car, truck and bus -> Truck, train -> Tram,
/// person -> Pedestrian, bicycle, motorbike and motorcycle -> Cyclist (case-insensitive);
/// anything else protocol::kBackground (counted in the "all" group only).
[[nodiscard]] std::int32_t KittiClassOfDetectorClass(std::string_view class_name);

/// One class group's section 4 figures.
struct FusionGroupSummary {
  /// all, car-like, pedestrian or cyclist.
  std::string group;
  /// Summed counts.
  FusionCounts counts;
  /// correct / (detections - ignored); NaN when none counts.
  double accuracy = 0.0;
  /// associated / instances of >= 50 points; NaN without instances.
  double association_recall = 0.0;
};

/// The four groups over the frames' tallies, summing counts before dividing.
[[nodiscard]] std::vector<FusionGroupSummary> SummariseFusion(
    const std::vector<FusionTally>& tallies);

/// The groups as JSON (NaN as null).
[[nodiscard]] nlohmann::ordered_json ToJson(const std::vector<FusionGroupSummary>& groups);

}  // namespace lidarclust::eval
