// Milliseconds per stage of the camera-constrained clustering (issue 5, METRICS.md section 5)
// over real KITTI object frames: region of interest, ground, frustum, and the clustering of
// the frustum points by the detection-seeded K-means and the four baselines, with label_2
// boxes and with YOLOX-Nano boxes; the detector's forward pass timed apart. Median and 95th
// percentile of wall and process-CPU milliseconds over frames x repeats, on --threads threads
// (TBB and OpenCV). Prints Markdown tables; writes JSON with --json.
//
// Usage: fusion_bench [--data DIR] [--frames 0-19] [--repeats N] [--threads N]
//                     [--model yolox_nano.onnx | --model none] [--json OUT]
#include <fmt/core.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/eval/dataset.hpp"
#include "lidarclust/eval/evaluate.hpp"
#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/fusion/detector.hpp"
#include "lidarclust/fusion/fusion_pipeline.hpp"
#include "lidarclust/io/atomic_file.hpp"

namespace {

using namespace lidarclust;

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double CpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

/// Samples of one (boxes, method, stage).
struct Samples {
  std::vector<double> wall, cpu;
  std::vector<double> points;
};

using Key = std::tuple<std::string, std::string, std::string>;  // boxes, method, stage

void Add(std::map<Key, Samples>& table, std::vector<Key>& order, const Key& key, double wall,
         double cpu, double points) {
  if (!table.contains(key)) order.push_back(key);
  Samples& s = table[key];
  s.wall.push_back(wall);
  s.cpu.push_back(cpu);
  s.points.push_back(points);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path shared(LIDARCLUST_SHARED_DATA_DIR);
  std::filesystem::path data = shared / "kitti_object";
  std::string frames = "0-19";
  std::string model = (shared / "models" / "yolox_nano" / "yolox_nano.onnx").string();
  int repeats = 5;
  int threads = 1;
  std::string json_out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--data") {
      data = value;
    } else if (key == "--frames") {
      frames = value;
    } else if (key == "--repeats") {
      repeats = std::stoi(value);
    } else if (key == "--threads") {
      threads = std::stoi(value);
    } else if (key == "--model") {
      model = value == "none" ? "" : value;
    } else if (key == "--json") {
      json_out = value;
    } else {
      fmt::print(stderr, "fusion_bench: unknown option {}\n", key);
      return 2;
    }
  }
  const lidarclust::parallel::ThreadLimit limit(std::max(1, threads));
  cv::setNumThreads(threads);
  const auto refs =
      eval::SelectFrames(eval::DiscoverDataset(data), eval::ParseFrameSelection(frames));
  std::unique_ptr<fusion::OnnxDetector> detector;
  if (!model.empty()) {
    fusion::DetectorParams p;
    p.model_path = model;
    detector = std::make_unique<fusion::OnnxDetector>(p);
  }
  std::map<Key, Samples> table;
  std::vector<Key> order;
  std::vector<double> frustum_points;
  for (const auto& ref : refs) {
    const eval::LoadedFrame frame = eval::LoadFrame(ref);
    const auto& truth = *frame.boxes;
    const auto camera = fusion::CameraFromKittiObject(truth.calib, truth.image_size);
    std::vector<std::pair<std::string, std::vector<fusion::Detection>>> sources = {
        {"oracle", fusion::DetectionsFromKittiLabels(truth.objects)}};
    if (detector) {
      const cv::Mat image = cv::imread(ref.image.string(), cv::IMREAD_COLOR);
      std::vector<fusion::Detection> found;
      for (int r = 0; r < repeats; ++r) {
        const double cpu0 = CpuMs();
        const auto t0 = std::chrono::steady_clock::now();
        found = detector->Detect(image);
        const double wall =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        Add(table, order, {"yolox", "-", "detector"}, wall, CpuMs() - cpu0,
            static_cast<double>(found.size()));
      }
      sources.emplace_back("yolox", found);
    }
    for (const auto& [name, dets] : sources) {
      for (int r = 0; r < repeats; ++r) {
        fusion::FusionParams params;
        const fusion::FrustumScene scene =
            fusion::PrepareFrustums(frame.scan.cloud, dets, camera, params);
        for (const auto& s : scene.stages) {
          Add(table, order, {name, "-", s.name}, s.ms, s.cpu_ms, static_cast<double>(s.points_out));
        }
        if (name == "oracle" && r == 0) {
          frustum_points.push_back(static_cast<double>(scene.frustums.points.size()));
        }
        for (const fusion::FusionMethod m : fusion::AllFusionMethods()) {
          params.method = m;
          std::vector<StageTiming> stages;
          (void)fusion::ClusterFrustums(frame.scan.cloud, scene.frustums, dets, params, &stages);
          const std::string method(fusion::FusionMethodName(m));
          double wall = scene.stages.back().ms, cpu = scene.stages.back().cpu_ms;  // frustum
          for (const auto& s : stages) {
            Add(table, order, {name, method, s.name}, s.ms, s.cpu_ms,
                static_cast<double>(s.points_out));
            wall += s.ms;
            cpu += s.cpu_ms;
          }
          Add(table, order, {name, method, "fusion total"}, wall, cpu, 0.0);
        }
      }
    }
  }
  fmt::print(
      "fusion_bench: {} frames x {} repeats of {}, {} thread(s); frustum points per frame "
      "(label_2 boxes): median {:.0f}, max {:.0f}\n\n",
      refs.size(), repeats, data.string(), threads, Percentile(frustum_points, 0.5),
      Percentile(frustum_points, 1.0));
  fmt::print("| boxes | method | stage | median ms | p95 ms | median CPU ms | p95 CPU ms |\n");
  fmt::print("|---|---|---|---:|---:|---:|---:|\n");
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const Key& key : order) {
    const Samples& s = table[key];
    const auto& [boxes, method, stage] = key;
    fmt::print("| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", boxes, method, stage,
               Percentile(s.wall, 0.5), Percentile(s.wall, 0.95), Percentile(s.cpu, 0.5),
               Percentile(s.cpu, 0.95));
    rows.push_back({{"boxes", boxes},
                    {"method", method},
                    {"stage", stage},
                    {"samples", s.wall.size()},
                    {"median_ms", Percentile(s.wall, 0.5)},
                    {"p95_ms", Percentile(s.wall, 0.95)},
                    {"median_cpu_ms", Percentile(s.cpu, 0.5)},
                    {"p95_cpu_ms", Percentile(s.cpu, 0.95)},
                    {"median_points_after", Percentile(s.points, 0.5)}});
  }
  if (!json_out.empty()) {
    io::WriteTextAtomically(
        json_out,
        nlohmann::ordered_json{
            {"frames", frames}, {"repeats", repeats}, {"threads", threads}, {"rows", rows}}
                .dump(1) +
            "\n");
  }
  return 0;
}
