#pragma once
/// The size of a cloud file's contents read from its header alone (the whole file is not read),
/// so that the memory a run will need can be estimated before the cloud is loaded.

#include <cstdint>
#include <filesystem>

namespace lidarclust::io {

/// What the header of a cloud file says about its size.
struct CloudFileSize {
  /// Bytes of the file.
  std::uint64_t file_bytes = 0;
  /// Points the file holds (KITTI .bin: bytes / 16; PCD: POINTS; PLY: the vertex count).
  std::uint64_t points = 0;
  /// Bytes the reader decodes the data into besides the file itself (PCD binary_compressed:
  /// the uncompressed records; 0 for the other formats, which decode from the file bytes).
  std::uint64_t decoded_bytes = 0;
  /// True when the points carry a label field (PCD / PLY `label`): 4 more bytes per point.
  bool has_labels = false;
  /// True when the points carry colours: 3 more bytes per point.
  bool has_colors = false;
};

/// Reads the header of a .bin, .pcd or .ply (format as DetectCloudFormat). Throws
/// std::runtime_error naming the file when it cannot be read or its header is malformed.
[[nodiscard]] CloudFileSize PeekCloudFileSize(const std::filesystem::path& path);

}  // namespace lidarclust::io
