// `lidarclust view`: one self-contained HTML file (three.js embedded, works offline) showing a
// scan and its clusters in 3D: from a scan (the pipeline runs first) or a `run` output folder.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "config_options.hpp"
#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/pipeline/pipeline.hpp"
#include "lidarclust/viz/html_viewer.hpp"
#include "sample.hpp"

namespace lidarclust::cli {
namespace {

struct ViewOptions {
  std::string input;
  std::string html;
  bool quiet = false;
  ConfigOptions config;
};

/// The frame name a `run` folder's metrics.json records, else the folder's name.
std::string FrameOfRunFolder(const std::filesystem::path& dir) {
  std::ifstream in(dir / "metrics.json");
  if (in) {
    const nlohmann::json metrics = nlohmann::json::parse(in, nullptr, false);
    if (metrics.is_object() && metrics.contains("frame") && metrics["frame"].is_string()) {
      return metrics["frame"].get<std::string>();
    }
  }
  const auto normal = std::filesystem::absolute(dir).lexically_normal();
  return (normal.has_filename() ? normal : normal.parent_path()).filename().string();
}

int View(const ViewOptions& options) {
  const std::filesystem::path input =
      options.input.empty() ? DefaultSampleScan() : std::filesystem::path(options.input);
  viz::ViewerOptions viewer;
  std::filesystem::path html;
  io::LoadedCloud loaded;
  Labels labels;
  std::vector<ClusterInfo> clusters;
  if (std::filesystem::is_directory(input)) {
    // A `lidarclust run` folder: its clusters.ply holds the points with their labels.
    const auto ply = input / "clusters.ply";
    if (!std::filesystem::exists(ply)) {
      throw std::runtime_error(input.string() +
                               ": no clusters.ply (not a `lidarclust run` folder)");
    }
    loaded = io::ReadCloud(ply);
    if (loaded.labels.size() != loaded.cloud.size()) {
      throw std::runtime_error(ply.string() + ": no label field");
    }
    labels = loaded.labels;
    clusters = SummarizeClusters(loaded.cloud, labels);
    viewer.title = "lidarclust: " + FrameOfRunFolder(input);
    html = input / "viewer.html";
  } else {
    loaded = io::ReadCloud(input);
    if (loaded.cloud.empty()) {
      throw std::runtime_error(input.string() + ": the scan holds no finite point");
    }
    PipelineResult result = RunPipeline(loaded.cloud, BuildConfig(options.config));
    labels = std::move(result.labels);
    clusters = std::move(result.clusters);
    viewer.title = "lidarclust: " + input.stem().string();
    html = input.stem().string() + ".html";
  }
  if (!options.html.empty()) html = options.html;
  viz::WriteViewerHtml(html, loaded.cloud, labels, clusters, viewer);
  if (!options.quiet) {
    fmt::print("wrote {} ({} points, {} clusters): open it in a browser\n", html.string(),
               loaded.cloud.size(), clusters.size());
  }
  return 0;
}

}  // namespace

Command AddViewCommand(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand("view", "Write an interactive 3D viewer as one HTML file");
  view->footer(
      "Examples:\n"
      "  lidarclust view                          # the built-in sample -> 000008.html\n"
      "  lidarclust view scan.bin --html scan.html --preset study\n"
      "  lidarclust run scan.bin --out result && lidarclust view result   # result/viewer.html\n"
      "The file works offline (three.js is embedded): points by cluster, height, reflectance\n"
      "or ground; boxes, centre lines; click a table row to fly to a cluster.");
  view->add_option("input", options->input,
                   "A scan (.bin, .pcd, .ply; the pipeline runs on it) or a `lidarclust run` "
                   "output folder; default: the sample");
  view->add_option("--html", options->html,
                   "Output file (default: <scan stem>.html, or <folder>/viewer.html)");
  view->add_flag("-q,--quiet", options->quiet, "Print nothing on success");
  AddConfigOptions(*view, options->config);
  return {view, [options] { return View(*options); }};
}

}  // namespace lidarclust::cli
