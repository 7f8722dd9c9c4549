#pragma once
/// Times consecutive stages of one run: wall and process CPU milliseconds per stage.

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "lidarclust/pipeline/pipeline.hpp"  // StageTiming

namespace lidarclust {

/// A lap timer: each Lap closes the stage that began at the previous Lap (or at construction).
class StageClock {
 public:
  /// Appends one StageTiming per Lap to `out`; nullptr: times nothing is kept of.
  explicit StageClock(std::vector<StageTiming>* out);
  /// Closes the current stage under `name` with `points_out` points handed on.
  void Lap(std::string name, std::size_t points_out);

 private:
  std::vector<StageTiming>* out_;
  std::chrono::steady_clock::time_point start_;
  double cpu_start_ms_ = 0.0;
};

}  // namespace lidarclust
