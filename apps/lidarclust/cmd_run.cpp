// `lidarclust run`: the whole pipeline on one scan, a cluster table on stdout, files in --out.
#include <fmt/core.h>

#include <algorithm>

#include "commands.hpp"
#include "config_options.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/pipeline/memory_estimate.hpp"
#include "lidarclust/pipeline/run_outputs.hpp"
#include "lidarclust/viz/run_renders.hpp"
#include "memory_limit.hpp"
#include "report.hpp"
#include "sample.hpp"

namespace lidarclust::cli {
namespace {

struct RunOptions {
  std::string scan;
  std::string out = "lidarclust-out";
  int threads = 0;
  std::uint64_t max_memory = 0;
  std::size_t table_rows = 20;
  bool quiet = false;
  bool render = false;
  ConfigOptions config;
};

int Run(const RunOptions& options) {
  const parallel::ThreadLimit threads(options.threads);
  const PipelineConfig config = BuildConfig(options.config);
  RunInput input;
  input.path = options.scan.empty() ? DefaultSampleScan() : std::filesystem::path(options.scan);
  input.frame = input.path.stem().string();
  CheckMemoryLimit({input.path}, PipelineBytesPerPoint(config), 1, options.max_memory);
  const io::LoadedCloud loaded = io::ReadCloud(input.path);
  if (loaded.cloud.empty()) {
    throw std::runtime_error(input.path.string() + ": the scan holds no finite point");
  }
  const PipelineResult result = RunPipeline(loaded.cloud, config);
  auto written = WriteRunOutputs(options.out, input, loaded, result, config);
  if (options.render) {
    const auto pictures = viz::WriteRunRenders(options.out, input.path, loaded.cloud, result);
    written.insert(written.end(), pictures.begin(), pictures.end());
  }
  if (!options.quiet) {
    PrintRunReport(input, loaded, result, config, options.table_rows);
    fmt::print("\nwrote {} files to {}/\n", written.size(), options.out);
  }
  return 0;
}

}  // namespace

Command AddRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run the whole pipeline on one scan");
  run->footer(
      "Examples:\n"
      "  lidarclust run                          # the built-in KITTI sample (frame 000008)\n"
      "  lidarclust run scan.bin --out result    # a KITTI .bin (also .pcd, .ply)\n"
      "  lidarclust run scan.bin --preset study -k 200 --seed 0\n"
      "  lidarclust run scan.pcd --ground regionwise --cluster euclidean --tolerance 0.5\n"
      "  lidarclust run scan.bin --config my.yaml --set kmeans.num_clusters=50\n"
      "Outputs in --out: <frame>.pred (int32 per input point: -2 ground, -1 none, else the\n"
      "cluster id), clusters.csv, clusters.json, metrics.json, clusters.ply, clusters.pcd;\n"
      "with --render "
      "also 01_raw.png, 02_filtered.png, 03_clusters.png, 04_boxes.png, 05_distances.png,\n"
      "06_zoom.png, points_vs_distance.png and, for a KITTI frame with calib/ and image_2/,\n"
      "07_camera_depth.png and 08_camera_clusters.png.");
  run->add_option("scan", options->scan, "Scan file (.bin, .pcd, .ply); default: the sample");
  run->add_option("-o,--out", options->out, "Output folder")->default_val(options->out);
  run->add_option("--table-rows", options->table_rows, "Cluster rows to print (0: all)")
      ->default_val(options->table_rows);
  run->add_flag("-q,--quiet", options->quiet, "Print nothing on success");
  run->add_flag("--render", options->render,
                "Also write the study's pictures (01_raw.png ... 06_zoom.png, "
                "points_vs_distance.png; camera overlays for a KITTI frame)");
  AddThreadsOption(*run, options->threads);
  AddMaxMemoryOption(*run, options->max_memory);
  AddConfigOptions(*run, options->config);
  return {run, [options] { return Run(*options); }};
}

}  // namespace lidarclust::cli
