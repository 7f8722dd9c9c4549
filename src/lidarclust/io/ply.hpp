#pragma once
/// PLY files (Greg Turk's polygon file format): `format ascii 1.0` and
/// `format binary_little_endian 1.0`.

#include <filesystem>
#include <string_view>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/io/cloud_write_options.hpp"
#include "lidarclust/io/loaded_cloud.hpp"

namespace lidarclust::io {

/// Reads the `vertex` element of a PLY file: x, y, z (float or double), optional intensity
/// (named intensity, scalar_intensity or reflectance, in that order of preference; any numeric
/// type), red, green, blue (uchar, all three or none) and label (an integer of at most 4 bytes;
/// uint keeps its bits). Other vertex properties (lists too) and other elements (faces...) are
/// skipped. Non-finite points are dropped and counted; width is the vertex count, height 1.
/// Throws std::runtime_error("<path>[:<line>]: ...") for a malformed header (see
/// ParsePlyHeader; big-endian files are refused as not supported), no vertex element, data
/// shorter or longer than the element counts say, or a bad ascii value. Sizes are checked
/// against the file length before anything is allocated.
[[nodiscard]] LoadedCloud ReadPly(const std::filesystem::path& path);
/// ReadPly on bytes already in memory; `path` only names the file in error messages.
[[nodiscard]] LoadedCloud ParsePly(std::string_view bytes, const std::filesystem::path& path);

/// Writes a cloud as PLY (element vertex with float x y z [intensity], [uchar red green blue],
/// [int label]), ascii or binary little-endian per options.ply_encoding, atomically. Floats in
/// ascii read back bit for bit. Throws std::invalid_argument from options.Validate(cloud).
void WritePly(const std::filesystem::path& path, const PointCloud& cloud,
              const CloudWriteOptions& options = {});

}  // namespace lidarclust::io
