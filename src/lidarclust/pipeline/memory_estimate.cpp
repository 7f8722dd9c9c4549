#include "lidarclust/pipeline/memory_estimate.hpp"

#include <algorithm>
#include <cstdio>

namespace lidarclust {

std::uint64_t PipelineBytesPerPoint(const PipelineConfig& config) {
  // Measured peak resident bytes per point above the loaded cloud (BENCHMARK.md "Limits":
  // `lidarclust run` on a 9.8-million-point scan), times about 1.25, rounded up to 16.
  std::uint64_t bytes = 0;
  switch (config.cluster) {
    case ClusterMethod::kEuclidean:
      // measured 65 with the default preset (2026-12-15 evening: the growing tolerance's band
      // grids until labelling, the remnant and fragment stages, the boxes' point groups), about
      // 71 since it keeps every point's range for the band linkers (9.8 M points: peak
      // 892 -> 947 MB, the estimate 1,238 MB)
      bytes = 96;
      break;
    case ClusterMethod::kDbscan:  // measured 51
      bytes = 64;
      break;
    case ClusterMethod::kKMeans:
      bytes = 80;  // measured 60 (study preset): standardised copies, labels, distances
      break;
    case ClusterMethod::kRangeImage:
      bytes = 48;  // measured 30 (with the range-image ground)
      break;
  }
  // The validation indices copy the clustered points and build a k-d tree (measured 55).
  if (config.indices_enabled) bytes += 72;
  return bytes;
}

std::uint64_t MaxPipelineBytesPerPoint() {
  PipelineConfig config;
  config.indices_enabled = true;
  std::uint64_t most = 0;
  for (const ClusterMethod method : {ClusterMethod::kKMeans, ClusterMethod::kEuclidean,
                                     ClusterMethod::kDbscan, ClusterMethod::kRangeImage}) {
    config.cluster = method;
    most = std::max(most, PipelineBytesPerPoint(config));
  }
  return most;
}

std::uint64_t EstimatePeakBytes(const io::CloudFileSize& size,
                                std::uint64_t working_bytes_per_point) {
  const std::uint64_t per_point =
      kLoadedBytesPerPoint + (size.has_labels ? 4 : 0) + (size.has_colors ? 3 : 0);
  const std::uint64_t cloud = size.points * per_point;
  const std::uint64_t load = size.file_bytes + size.decoded_bytes + cloud;
  const std::uint64_t work = cloud + size.points * working_bytes_per_point;
  return kBaseBytes + std::max(load, work);
}

std::string FormatBytes(std::uint64_t bytes) {
  constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  auto value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 5) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof(text), unit == 0 ? "%.0f %s" : "%.1f %s", value, kUnits[unit]);
  return text;
}

}  // namespace lidarclust
