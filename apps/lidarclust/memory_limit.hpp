#pragma once
// --max-memory: refuse, before loading, a cloud whose estimated peak memory is above the limit.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace lidarclust::cli {

/// Adds --max-memory SIZE (4G, 512M, 1.5GiB, bytes; K/M/G/T are powers of 1024) storing bytes
/// in `limit` (0, the default: no limit).
void AddMaxMemoryOption(CLI::App& command, std::uint64_t& limit);

/// Throws std::runtime_error("<scan>: needs about X ... above --max-memory Y") when the largest
/// estimated peak of `scans` (EstimatePeakBytes with `working_bytes_per_point`), times the
/// number of scans held at once (`concurrent`, at most scans.size()), exceeds `limit`. Reads
/// only the files' headers. Does nothing when limit is 0.
void CheckMemoryLimit(const std::vector<std::filesystem::path>& scans,
                      std::uint64_t working_bytes_per_point, std::size_t concurrent,
                      std::uint64_t limit);

}  // namespace lidarclust::cli
