#pragma once
/// PCD v0.7 files (the Point Cloud Library's format): DATA ascii, binary and binary_compressed.

#include <filesystem>
#include <string_view>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/io/cloud_write_options.hpp"
#include "lidarclust/io/loaded_cloud.hpp"

namespace lidarclust::io {

/// Reads a PCD file. Uses fields x, y, z (F 4 or F 8), optional intensity (any numeric type),
/// label (an integer of at most 4 bytes; U 4 keeps its bits) and rgb or rgba (4 bytes packed
/// 0x??RRGGBB, as PCL); other fields are skipped by their SIZE x COUNT. Organised clouds
/// (HEIGHT > 1) keep their WIDTH and HEIGHT; points with a non-finite x, y or z are dropped and
/// counted. Throws std::runtime_error("<path>:<line>: ...") for a malformed header (see
/// ParsePcdHeader), data shorter or longer than POINTS says, a bad ascii value, or a corrupt
/// LZF stream. Sizes are checked against the file length before anything is allocated.
[[nodiscard]] LoadedCloud ReadPcd(const std::filesystem::path& path);
/// ReadPcd on bytes already in memory; `path` only names the file in error messages.
[[nodiscard]] LoadedCloud ParsePcd(std::string_view bytes, const std::filesystem::path& path);

/// Writes a cloud as PCD v0.7 (fields x y z [intensity] [label] [rgb], WIDTH = points,
/// HEIGHT 1), atomically. Floats in ascii are printed so that they read back bit for bit.
/// Throws std::invalid_argument from options.Validate(cloud), std::runtime_error on I/O errors.
void WritePcd(const std::filesystem::path& path, const PointCloud& cloud,
              const CloudWriteOptions& options = {});

}  // namespace lidarclust::io
