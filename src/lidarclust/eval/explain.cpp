#include "lidarclust/eval/explain.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "lidarclust/eval/frame_score.hpp"
#include "lidarclust/eval/protocol.hpp"

namespace lidarclust::eval {
namespace {

// The class's name: a label_2 type for KITTI boxes, a SemanticKITTI thing class name, or the
// number.
std::string ClassName(Protocol protocol, std::int32_t semantic) {
  if (protocol == Protocol::kKittiObject) {
    const auto k = static_cast<std::size_t>(semantic);
    if (k >= 1 && k <= protocol::kKittiTypeNames.size()) {
      return std::string(protocol::kKittiTypeNames[k - 1]);
    }
  } else {
    switch (semantic) {
      case 10:
        return "car";
      case 11:
        return "bicycle";
      case 15:
        return "motorcycle";
      case 18:
        return "truck";
      case 20:
        return "other-vehicle";
      case 30:
        return "person";
      case 31:
        return "bicyclist";
      case 32:
        return "motorcyclist";
      default:
        break;
    }
  }
  return std::to_string(semantic);
}

// Calls f(method, frame, index, record) for every instance of every scored frame.
template <typename F>
void ForEachInstance(const std::vector<MethodResult>& results, F&& f) {
  for (const MethodResult& method : results) {
    for (const FrameResult& frame : method.frames) {
      if (!frame.score) continue;
      const InstanceTally& tally = frame.score->instances;
      for (std::size_t m = 0; m < tally.instances.size(); ++m)
        f(method, frame, m, tally.instances[m]);
    }
  }
}

// The instance's points in segments other than its main one.
std::uint32_t InOtherSegments(const InstanceRecord& r) {
  return r.points - r.main_shared_points - r.ground_points - r.unassigned_points;
}

}  // namespace

std::string_view DiagnosisName(Diagnosis d) {
  switch (d) {
    case Diagnosis::kIgnored:
      return "ignored";
    case Diagnosis::kMatched:
      return "matched";
    case Diagnosis::kMerged:
      return "merged";
    case Diagnosis::kSplit:
      return "split";
    case Diagnosis::kLostToGround:
      return "lost-to-ground";
    case Diagnosis::kUnclustered:
      return "unclustered";
  }
  return "unknown";
}

Diagnosis Diagnose(const InstanceRecord& record) {
  if (record.ignored) return Diagnosis::kIgnored;
  if (record.matched_segment >= 0) return Diagnosis::kMatched;
  const std::uint32_t clustered = record.main_shared_points + InOtherSegments(record);
  if (record.ground_points >= record.unassigned_points && record.ground_points >= clustered) {
    return Diagnosis::kLostToGround;
  }
  if (record.unassigned_points >= clustered) return Diagnosis::kUnclustered;
  return 2 * record.main_shared_points > record.points ? Diagnosis::kMerged : Diagnosis::kSplit;
}

std::string ExplainCsv(const std::vector<MethodResult>& results) {
  std::string out =
      "method,frame,instance,class,class_name,points,range_m,diagnosis,iou,main_cluster,"
      "main_cluster_points,shared_points,ground_points,unassigned_points,parts,best_box_iou\n";
  ForEachInstance(results, [&](const MethodResult& method, const FrameResult& frame, std::size_t m,
                               const InstanceRecord& r) {
    const InstanceTally& tally = frame.score->instances;
    const SegmentRecord* main =
        r.main_segment >= 0 ? &tally.segments[static_cast<std::size_t>(r.main_segment)] : nullptr;
    out += fmt::format(
        "{},{},{},{},{},{},{:.2f},{},{:.3f},{},{},{},{},{},{},{}\n", method.name, frame.frame, m,
        r.semantic, ClassName(frame.score->protocol, r.semantic), r.points, r.range_m,
        DiagnosisName(Diagnose(r)), r.iou,
        main != nullptr ? fmt::format("{}", main->label) : std::string(),
        main != nullptr ? main->points : 0U, r.main_shared_points, r.ground_points,
        r.unassigned_points, r.parts,
        std::isnan(r.best_box_iou) ? std::string() : fmt::format("{:.3f}", r.best_box_iou));
  });
  return out;
}

std::vector<std::string> MissedInstanceLines(const std::vector<MethodResult>& results) {
  std::vector<std::string> lines;
  ForEachInstance(results, [&](const MethodResult& method, const FrameResult& frame, std::size_t m,
                               const InstanceRecord& r) {
    const Diagnosis d = Diagnose(r);
    if (d == Diagnosis::kIgnored || d == Diagnosis::kMatched) return;
    std::string where = "no cluster holds any";
    if (r.main_segment >= 0) {
      const SegmentRecord& main =
          frame.score->instances.segments[static_cast<std::size_t>(r.main_segment)];
      where = fmt::format("cluster {} holds {} of them and {} other points", main.label,
                          r.main_shared_points, main.points - r.main_shared_points);
    }
    lines.push_back(fmt::format(
        "{:<24} {:<10} instance {:>3} ({}, {} points, {:.1f} m): {}: {}; {} in other clusters, {} "
        "ground, {} in no cluster",
        method.name, frame.frame, m, ClassName(frame.score->protocol, r.semantic), r.points,
        r.range_m, DiagnosisName(d), where, InOtherSegments(r), r.ground_points,
        r.unassigned_points));
  });
  return lines;
}

}  // namespace lidarclust::eval
