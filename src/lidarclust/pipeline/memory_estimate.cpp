#include "lidarclust/pipeline/memory_estimate.hpp"

#include <algorithm>
#include <cstdio>

namespace lidarclust {

std::uint64_t PipelineBytesPerPoint(const PipelineConfig& config) {
  // Kept between stages: labels, the region-of-interest and non-ground index lists, the output
  // labels of the file (4 bytes each).
  std::uint64_t kept = 16;
  // The largest stage. Measured peaks (BENCHMARK.md "Limits") with a margin of about 1.5.
  std::uint64_t stage = 0;
  switch (config.cluster) {
    case ClusterMethod::kEuclidean:
      stage = 48;  // cell keys and order (12), union-find parents (4), point copies (12)
      break;
    case ClusterMethod::kDbscan:
      stage = 64;  // as Euclidean, plus neighbour counts and core flags
      break;
    case ClusterMethod::kKMeans:
      stage = 48;  // standardised points (12), labels, distances, the best run's labels
      break;
    case ClusterMethod::kRangeImage:
      stage = 48;  // the image's cells and the per-point pixel
      break;
  }
  if (config.voxel_enabled) kept += 4;  // voxel of each point
  stage = std::max<std::uint64_t>(stage, 24);  // the voxel grid's keys and sort buffer
  return kept + stage;
}

std::uint64_t MaxPipelineBytesPerPoint() {
  PipelineConfig config;
  config.voxel_enabled = true;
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
