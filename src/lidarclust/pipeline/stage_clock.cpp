#include "lidarclust/pipeline/stage_clock.hpp"

#include <ctime>
#include <utility>

namespace lidarclust {
namespace {

double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace

StageClock::StageClock(std::vector<StageTiming>* out)
    : out_(out), start_(std::chrono::steady_clock::now()), cpu_start_ms_(ProcessCpuMs()) {}

void StageClock::Lap(std::string name, std::size_t points_out) {
  const auto now = std::chrono::steady_clock::now();
  const double cpu_now = ProcessCpuMs();
  if (out_ != nullptr) {
    out_->push_back({std::move(name),
                     std::chrono::duration<double, std::milli>(now - start_).count(),
                     cpu_now - cpu_start_ms_, points_out});
  }
  start_ = now;
  cpu_start_ms_ = cpu_now;
}

}  // namespace lidarclust
