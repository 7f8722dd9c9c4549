#include "lidarclust/eval/report_json.hpp"

#include <cmath>
#include <string>

#include "lidarclust/eval/explain.hpp"

namespace lidarclust::eval {
namespace {

using Json = nlohmann::ordered_json;

Json GroupJson(const GroupSummary& g, Protocol protocol) {
  const InstanceMetrics& m = g.metrics;
  const InstanceCounts& c = g.counts;
  Json j = {{"group", g.name},
            {"precision", m.precision},
            {"recall", m.recall},
            {"f1", m.f1},
            {"sq", m.sq},
            {"rq", m.rq},
            {"pq", m.pq},
            {"recall_by_range",
             {{"0-20m", m.recall_by_range[0]},
              {"20-40m", m.recall_by_range[1]},
              {"40m+", m.recall_by_range[2]}}},
            {"overseg_rate", m.overseg_rate},
            {"underseg_rate", m.underseg_rate},
            {"ose", m.ose},
            {"use", m.use}};
  if (protocol == Protocol::kKittiObject) {
    j["mean_best_box_iou"] = g.mean_best_box_iou;
    j["median_distance_error_m"] = g.median_distance_error_m;
    j["boxes"] = g.boxes;
  }
  j["counts"] = {{"tp", c.tp},
                 {"fp", c.fp},
                 {"fn", c.fn},
                 {"sum_tp_iou", c.sum_tp_iou},
                 {"range_tp", c.range_tp},
                 {"range_instances", c.range_instances},
                 {"oversegmented", c.oversegmented},
                 {"candidate_segments", c.candidate_segments},
                 {"undersegmented", c.undersegmented},
                 {"sum_ose", c.sum_ose},
                 {"sum_use", c.sum_use},
                 {"use_segments", c.use_segments}};
  return j;
}

Json InstancesJson(const InstanceTally& tally) {
  Json list = Json::array();
  for (const InstanceRecord& r : tally.instances) {
    Json j = {{"class", r.semantic},  {"points", r.points}, {"ignored", r.ignored},
              {"range_m", r.range_m}, {"iou", r.iou},       {"parts", r.parts},
              {"entropy", r.entropy}};
    j["matched_cluster"] =
        r.matched_segment < 0
            ? Json(nullptr)
            : Json(tally.segments[static_cast<std::size_t>(r.matched_segment)].label);
    j["diagnosis"] = std::string(DiagnosisName(Diagnose(r)));
    j["main_cluster"] = r.main_segment < 0
                            ? Json(nullptr)
                            : Json(tally.segments[static_cast<std::size_t>(r.main_segment)].label);
    j["main_cluster_shared_points"] = r.main_shared_points;
    j["ground_points"] = r.ground_points;
    j["unassigned_points"] = r.unassigned_points;
    if (!std::isnan(r.best_box_iou)) j["best_box_iou"] = r.best_box_iou;
    if (!std::isnan(r.distance_error_m)) j["distance_error_m"] = r.distance_error_m;
    list.push_back(std::move(j));
  }
  return list;
}

}  // namespace

Json ToJson(const ScoreSummary& s) {
  Json j = {{"protocol", s.protocol == Protocol::kSemanticKitti
                             ? "METRICS.md sections 1-2 (SemanticKITTI)"
                             : "METRICS.md section 3 (KITTI object boxes)"},
            {"frames", s.frames}};
  if (s.ground && s.ground_counts) {
    j["ground"] = {{"precision", s.ground->precision},
                   {"recall", s.ground->recall},
                   {"f1", s.ground->f1},
                   {"accuracy", s.ground->accuracy},
                   {"counts",
                    {{"tp", s.ground_counts->tp},
                     {"fp", s.ground_counts->fp},
                     {"fn", s.ground_counts->fn},
                     {"tn", s.ground_counts->tn}}}};
  }
  Json groups = Json::array();
  for (const GroupSummary& g : s.groups) groups.push_back(GroupJson(g, s.protocol));
  j["instances"] = std::move(groups);
  return j;
}

Json ToJson(const std::vector<StageSummary>& runtime) {
  Json list = Json::array();
  for (const StageSummary& s : runtime) {
    list.push_back({{"stage", s.name},
                    {"frames", s.frames},
                    {"median_ms", s.median_ms},
                    {"p95_ms", s.p95_ms},
                    {"median_points_after",
                     s.median_points_after < 0 ? Json(nullptr) : Json(s.median_points_after)}});
  }
  return list;
}

Json ToJson(const MethodResult& r) {
  Json j = {{"method", r.name}};
  j["aggregate"] = r.summary ? ToJson(*r.summary) : Json(nullptr);
  j["runtime"] = ToJson(r.runtime);
  Json frames = Json::array();
  for (const FrameResult& f : r.frames) {
    Json fj = {{"frame", f.frame}};
    if (f.score) {
      fj["points"] = f.score->points;
      fj["counted_points"] = f.score->counted_points;
      fj["score"] = ToJson(Summarise({&*f.score, 1}));
      fj["instances"] = InstancesJson(f.score->instances);
    } else {
      fj["score"] = nullptr;
      fj["note"] = "no ground truth: timing only";
    }
    Json stages = Json::object();
    for (const StageSample& s : f.timing) stages[s.name] = s.ms;
    fj["stages_ms"] = std::move(stages);
    frames.push_back(std::move(fj));
  }
  j["frames"] = std::move(frames);
  return j;
}

Json EvaluationReport(const Dataset& dataset, const std::vector<FrameRef>& frames,
                      const std::vector<MethodResult>& results) {
  Json ids = Json::array();
  for (const FrameRef& f : frames) ids.push_back(f.id);
  Json methods = Json::array();
  for (const MethodResult& r : results) methods.push_back(ToJson(r));
  return {{"protocol", "../shared/METRICS.md (lidarclust eval)"},
          {"dataset", dataset.root.string()},
          {"layout", std::string(LayoutName(dataset.layout))},
          {"frames", std::move(ids)},
          {"methods", std::move(methods)}};
}

}  // namespace lidarclust::eval
