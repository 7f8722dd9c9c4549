// Per-stage milliseconds of the pipeline over real KITTI scans (METRICS.md section 5):
// median and 95th percentile per stage over frames x repeats, with the point count after each
// stage, for each thread count asked. Prints a Markdown table and writes JSON.
//
// Usage: pipeline_bench [--data DIR] [--frames 000000-000019] [--repeats N] [--threads 1,2]
//                       [--preset NAME] [--set key=value]... [--json OUT]
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/pipeline/config.hpp"
#include "lidarclust/pipeline/pipeline.hpp"

namespace {

using lidarclust::PipelineConfig;

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::vector<int> ParseList(const std::string& text) {
  std::vector<int> values;
  std::size_t start = 0;
  while (start < text.size()) {
    const auto comma = text.find(',', start);
    values.push_back(std::stoi(text.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path data = std::filesystem::path(LIDARCLUST_SHARED_DATA_DIR) / "kitti_object";
  int first = 0;
  int last = 19;
  int repeats = 5;
  std::vector<int> thread_counts = {1, 2};
  std::string preset = "default";
  std::vector<std::string> overrides;
  std::string json_out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--data")
      data = value;
    else if (key == "--frames") {
      const auto dash = value.find('-');
      first = std::stoi(value.substr(0, dash));
      last = dash == std::string::npos ? first : std::stoi(value.substr(dash + 1));
    } else if (key == "--repeats")
      repeats = std::stoi(value);
    else if (key == "--threads")
      thread_counts = ParseList(value);
    else if (key == "--preset")
      preset = value;
    else if (key == "--set")
      overrides.push_back(value);
    else if (key == "--json")
      json_out = value;
    else {
      fmt::print(stderr, "pipeline_bench: unknown option {}\n", key);
      return 2;
    }
  }
  PipelineConfig config = lidarclust::PresetConfig(preset);
  for (const auto& o : overrides) config = lidarclust::ApplyConfigOverride(config, o);

  std::vector<lidarclust::PointCloud> scans;
  std::vector<double> load_ms;
  for (int f = first; f <= last; ++f) {
    const auto path = data / "velodyne" / fmt::format("{:06d}.bin", f);
    if (!std::filesystem::exists(path)) continue;
    // Warm loads, like the pipeline's stages: one untimed load brings the file into the page
    // cache, then `repeats` timed ones (a cold first read times the disk, not the reader).
    auto loaded = lidarclust::io::ReadKittiBin(path);
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      loaded = lidarclust::io::ReadKittiBin(path);
      load_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    scans.push_back(std::move(loaded.cloud));
  }
  fmt::print("{} scans from {}, preset {}, {} repeats\n", scans.size(), data.string(), preset,
             repeats);
  fmt::print("load: {} warm loads of each scan (after one untimed load), as the stages\n\n",
             repeats);
  nlohmann::json report = {{"preset", preset},
                           {"frames", scans.size()},
                           {"repeats", repeats},
                           {"config", lidarclust::ConfigToJson(config)}};
  for (const int threads : thread_counts) {
    const lidarclust::parallel::ThreadLimit control(threads);
    std::map<std::string, std::vector<double>> ms;
    std::map<std::string, std::vector<double>> cpu;
    std::map<std::string, std::vector<double>> points;
    std::vector<std::string> order = {"load"};
    ms["load"] = load_ms;
    for (const auto& scan : scans) {
      for (int r = 0; r < repeats; ++r) {
        const auto result = lidarclust::RunPipeline(scan, config);
        double total = 0.0;
        double total_cpu = 0.0;
        for (const auto& stage : result.stages) {
          if (std::find(order.begin(), order.end(), stage.name) == order.end()) {
            order.push_back(stage.name);
          }
          ms[stage.name].push_back(stage.ms);
          cpu[stage.name].push_back(stage.cpu_ms);
          points[stage.name].push_back(static_cast<double>(stage.points_out));
          total += stage.ms;
          total_cpu += stage.cpu_ms;
        }
        ms["total (no load)"].push_back(total);
        cpu["total (no load)"].push_back(total_cpu);
      }
    }
    order.push_back("total (no load)");
    fmt::print(
        "threads = {}\n\n| stage | median ms | p95 ms | median CPU ms | points out (median) |\n"
        "|---|---|---|---|---|\n",
        threads);
    nlohmann::json stages = nlohmann::json::array();
    for (const auto& name : order) {
      const double median = Percentile(ms[name], 0.5);
      const double p95 = Percentile(ms[name], 0.95);
      const double pts = Percentile(points[name], 0.5);
      const double cpu_median = Percentile(cpu[name], 0.5);
      fmt::print("| {} | {:.2f} | {:.2f} | {} | {} |\n", name, median, p95,
                 cpu[name].empty() ? std::string("-") : fmt::format("{:.2f}", cpu_median),
                 points[name].empty() ? std::string("-") : fmt::format("{:.0f}", pts));
      stages.push_back({{"stage", name},
                        {"median_ms", median},
                        {"p95_ms", p95},
                        {"median_cpu_ms", cpu_median},
                        {"points_out_median", pts}});
    }
    fmt::print("\n");
    report["threads_" + std::to_string(threads)] = stages;
  }
  if (!json_out.empty()) std::ofstream(json_out) << report.dump(2) << "\n";
  return 0;
}
