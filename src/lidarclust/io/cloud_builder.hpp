#pragma once
/// Assembles a LoadedCloud point by point (dropping and counting non-finite points) and decodes
/// fixed-layout binary records into one. Internal to the readers.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>

#include "lidarclust/io/loaded_cloud.hpp"
#include "lidarclust/io/scalar_type.hpp"

namespace lidarclust::io::detail {

/// Which optional channels a file has.
struct Channels {
  /// The file has an intensity field.
  bool intensity = false;
  /// The file has a label field.
  bool labels = false;
  /// The file has colour fields.
  bool colors = false;
};

/// Appends points to a LoadedCloud, keeping only points with finite x, y and z.
class CloudBuilder {
 public:
  /// Reserves room for `capacity` points with the given channels.
  CloudBuilder(std::size_t capacity, Channels channels);

  /// Adds the file's point `file_index`; optional values are ignored for absent channels.
  void Add(std::uint32_t file_index, float x, float y, float z, float intensity, std::int32_t label,
           Rgb8 color) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++out_.dropped_non_finite;
      return;
    }
    out_.cloud.points.emplace_back(x, y, z);
    if (channels_.intensity)
      out_.cloud.intensity.push_back(std::isfinite(intensity) ? intensity : 0.0F);
    if (channels_.labels) out_.labels.push_back(label);
    if (channels_.colors) out_.colors.push_back(color);
    out_.file_index.push_back(file_index);
  }

  /// The cloud, with the file's layout (points per row and rows).
  [[nodiscard]] LoadedCloud Finish(std::size_t width, std::size_t height) &&;

 private:
  Channels channels_;
  LoadedCloud out_;
};

/// Where a field's value for point i lies in a buffer: at offset + i * stride, of type `type`.
struct FieldRef {
  /// Type of the stored value.
  ScalarType type = ScalarType::kFloat32;
  /// Byte offset of point 0's value.
  std::size_t offset = 0;
  /// Bytes from one point's value to the next (the record size, or the value size column-wise).
  std::size_t stride = 0;
};

/// The fields of a binary point buffer that the data model reads.
struct BinaryLayout {
  /// The coordinates (required).
  FieldRef x{}, y{}, z{};
  /// Intensity, any numeric type.
  std::optional<FieldRef> intensity{};
  /// Label, an integer type of at most 32 bits.
  std::optional<FieldRef> label{};
  /// Colour packed in 4 bytes as 0x00RRGGBB or 0xAARRGGBB (PCD rgb/rgba).
  std::optional<FieldRef> packed_rgb{};
  /// Colour as three uint8 fields (PLY red, green, blue).
  std::optional<FieldRef> red{}, green{}, blue{};
};

/// Decodes `n` points laid out as `layout` in `data`. The caller has checked that every field
/// of every point lies inside `data`.
[[nodiscard]] LoadedCloud DecodeBinaryPoints(std::string_view data, std::size_t n,
                                             const BinaryLayout& layout, std::size_t width,
                                             std::size_t height);

/// The colour of a packed 0x??RRGGBB value.
[[nodiscard]] constexpr Rgb8 UnpackRgb(std::uint32_t packed) {
  return {static_cast<std::uint8_t>((packed >> 16) & 0xFFU),
          static_cast<std::uint8_t>((packed >> 8) & 0xFFU),
          static_cast<std::uint8_t>(packed & 0xFFU)};
}

/// The packed 0x00RRGGBB value of a colour (PCL's rgb).
[[nodiscard]] constexpr std::uint32_t PackRgb(Rgb8 color) {
  return (static_cast<std::uint32_t>(color[0]) << 16) |
         (static_cast<std::uint32_t>(color[1]) << 8) | static_cast<std::uint32_t>(color[2]);
}

}  // namespace lidarclust::io::detail
