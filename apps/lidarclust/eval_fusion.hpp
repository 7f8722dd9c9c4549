#pragma once
// `lidarclust eval DATASET --fusion`: METRICS.md section 4 on KITTI object frames, the
// detection-seeded K-means and the four baselines side by side, with oracle (label_2) boxes
// and / or a detector's boxes, and per-stage milliseconds (detector apart).

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace lidarclust::cli {

/// The options of the fusion mode of `lidarclust eval`.
struct FusionEvalOptions {
  bool enabled = false;
  bool oracle = false;
  bool oracle_3d = false;
  std::string detector;
  std::string layout = "yolox";
  float score = 0.3F;
  std::vector<std::string> methods;
  std::string ground = "regionwise";
};

/// Adds --fusion, --oracle, --oracle-3d, --detector, --layout, --score, --fusion-method,
/// --fusion-ground.
void AddFusionEvalOptions(CLI::App& eval, FusionEvalOptions& options);

/// Runs the fusion evaluation on `threads` threads (0: all; TBB and OpenCV) and prints its
/// tables; writes `json` when not empty.
int RunFusionEval(const std::string& dataset, const std::string& frames, const std::string& json,
                  bool per_frame, int threads, const FusionEvalOptions& options);

}  // namespace lidarclust::cli
