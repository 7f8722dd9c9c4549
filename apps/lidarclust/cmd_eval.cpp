// `lidarclust eval`: scores methods on a dataset with the protocol of ../shared/METRICS.md
// (sections 1, 2, 3 and 5), one table row per method, everything per frame and aggregated as JSON.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "config_options.hpp"
#include "eval_fusion.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/eval/dataset.hpp"
#include "lidarclust/eval/evaluate.hpp"
#include "lidarclust/eval/explain.hpp"
#include "lidarclust/eval/report_json.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/config_file.hpp"
#include "lidarclust/pipeline/config.hpp"
#include "lidarclust/pipeline/memory_estimate.hpp"
#include "memory_limit.hpp"

namespace lidarclust::cli {
namespace {

struct EvalOptions {
  std::string dataset;
  std::vector<std::string> preds;
  std::vector<std::string> methods;
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
  bool no_indices = false;
  int threads = 0;
  std::uint64_t max_memory = 0;
  std::string frames = "all";
  std::string json;
  bool per_frame = false;
  std::string explain;
  FusionEvalOptions fusion;
};

/// The CPU's model name (Linux /proc/cpuinfo), for the runtime figures of METRICS.md 5.
std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      return line.substr(line.find(':') + 2);
    }
  }
  return "unknown";
}

/// A ratio as printed: three decimals, "-" when undefined.
std::string F(double v) { return std::isnan(v) ? std::string("-") : fmt::format("{:.3f}", v); }

/// `NAME=DIR` or `DIR` (named after the folder).
eval::Method PredMethod(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  std::filesystem::path dir = eq == std::string::npos ? spec : spec.substr(eq + 1);
  std::string name =
      eq == std::string::npos ? dir.lexically_normal().filename().string() : spec.substr(0, eq);
  if (name.empty()) name = dir.string();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(dir.string() + ": --pred folder not found");
  }
  return eval::PredDirMethod(std::move(name), std::move(dir));
}

/// The settings every pipeline row shares on top of its own (--set, --no-indices).
PipelineConfig WithCommonSettings(PipelineConfig config, const EvalOptions& o) {
  for (const auto& assignment : o.overrides) config = ApplyConfigOverride(config, assignment);
  if (o.no_indices) config.indices_enabled = false;
  return config;
}

eval::Method NamedMethod(const std::string& name, const EvalOptions& o) {
  if (name == "ground-truth") return eval::GroundTruthMethod();
  const auto presets = PresetNames();
  if (std::find(presets.begin(), presets.end(), name) == presets.end()) {
    throw std::invalid_argument(
        fmt::format("--method: '{}' is neither ground-truth nor a preset ({})", name,
                    fmt::join(presets, ", ")));
  }
  return eval::PipelineMethod(name, WithCommonSettings(PresetConfig(name), o));
}

eval::Method ConfigMethod(const std::string& file, const EvalOptions& o) {
  const PipelineConfig config =
      ApplyConfigJson(PresetConfig(PresetNames().front()), io::ReadConfigFile(file));
  return eval::PipelineMethod(std::filesystem::path(file).stem().string(),
                              WithCommonSettings(config, o));
}

void PrintGround(const std::vector<eval::MethodResult>& results) {
  if (std::none_of(results.begin(), results.end(),
                   [](const auto& r) { return r.summary && r.summary->ground; })) {
    return;
  }
  fmt::print("\nGround segmentation (METRICS.md 1, SemanticKITTI, Patchwork++ protocol)\n");
  fmt::print("{:<24} {:>6} {:>7} {:>7} {:>7} {:>7}\n", "method", "frames", "P", "R", "F1", "acc");
  for (const auto& r : results) {
    if (!r.summary || !r.summary->ground) continue;
    const auto& g = *r.summary->ground;
    fmt::print("{:<24} {:>6} {:>7} {:>7} {:>7} {:>7}\n", r.name, r.summary->frames, F(g.precision),
               F(g.recall), F(g.f1), F(g.accuracy));
  }
}

void PrintInstances(const std::vector<eval::MethodResult>& results) {
  const bool boxes = !results.empty() && results.front().summary &&
                     results.front().summary->protocol == eval::Protocol::kKittiObject;
  fmt::print("\n{}\n", boxes ? "Instances from KITTI 3D boxes (METRICS.md 3, in-image points)"
                             : "Class-agnostic instances (METRICS.md 2, SemanticKITTI)");
  fmt::print(
      "{:<24} {:<10} {:>4} {:>4} {:>4} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} "
      "{:>6} {:>6} {:>6} {:>6} {:>6}",
      "method", "group", "TP", "FP", "FN", "P", "R", "F1", "SQ", "PQ", "R<20", "R<40", "R40+",
      "over", "under", "OSE", "USE", boxes ? "boxIoU" : "");
  fmt::print("{}\n", boxes ? fmt::format(" {:>7}", "dist_m") : "");
  for (const auto& r : results) {
    if (!r.summary) continue;
    for (const auto& g : r.summary->groups) {
      const auto& m = g.metrics;
      fmt::print(
          "{:<24} {:<10} {:>4} {:>4} {:>4} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} "
          "{:>6} {:>6} {:>6} {:>6} {:>6}",
          r.name, g.name, g.counts.tp, g.counts.fp, g.counts.fn, F(m.precision), F(m.recall),
          F(m.f1), F(m.sq), F(m.pq), F(m.recall_by_range[0]), F(m.recall_by_range[1]),
          F(m.recall_by_range[2]), F(m.overseg_rate), F(m.underseg_rate), F(m.ose), F(m.use),
          boxes ? F(g.mean_best_box_iou) : "");
      fmt::print("{}\n", boxes ? fmt::format(" {:>7}", F(g.median_distance_error_m)) : "");
    }
  }
}

void PrintPerFrame(const std::vector<eval::MethodResult>& results) {
  fmt::print("\nPer frame (group all)\n{:<24} {:<12} {:>4} {:>4} {:>4} {:>6} {:>6} {:>7}\n",
             "method", "frame", "TP", "FP", "FN", "F1", "PQ", "groundF1");
  for (const auto& r : results) {
    for (const auto& f : r.frames) {
      if (!f.score) continue;
      const eval::ScoreSummary s = eval::Summarise({&*f.score, 1});
      const auto& g = s.groups.front();
      fmt::print("{:<24} {:<12} {:>4} {:>4} {:>4} {:>6} {:>6} {:>7}\n", r.name, f.frame,
                 g.counts.tp, g.counts.fp, g.counts.fn, F(g.metrics.f1), F(g.metrics.pq),
                 s.ground ? F(s.ground->f1) : "-");
    }
  }
}

void PrintMissed(const std::vector<eval::MethodResult>& results) {
  const std::vector<std::string> lines = eval::MissedInstanceLines(results);
  fmt::print("\nUnmatched instances ({}; --explain's CSV has every instance)\n", lines.size());
  for (const std::string& line : lines) fmt::print("{}\n", line);
}

void PrintRuntime(const std::vector<eval::MethodResult>& results) {
  bool any = false;
  for (const auto& r : results) any = any || !r.runtime.empty();
  if (!any) return;
  fmt::print("\nRuntime per frame (METRICS.md 5, as measured by each method)\n");
  fmt::print("{:<24} {:<14} {:>6} {:>10} {:>10} {:>12}\n", "method", "stage", "frames", "median_ms",
             "p95_ms", "points_after");
  for (const auto& r : results) {
    for (const auto& s : r.runtime) {
      fmt::print("{:<24} {:<14} {:>6} {:>10.2f} {:>10.2f} {:>12}\n", r.name, s.name, s.frames,
                 s.median_ms, s.p95_ms,
                 s.median_points_after < 0 ? "-" : fmt::format("{:.0f}", s.median_points_after));
    }
  }
}

int RunEval(const EvalOptions& o) {
  if (o.preds.empty() && o.methods.empty() && o.configs.empty()) {
    throw std::invalid_argument(
        "eval: give at least one --pred DIR, --method NAME or --config FILE");
  }
  const parallel::ThreadLimit threads(o.threads);
  const eval::FrameSelection selection = eval::ParseFrameSelection(o.frames);
  const eval::Dataset dataset = eval::DiscoverDataset(o.dataset);
  const std::vector<eval::FrameRef> frames = eval::SelectFrames(dataset, selection);
  std::vector<eval::Method> methods;
  for (const auto& spec : o.preds) methods.push_back(PredMethod(spec));
  for (const auto& name : o.methods) methods.push_back(NamedMethod(name, o));
  for (const auto& file : o.configs) methods.push_back(ConfigMethod(file, o));

  std::vector<std::string> unscored;
  for (const auto& f : frames) {
    if (!f.HasGroundTruth()) unscored.push_back(f.id);
  }
  const std::string cpu =
      fmt::format("{}, {} hardware threads", CpuName(), std::thread::hardware_concurrency());
  fmt::print("{} ({}): {} frames, protocol ../shared/METRICS.md; {}\n", dataset.root.string(),
             eval::LayoutName(dataset.layout), frames.size(), cpu);
  if (!unscored.empty()) {
    fmt::print("no ground truth for {} frame(s) ({} .. {}): timing only\n", unscored.size(),
               unscored.front(), unscored.back());
  }
  const auto results = eval::Evaluate(frames, methods);
  const bool scored = std::any_of(results.begin(), results.end(),
                                  [](const auto& r) { return r.summary.has_value(); });
  if (scored) {
    PrintGround(results);
    PrintInstances(results);
    if (o.per_frame) PrintPerFrame(results);
    if (!o.explain.empty()) PrintMissed(results);
  }
  PrintRuntime(results);
  if (!o.json.empty()) {
    io::WriteTextAtomically(o.json, [&] {
      auto report = eval::EvaluationReport(dataset, frames, results);
      report["machine"] = cpu;
      return report.dump(1) + "\n";
    }());
    fmt::print("\nwrote {}\n", o.json);
  }
  if (!o.explain.empty()) {
    io::WriteTextAtomically(o.explain, eval::ExplainCsv(results));
    fmt::print("\nwrote {}\n", o.explain);
  }
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto* sub = app.add_subcommand("eval", "Score methods on a dataset (../shared/METRICS.md)");
  auto o = std::make_shared<EvalOptions>();
  sub->add_option("dataset", o->dataset,
                  "SemanticKITTI (sequences/SS/... or velodyne+labels) or KITTI object "
                  "(velodyne, image_2, calib, label_2) folder")
      ->required();
  sub->add_option("--pred", o->preds,
                  "[NAME=]DIR of <frame>.pred files (raw little-endian int32 per point) made by "
                  "any tool, with optional <frame>.timing.json; repeat for several rows");
  sub->add_option("--method", o->methods,
                  "A pipeline preset (" + fmt::format("{}", fmt::join(PresetNames(), ", ")) +
                      ") or ground-truth (the ceiling); repeat for several rows");
  sub->add_option("--config", o->configs,
                  "YAML/JSON settings over the default preset, one row each (named by the file)")
      ->check(CLI::ExistingFile);
  sub->add_option("--set", o->overrides,
                  "Override a setting of every pipeline row, e.g. --set kmeans.num_clusters=50");
  sub->add_flag("--no-indices", o->no_indices,
                "Skip the internal validation indices in pipeline rows (not scored here)");
  AddThreadsOption(*sub, o->threads);
  sub->add_option("--frames", o->frames, "Frame numbers, e.g. 0-5,8 (default: all)");
  sub->add_option("--json", o->json, "Write every figure, per frame and aggregated, as JSON");
  sub->add_flag("--per-frame", o->per_frame, "Also print F1 and PQ per frame");
  sub->add_option("--explain", o->explain,
                  "Write a CSV with every instance: where its points went (one cluster, several, "
                  "ground, none) and why it was or was not matched; also print the misses");
  sub->footer(
      "Examples:\n"
      "  lidarclust eval ../shared/data/semantickitti/00 --pred pcl=out/pcl --frames 0-1\n"
      "  lidarclust eval ../shared/data/kitti_object --pred out/open3d --method ground-truth "
      "--frames 0-19 --json eval.json\n"
      "  lidarclust eval ../shared/data/kitti_object --method default --config mine.yaml "
      "--no-indices --threads 1\n"
      "  lidarclust eval ../shared/data/kitti_object --method default --frames 0-19 "
      "--explain misses.csv\n"
      "  lidarclust eval ../shared/data/kitti_object --fusion --oracle --detector "
      "../shared/data/models/yolox_nano/yolox_nano.onnx --frames 0-19");
  AddFusionEvalOptions(*sub, o->fusion);
  AddMaxMemoryOption(*sub, o->max_memory);
  sub->callback([o] {
    if (o->max_memory > 0) {
      // Frames are evaluated one at a time.
      std::vector<std::filesystem::path> scans;
      const auto frames = eval::SelectFrames(eval::DiscoverDataset(o->dataset),
                                             eval::ParseFrameSelection(o->frames));
      scans.reserve(frames.size());
      for (const auto& frame : frames) scans.push_back(frame.scan);
      CheckMemoryLimit(scans, MaxPipelineBytesPerPoint(), 1, o->max_memory);
    }
    if (o->fusion.enabled && !o->explain.empty()) {
      throw std::runtime_error("eval: --explain is for the instance protocols, not --fusion");
    }
    if (o->fusion.enabled) {
      RunFusionEval(o->dataset, o->frames, o->json, o->per_frame, o->threads, o->fusion);
    } else {
      RunEval(*o);
    }
  });
}

}  // namespace lidarclust::cli
