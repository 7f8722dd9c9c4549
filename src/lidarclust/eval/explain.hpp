#pragma once
/// Per-instance diagnosis for `lidarclust eval --explain`: for every ground-truth instance, where
/// its points went (one cluster, several, the ground, no cluster) and why it was or was not
/// matched, so that a user tuning a pipeline sees which objects it gets wrong and how.

#include <string>
#include <string_view>
#include <vector>

#include "lidarclust/eval/evaluate.hpp"
#include "lidarclust/eval/instance_metrics.hpp"

namespace lidarclust::eval {

/// Why an instance was or was not matched.
enum class Diagnosis {
  kIgnored,       ///< fewer than protocol::kMinInstancePoints points: not scored
  kMatched,       ///< a segment has point IoU > 0.5 with it
  kMerged,        ///< over half its points are in one segment, which holds too many others
  kSplit,         ///< most of its points are in segments, none holding over half of them
  kLostToGround,  ///< most of its points were predicted ground
  kUnclustered,   ///< most of its points are in no segment (kUnassigned)
};

/// The lower-case name written to the CSV and JSON: "ignored", "matched", "merged", "split",
/// "lost-to-ground", "unclustered".
[[nodiscard]] std::string_view DiagnosisName(Diagnosis d);

/// The diagnosis of one instance record. For an unmatched one the largest share of its points
/// decides: predicted ground, in no cluster, or in clusters (ties in that order); in clusters,
/// "merged" when one cluster holds over half of its points, otherwise "split".
[[nodiscard]] Diagnosis Diagnose(const InstanceRecord& record);

/// One CSV row per instance of every scored frame of every method, after a header line:
/// method, frame, instance, class, class_name (label_2 type or SemanticKITTI class), points,
/// range_m, diagnosis, iou, main_cluster (its cluster
/// id, empty when none), main_cluster_points, shared_points, ground_points, unassigned_points,
/// parts, best_box_iou (empty when not computed).
[[nodiscard]] std::string ExplainCsv(const std::vector<MethodResult>& results);

/// One line per scored instance that was not matched, for the terminal.
[[nodiscard]] std::vector<std::string> MissedInstanceLines(
    const std::vector<MethodResult>& results);

}  // namespace lidarclust::eval
