// `lidarclust batch`: the pipeline on every scan of a folder or dataset, frames in parallel,
// resumable (done markers), splittable into shards for cluster schedulers; progress on stderr.
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "commands.hpp"
#include "config_options.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/eval/batch.hpp"
#include "lidarclust/eval/report_json.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/pipeline/memory_estimate.hpp"
#include "lidarclust/pipeline/run_outputs.hpp"
#include "memory_limit.hpp"

namespace lidarclust::cli {
namespace {

struct BatchOptions {
  std::string input;
  std::string out;
  std::string shard = "0/1";
  std::string frames = "all";
  int threads = 0;
  std::uint64_t max_memory = 0;
  bool no_progress = false;
  ConfigOptions config;
};

/// The pipeline as a batch processor: `<id>.pred`, the cluster table (CSV and JSON) and the
/// metrics (indices, point counts, milliseconds per stage) of every frame.
eval::FrameProcessor PipelineProcessor(const PipelineConfig& config) {
  return [config](const eval::LoadedFrame& frame) {
    const PipelineResult result = RunPipeline(frame.scan.cloud, config);
    const RunInput input{frame.ref.scan, frame.ref.id};
    eval::FrameOutputs out;
    out.file_labels = LabelsForFile(frame.scan, result.labels);
    out.files = {{"clusters.csv", ClustersCsv(result)},
                 {"clusters.json", ClustersJson(result).dump(1) + "\n"},
                 {"metrics.json", MetricsJson(input, frame.scan, result, config).dump(1) + "\n"}};
    out.timing.push_back(
        {"load", frame.load_ms, static_cast<std::int64_t>(frame.scan.cloud.size())});
    for (const StageTiming& s : result.stages) {
      out.timing.push_back({s.name, s.ms, static_cast<std::int64_t>(s.points_out)});
    }
    return out;
  };
}

/// Progress on stderr: redrawn in place on a terminal, else one line every 5 s and at the end.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1) {}
  void operator()(const eval::BatchProgress& p) {
    if (!enabled_) return;
    const bool last = p.finished + p.skipped == p.total;
    const auto now = std::chrono::steady_clock::now();
    if (tty_) {
      fmt::print(stderr, "\r{}{}", eval::FormatProgress(p), last ? "\n" : "");
    } else if (last || now - last_line_ >= std::chrono::seconds(5)) {
      fmt::print(stderr, "{}\n", eval::FormatProgress(p));
      last_line_ = now;
    }
  }

 private:
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point last_line_{};
};

int RunBatchCommand(const BatchOptions& o) {
  const eval::Shard shard = eval::ParseShard(o.shard);
  const PipelineConfig config = BuildConfig(o.config);
  const parallel::ThreadLimit limit(o.threads);
  const eval::Dataset dataset = eval::DiscoverDataset(o.input);
  const auto selected = eval::SelectFrames(dataset, eval::ParseFrameSelection(o.frames));
  const auto frames = eval::ShardFrames(selected, shard);
  if (o.max_memory > 0) {
    // Frames run in parallel, one per thread: that many clouds are held at once.
    std::vector<std::filesystem::path> scans;
    scans.reserve(frames.size());
    for (const auto& frame : frames) scans.push_back(frame.scan);
    const auto at_once = o.threads > 0 ? static_cast<std::size_t>(o.threads)
                                       : std::max(1U, std::thread::hardware_concurrency());
    CheckMemoryLimit(scans, PipelineBytesPerPoint(config), at_once, o.max_memory);
  }
  if (!o.no_progress) {
    fmt::print(stderr, "{}: {} frames, shard {}/{}: {} frames into {}\n", o.input, selected.size(),
               shard.index, shard.count, frames.size(), o.out);
  }
  ProgressPrinter progress(!o.no_progress);
  const eval::BatchReport report =
      eval::RunBatch(frames, PipelineProcessor(config), {o.out, o.threads},
                     [&](const eval::BatchProgress& p) { progress(p); });

  nlohmann::ordered_json failed = nlohmann::ordered_json::array();
  for (const auto& [frame, error] : report.failed)
    failed.push_back({{"frame", frame}, {"error", error}});
  const nlohmann::ordered_json summary = {{"input", o.input},
                                          {"layout", std::string(eval::LayoutName(dataset.layout))},
                                          {"shard", fmt::format("{}/{}", shard.index, shard.count)},
                                          {"frames", frames.size()},
                                          {"written", report.written},
                                          {"skipped", report.skipped},
                                          {"failed", failed},
                                          {"wall_s", report.wall_s},
                                          {"runtime", eval::ToJson(report.runtime)},
                                          {"config", ConfigToJson(config)}};
  const std::string name =
      shard.count == 1 ? std::string("summary.json")
                       : fmt::format("summary.shard-{}-of-{}.json", shard.index, shard.count);
  io::WriteTextAtomically(std::filesystem::path(o.out) / name, summary.dump(1) + "\n");
  fmt::print("{} written, {} already done, {} failed in {:.1f} s; summary in {}/{}\n",
             report.written.size(), report.skipped.size(), report.failed.size(), report.wall_s,
             o.out, name);
  if (!report.failed.empty()) {
    throw std::runtime_error(
        fmt::format("{} of {} frames failed (first: {}: {})", report.failed.size(), frames.size(),
                    report.failed.front().first, report.failed.front().second));
  }
  return 0;
}

}  // namespace

Command AddBatchCommand(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* sub = app.add_subcommand("batch", "Run the pipeline on every scan of a folder");
  sub->add_option("input", o->input,
                  "Folder of .bin scans, or a dataset (sequences/SS/velodyne, velodyne/)")
      ->required();
  sub->add_option("-o,--out", o->out,
                  "Output folder (per frame: .pred, .clusters.csv/.json, "
                  ".metrics.json, .timing.json, .done)")
      ->required();
  sub->add_option("--shard", o->shard, "Process every N-th frame from I (I/N, 0-based)")
      ->default_val(o->shard);
  sub->add_option("--frames", o->frames, "Frame numbers, e.g. 0-99 (default: all)");
  sub->add_flag("--no-progress", o->no_progress, "No progress line on stderr");
  AddThreadsOption(*sub, o->threads);
  AddMaxMemoryOption(*sub, o->max_memory);
  AddConfigOptions(*sub, o->config);
  sub->footer(
      "Frames with a .done marker are skipped, so a killed run is resumed by running it again.\n"
      "Examples:\n"
      "  lidarclust batch dataset/sequences/00 --out out/00 --threads 8\n"
      "  lidarclust batch scans/ --out out --preset study --no-indices\n"
      "Slurm job array (8 shards sharing one output folder):\n"
      "  #SBATCH --array=0-7\n"
      "  lidarclust batch /data/kitti --out /shared/out --shard ${SLURM_ARRAY_TASK_ID}/8 \\\n"
      "      --threads ${SLURM_CPUS_PER_TASK}\n"
      "Kubernetes indexed Job (completions: 8): --shard ${JOB_COMPLETION_INDEX}/8");
  return {sub, [o] { return RunBatchCommand(*o); }};
}

}  // namespace lidarclust::cli
