#pragma once
/// An upper estimate of the memory a run needs for one cloud, computed from the file's header
/// (io::PeekCloudFileSize) before anything is loaded, so that a cloud too large for the memory
/// the user allows is refused up front instead of by the kernel's out-of-memory killer.
/// The per-point figures come from peak resident sizes measured on synthetic clouds of 1 to 100
/// million points (BENCHMARK.md, "Limits").

#include <cstdint>
#include <string>

#include "lidarclust/io/cloud_size.hpp"
#include "lidarclust/pipeline/config.hpp"

namespace lidarclust {

/// Bytes of a loaded cloud per point: x, y, z, intensity and the file index (4 bytes each).
inline constexpr std::uint64_t kLoadedBytesPerPoint = 20;
/// Resident bytes of the program itself (code, libraries, thread pools), whatever the cloud.
inline constexpr std::uint64_t kBaseBytes = std::uint64_t{96} << 20;

/// Working bytes per point of the pipeline under `config` on top of the loaded cloud: the
/// clustering method's, plus the validation indices' when enabled (a voxel grid only lowers
/// it, so it is not counted).
[[nodiscard]] std::uint64_t PipelineBytesPerPoint(const PipelineConfig& config);

/// The largest PipelineBytesPerPoint over every clustering method, indices on: for commands
/// that run several methods (eval) or their own (fuse).
[[nodiscard]] std::uint64_t MaxPipelineBytesPerPoint();

/// Peak bytes of loading `size` and then working on it with `working_bytes_per_point`: the
/// larger of the load (file bytes, decoded data and the cloud at once) and the work (the cloud
/// and the working set), plus kBaseBytes.
[[nodiscard]] std::uint64_t EstimatePeakBytes(const io::CloudFileSize& size,
                                              std::uint64_t working_bytes_per_point);

/// A byte count for people: "1.5 GiB", "812 MiB", "4096 B".
[[nodiscard]] std::string FormatBytes(std::uint64_t bytes);

}  // namespace lidarclust
