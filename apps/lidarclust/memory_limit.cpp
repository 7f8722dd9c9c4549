#include "memory_limit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "lidarclust/io/cloud_size.hpp"
#include "lidarclust/pipeline/memory_estimate.hpp"

namespace lidarclust::cli {

void AddMaxMemoryOption(CLI::App& command, std::uint64_t& limit) {
  command
      .add_option("--max-memory", limit,
                  "Refuse before loading when the estimated peak memory is above this "
                  "(e.g. 4G, 512M; 0: no limit)")
      ->transform(CLI::AsSizeValue(false))
      ->default_val(0);
}

void CheckMemoryLimit(const std::vector<std::filesystem::path>& scans,
                      std::uint64_t working_bytes_per_point, std::size_t concurrent,
                      std::uint64_t limit) {
  if (limit == 0 || scans.empty()) return;
  std::uint64_t largest = 0;
  std::uint64_t largest_points = 0;
  const std::filesystem::path* largest_scan = &scans.front();
  for (const auto& scan : scans) {
    const io::CloudFileSize size = io::PeekCloudFileSize(scan);
    const std::uint64_t bytes = EstimatePeakBytes(size, working_bytes_per_point);
    if (bytes > largest) {
      largest = bytes;
      largest_points = size.points;
      largest_scan = &scan;
    }
  }
  const std::uint64_t at_once = std::clamp<std::uint64_t>(concurrent, 1, scans.size());
  const std::uint64_t needed = largest * at_once;
  if (needed <= limit) return;
  const std::string frames =
      at_once > 1 ? fmt::format(" ({} frames at once: lower --threads)", at_once) : "";
  throw std::runtime_error(fmt::format(
      "{}: needs about {} for {} points{}, above --max-memory {}; nothing was loaded or written",
      largest_scan->string(), FormatBytes(needed), largest_points, frames, FormatBytes(limit)));
}

}  // namespace lidarclust::cli
