#include "eval_fusion.hpp"

#include <fmt/core.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/eval/dataset.hpp"
#include "lidarclust/eval/evaluate.hpp"
#include "lidarclust/eval/fusion_metrics.hpp"
#include "lidarclust/eval/report_json.hpp"
#include "lidarclust/eval/runtime.hpp"
#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/fusion/detector.hpp"
#include "lidarclust/fusion/fusion_pipeline.hpp"
#include "lidarclust/io/atomic_file.hpp"

namespace lidarclust::cli {
namespace {

std::string F(double v) { return std::isnan(v) ? std::string("-") : fmt::format("{:.3f}", v); }

/// One row of the table: a box source and a method, over every frame.
struct Row {
  std::string source;
  fusion::FusionMethod method;
  std::vector<eval::FusionTally> tallies;
  std::vector<eval::FrameTiming> timings;
  std::vector<std::string> frames;
};

eval::FrameTiming ToSamples(const std::vector<StageTiming>& stages) {
  eval::FrameTiming t;
  for (const StageTiming& s : stages) {
    t.push_back({s.name, s.ms, static_cast<std::int64_t>(s.points_out)});
  }
  return t;
}

GroundMethod ParseGround(const std::string& name) {
  if (name == "regionwise") return GroundMethod::kRegionwise;
  if (name == "msac") return GroundMethod::kMsac;
  if (name == "ransac") return GroundMethod::kRansac;
  throw std::invalid_argument("--fusion-ground: '" + name +
                              "' is unknown (known: regionwise, msac, ransac)");
}

void PrintAccuracy(const std::vector<Row>& rows) {
  fmt::print("\nImage-constrained clustering (METRICS.md 4): one cluster per detection\n");
  fmt::print("{:<8} {:<14} {:<10} {:>5} {:>5} {:>7} {:>7} {:>7} {:>8} {:>6} {:>7}\n", "boxes",
             "method", "group", "dets", "false", "ignored", "counted", "correct", "accuracy",
             "inst", "recall");
  for (const Row& r : rows) {
    for (const auto& g : eval::SummariseFusion(r.tallies)) {
      const auto& c = g.counts;
      fmt::print("{:<8} {:<14} {:<10} {:>5} {:>5} {:>7} {:>7} {:>7} {:>8} {:>6} {:>7}\n", r.source,
                 fusion::FusionMethodName(r.method), g.group, c.detections, c.false_detections,
                 c.ignored, c.detections - c.ignored, c.correct, F(g.accuracy), c.instances,
                 F(g.association_recall));
    }
  }
}

void PrintPerFrame(const std::vector<Row>& rows) {
  fmt::print("\nPer frame (group all): correct / counted\n{:<8} {:<14}", "boxes", "method");
  if (rows.empty()) return;
  for (const auto& f : rows.front().frames) fmt::print(" {:>7}", f);
  fmt::print("\n");
  for (const Row& r : rows) {
    fmt::print("{:<8} {:<14}", r.source, fusion::FusionMethodName(r.method));
    for (const auto& t : r.tallies) {
      const eval::FusionCounts c = eval::CountFusion(t, nullptr);
      fmt::print(" {:>7}", fmt::format("{}/{}", c.correct, c.detections - c.ignored));
    }
    fmt::print("\n");
  }
}

void PrintRuntime(const std::vector<Row>& rows) {
  fmt::print("\nRuntime per frame (wall ms; the detector's forward pass is its own stage)\n");
  fmt::print("{:<8} {:<14} {:<10} {:>10} {:>10} {:>12}\n", "boxes", "method", "stage", "median_ms",
             "p95_ms", "points_after");
  for (const Row& r : rows) {
    for (const auto& s : eval::SummariseRuntime(r.timings)) {
      fmt::print("{:<8} {:<14} {:<10} {:>10.2f} {:>10.2f} {:>12.0f}\n", r.source,
                 fusion::FusionMethodName(r.method), s.name, s.median_ms, s.p95_ms,
                 s.median_points_after);
    }
  }
}

nlohmann::ordered_json RowsJson(const std::vector<Row>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Row& r : rows) {
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    for (std::size_t f = 0; f < r.frames.size(); ++f) {
      const eval::FusionCounts c = eval::CountFusion(r.tallies[f], nullptr);
      frames.push_back({{"frame", r.frames[f]},
                        {"counted", c.detections - c.ignored},
                        {"correct", c.correct},
                        {"false_detections", c.false_detections},
                        {"ignored", c.ignored}});
    }
    out.push_back({{"boxes", r.source},
                   {"method", std::string(fusion::FusionMethodName(r.method))},
                   {"groups", eval::ToJson(eval::SummariseFusion(r.tallies))},
                   {"runtime", eval::ToJson(eval::SummariseRuntime(r.timings))},
                   {"frames", frames}});
  }
  return out;
}

}  // namespace

void AddFusionEvalOptions(CLI::App& eval, FusionEvalOptions& o) {
  eval.add_flag("--fusion", o.enabled,
                "METRICS.md 4 on KITTI object frames: one cluster per 2D detection");
  eval.add_flag("--oracle", o.oracle, "--fusion: the label_2 2D boxes as detections");
  eval.add_flag("--oracle-3d", o.oracle_3d,
                "--fusion: the image rectangles of the label_2 3D boxes as detections (for "
                "datasets without 2D boxes)");
  eval.add_option("--detector", o.detector, "--fusion: an ONNX detector (YOLOX, YOLOv5)");
  eval.add_option("--layout", o.layout, "--fusion: detector layout, yolox or yolov5")
      ->default_val(o.layout);
  eval.add_option("--score", o.score, "--fusion: detector score threshold")->default_val(o.score);
  eval.add_option("--fusion-method", o.methods,
                  "--fusion: methods (default: seeded-kmeans and the four baselines)");
  eval.add_option("--fusion-ground", o.ground, "--fusion: regionwise, msac or ransac")
      ->default_val(o.ground);
}

int RunFusionEval(const std::string& dataset_dir, const std::string& frame_list,
                  const std::string& json, bool per_frame, int threads,
                  const FusionEvalOptions& o) {
  const parallel::ThreadLimit limit(threads);
  if (threads > 0) cv::setNumThreads(threads);
  const eval::Dataset dataset = eval::DiscoverDataset(dataset_dir);
  if (dataset.layout != eval::DatasetLayout::kKittiObject) {
    throw std::invalid_argument("eval --fusion: " + dataset_dir +
                                " is not a KITTI object folder (velodyne, image_2, calib, "
                                "label_2)");
  }
  const auto frames = eval::SelectFrames(dataset, eval::ParseFrameSelection(frame_list));
  std::vector<fusion::FusionMethod> methods;
  for (const auto& m : o.methods) methods.push_back(fusion::ParseFusionMethod(m));
  if (methods.empty()) methods = fusion::AllFusionMethods();
  std::vector<std::string> sources;
  if (o.oracle || (o.detector.empty() && !o.oracle_3d)) sources.emplace_back("oracle");
  if (o.oracle_3d) sources.emplace_back("oracle3d");
  std::unique_ptr<fusion::OnnxDetector> detector;
  if (!o.detector.empty()) {
    fusion::DetectorParams p;
    p.model_path = o.detector;
    p.layout = fusion::ParseDetectorLayout(o.layout);
    p.score_threshold = o.score;
    detector = std::make_unique<fusion::OnnxDetector>(p);
    sources.emplace_back(o.layout);
  }
  fusion::FusionParams params;
  params.ground = ParseGround(o.ground);
  std::vector<Row> rows;
  for (const auto& s : sources) {
    for (const auto m : methods) rows.push_back({s, m, {}, {}, {}});
  }
  fmt::print("{} (kitti-object): {} frames, protocol ../shared/METRICS.md section 4\n",
             dataset.root.string(), frames.size());
  for (const eval::FrameRef& ref : frames) {
    if (ref.label_2.empty()) continue;
    const eval::LoadedFrame frame = eval::LoadFrame(ref);
    const eval::KittiObjectTruth& truth = *frame.boxes;
    const fusion::CameraModel camera = fusion::CameraFromKittiObject(truth.calib, truth.image_size);
    for (std::size_t s = 0; s < sources.size(); ++s) {
      std::vector<fusion::Detection> detections;
      std::optional<double> detector_ms;
      if (sources[s] == "oracle") {
        detections = fusion::DetectionsFromKittiLabels(truth.objects);
      } else if (sources[s] == "oracle3d") {
        detections =
            fusion::DetectionsFromProjectedBoxes(truth.objects, truth.calib.P2, truth.image_size);
      } else {
        const cv::Mat image = cv::imread(ref.image.string(), cv::IMREAD_COLOR);
        if (image.empty()) throw std::runtime_error(ref.image.string() + ": cannot read");
        const auto start = std::chrono::steady_clock::now();
        detections = detector->Detect(image);
        detector_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
      }
      std::vector<eval::Detection> scored;
      scored.reserve(detections.size());
      for (const auto& d : detections) {
        scored.push_back({d.box, eval::KittiClassOfDetectorClass(d.class_name)});
      }
      const fusion::FrustumScene scene =
          fusion::PrepareFrustums(frame.scan.cloud, detections, camera, params);
      for (Row& row : rows) {
        if (row.source != sources[s]) continue;
        fusion::FusionParams p = params;
        p.method = row.method;
        std::vector<StageTiming> stages = scene.stages;
        if (detector_ms)
          stages.insert(stages.begin(), {"detector", *detector_ms, 0.0, detections.size()});
        const Labels labels = fusion::CloudLabels(
            frame.scan.cloud.size(), scene,
            fusion::ClusterFrustums(frame.scan.cloud, scene.frustums, detections, p, &stages));
        row.tallies.push_back(eval::ScoreFusionFrame(labels, frame.scan.cloud, truth.calib,
                                                     truth.objects, truth.image_size, scored));
        row.timings.push_back(ToSamples(stages));
        row.frames.push_back(ref.id);
      }
    }
  }
  PrintAccuracy(rows);
  if (per_frame) PrintPerFrame(rows);
  PrintRuntime(rows);
  if (!json.empty()) {
    const nlohmann::ordered_json report = {{"protocol", "../shared/METRICS.md section 4"},
                                           {"dataset", dataset.root.string()},
                                           {"ground", o.ground},
                                           {"rows", RowsJson(rows)}};
    io::WriteTextAtomically(json, report.dump(1) + "\n");
    fmt::print("\nwrote {}\n", json);
  }
  return 0;
}

}  // namespace lidarclust::cli
