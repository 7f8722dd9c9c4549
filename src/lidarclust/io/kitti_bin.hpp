#pragma once
/// KITTI velodyne scans: little-endian float32 x, y, z, reflectance per point, no header.

#include <cstddef>
#include <filesystem>
#include <string_view>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/io/loaded_cloud.hpp"

namespace lidarclust::io {

/// Reads a KITTI `.bin`. Throws std::runtime_error naming the file when it cannot be read or
/// its size is not a multiple of 16 bytes. Non-finite points are dropped and counted;
/// width is the file's point count, height 1.
[[nodiscard]] LoadedCloud ReadKittiBin(const std::filesystem::path& path);
/// ReadKittiBin on bytes already in memory; `path` only names the file in error messages.
[[nodiscard]] LoadedCloud ParseKittiBin(std::string_view bytes, const std::filesystem::path& path);

/// Writes a cloud as a KITTI `.bin` (reflectance 0 when the cloud has none), atomically.
void WriteKittiBin(const std::filesystem::path& path, const PointCloud& cloud);

}  // namespace lidarclust::io
