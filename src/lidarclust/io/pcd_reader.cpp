// Reads PCD v0.7 point data after a checked header: ascii lines, packed binary records, or
// LZF-compressed columns (pointclouds.org, "The PCD (Point Cloud Data) file format").
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_builder.hpp"
#include "lidarclust/io/lzf.hpp"
#include "lidarclust/io/pcd.hpp"
#include "lidarclust/io/pcd_header.hpp"
#include "lidarclust/io/text_scan.hpp"

namespace lidarclust::io {
namespace {

using detail::PcdField;
using detail::PcdHeader;

// The fields of the file that the data model reads (nullptr: absent).
struct Selected {
  const PcdField* x = nullptr;
  const PcdField* y = nullptr;
  const PcdField* z = nullptr;
  const PcdField* intensity = nullptr;
  const PcdField* label = nullptr;
  const PcdField* rgb = nullptr;

  [[nodiscard]] detail::Channels SelectedChannels() const {
    return {
        .intensity = intensity != nullptr, .labels = label != nullptr, .colors = rgb != nullptr};
  }
};

[[noreturn]] void Fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& what) {
  throw std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + what);
}

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

Selected SelectFields(const PcdHeader& h, const std::filesystem::path& path) {
  Selected s{h.Find("x"),         h.Find("y"),     h.Find("z"),
             h.Find("intensity"), h.Find("label"), h.Find("rgb")};
  if (s.rgb == nullptr) s.rgb = h.Find("rgba");
  const std::size_t line = h.data_line - 1;
  if (s.intensity != nullptr && s.intensity->count != 1) {
    Fail(path, line, "field intensity must have COUNT 1");
  }
  if (s.label != nullptr && (s.label->count != 1 || !detail::IsLabelType(s.label->type))) {
    Fail(path, line, "field label must be one integer of at most 4 bytes (I or U, SIZE 1, 2, 4)");
  }
  if (s.rgb != nullptr && (s.rgb->count != 1 || detail::ScalarSize(s.rgb->type) != 4)) {
    Fail(path, line, "field " + s.rgb->name + " must be one packed 4-byte value (F, U or I 4)");
  }
  return s;
}

std::uint64_t CheckedProduct(std::uint64_t a, std::uint64_t b, const std::filesystem::path& path) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) {
    Fail(path, "declared data size overflows (POINTS x point size)");
  }
  return a * b;
}

detail::BinaryLayout Layout(const Selected& s, bool columns, std::size_t points,
                            std::size_t point_size) {
  // Row-major: field value of point i at offset + i * point_size. Column-major (binary_compressed):
  // the column of a field starts after all points of the previous fields.
  const auto ref = [&](const PcdField* f) {
    const std::size_t value_size = detail::ScalarSize(f->type) * f->count;
    return columns ? detail::FieldRef{f->type, f->offset * points, value_size}
                   : detail::FieldRef{f->type, f->offset, point_size};
  };
  detail::BinaryLayout layout{.x = ref(s.x), .y = ref(s.y), .z = ref(s.z)};
  if (s.intensity != nullptr) layout.intensity = ref(s.intensity);
  if (s.label != nullptr) layout.label = ref(s.label);
  if (s.rgb != nullptr) layout.packed_rgb = ref(s.rgb);
  return layout;
}

LoadedCloud ReadBinary(std::string_view data, const PcdHeader& h, const Selected& s,
                       const std::filesystem::path& path) {
  const std::uint64_t need = CheckedProduct(h.points, h.point_size, path);
  if (data.size() < need) {
    Fail(path, "truncated: DATA binary needs " + std::to_string(need) + " bytes for " +
                   std::to_string(h.points) + " points of " + std::to_string(h.point_size) +
                   " bytes, the file has " + std::to_string(data.size()) + " after the header");
  }
  if (data.size() > need) {
    Fail(path, std::to_string(data.size() - need) + " bytes after the last of the " +
                   std::to_string(h.points) + " points POINTS declares");
  }
  return detail::DecodeBinaryPoints(data, h.points, Layout(s, false, h.points, h.point_size),
                                    h.width, h.height);
}

LoadedCloud ReadCompressed(std::string_view data, const PcdHeader& h, const Selected& s,
                           const std::filesystem::path& path) {
  if (data.size() < 8) {
    Fail(path,
         "truncated: DATA binary_compressed needs the compressed and uncompressed sizes "
         "(2 x uint32) after the header");
  }
  std::uint32_t compressed_size = 0;
  std::uint32_t uncompressed_size = 0;
  std::memcpy(&compressed_size, data.data(), 4);
  std::memcpy(&uncompressed_size, data.data() + 4, 4);
  const std::uint64_t need = CheckedProduct(h.points, h.point_size, path);
  if (uncompressed_size != need) {
    Fail(path, "binary_compressed uncompressed size " + std::to_string(uncompressed_size) +
                   " does not match POINTS x point size = " + std::to_string(need));
  }
  const std::string_view stream = data.substr(8);
  if (stream.size() < compressed_size) {
    Fail(path, "truncated: binary_compressed declares " + std::to_string(compressed_size) +
                   " compressed bytes, the file has " + std::to_string(stream.size()));
  }
  if (stream.size() > compressed_size) {
    Fail(path, std::to_string(stream.size() - compressed_size) +
                   " bytes after the compressed data of " + std::to_string(compressed_size) +
                   " bytes");
  }
  std::string columns;
  try {
    columns = LzfDecompress(stream, uncompressed_size);
  } catch (const std::runtime_error& e) {
    Fail(path, std::string("DATA binary_compressed: ") + e.what());
  }
  return detail::DecodeBinaryPoints(columns, h.points, Layout(s, true, h.points, h.point_size),
                                    h.width, h.height);
}

// A packed colour in ascii: PCL prints the 4 bytes as an unsigned integer; older writers printed
// the float whose bits they are. Integers are read as the bits, other numbers as a float32.
std::optional<std::uint32_t> ParseAsciiRgb(std::string_view token, const PcdField& f) {
  if (const auto bits = detail::ParseCount(token); bits && *bits <= UINT32_MAX) {
    return static_cast<std::uint32_t>(*bits);
  }
  if (f.type == detail::ScalarType::kInt32) {
    const auto v = detail::ParseScalar(token, f.type);
    if (v) return static_cast<std::uint32_t>(static_cast<std::int32_t>(*v));
  } else if (f.type == detail::ScalarType::kFloat32) {
    const auto v = detail::ParseScalar(token, f.type);
    if (v) return std::bit_cast<std::uint32_t>(static_cast<float>(*v));
  }
  return std::nullopt;
}

LoadedCloud ReadAscii(std::string_view data, const PcdHeader& h, const Selected& s,
                      const std::filesystem::path& path) {
  // Each value takes at least one character and a separator: refuse a POINTS the text cannot
  // hold before reserving memory for it.
  const std::uint64_t min_bytes = CheckedProduct(h.points, 2 * h.values_per_point, path);
  if (min_bytes > data.size() + 1) {
    Fail(path, h.data_line,
         "truncated: DATA ascii with POINTS " + std::to_string(h.points) + " needs at least " +
             std::to_string(min_bytes - 1) + " bytes, the file has " + std::to_string(data.size()) +
             " after the header");
  }
  detail::CloudBuilder builder(h.points, s.SelectedChannels());
  std::vector<std::string_view> tokens;
  tokens.reserve(h.values_per_point);
  detail::LineScanner lines(data, h.data_line);
  std::size_t i = 0;
  while (const auto line = lines.Next()) {
    tokens.clear();
    std::string_view rest = *line;
    for (auto t = detail::PopToken(&rest); !t.empty(); t = detail::PopToken(&rest)) {
      tokens.push_back(t);
    }
    if (tokens.empty()) continue;
    if (i == h.points)
      Fail(path, lines.Line(), "more data lines than POINTS " + std::to_string(h.points));
    if (tokens.size() != h.values_per_point) {
      Fail(path, lines.Line(),
           std::to_string(tokens.size()) + " values, expected " +
               std::to_string(h.values_per_point) + " (the sum of COUNT)");
    }
    float xyz[3] = {0, 0, 0};
    float intensity = 0.0F;
    std::int32_t label = 0;
    Rgb8 color{};
    std::size_t t = 0;
    for (const PcdField& f : h.fields) {
      for (std::size_t k = 0; k < f.count; ++k, ++t) {
        if (&f == s.rgb) {
          const auto bits = ParseAsciiRgb(tokens[t], f);
          if (!bits) Fail(path, lines.Line(), "bad packed colour " + detail::Quoted(tokens[t]));
          color = detail::UnpackRgb(*bits);
          continue;
        }
        const auto value = detail::ParseScalar(tokens[t], f.type);
        if (!value) {
          Fail(path, lines.Line(),
               "bad value " + detail::Quoted(tokens[t]) + " for field " + f.name + " (" +
                   std::string(detail::ScalarName(f.type)) + ")");
        }
        if (&f == s.x) xyz[0] = static_cast<float>(*value);
        if (&f == s.y) xyz[1] = static_cast<float>(*value);
        if (&f == s.z) xyz[2] = static_cast<float>(*value);
        if (&f == s.intensity) intensity = static_cast<float>(*value);
        if (&f == s.label) label = detail::LabelFromValue(*value, f.type);
      }
    }
    builder.Add(static_cast<std::uint32_t>(i), xyz[0], xyz[1], xyz[2], intensity, label, color);
    ++i;
  }
  if (i != h.points) {
    Fail(path, lines.Line(),
         "truncated: DATA ascii ends after " + std::to_string(i) + " of " +
             std::to_string(h.points) + " points");
  }
  return std::move(builder).Finish(h.width, h.height);
}

}  // namespace

LoadedCloud ReadPcd(const std::filesystem::path& path) {
  return ParsePcd(ReadWholeFile(path), path);
}

LoadedCloud ParsePcd(std::string_view bytes, const std::filesystem::path& path) {
  constexpr std::size_t kSniffBytes = 4096;
  if (!detail::LooksLikePcd(bytes.substr(0, kSniffBytes))) {
    Fail(path,
         "not a PCD file: no PCD header (expected '# .PCD' or a VERSION or FIELDS line "
         "after the comments)");
  }
  const PcdHeader header = detail::ParsePcdHeader(bytes, path);
  const Selected selected = SelectFields(header, path);
  const std::string_view data = bytes.substr(header.data_offset);
  switch (header.data) {
    case detail::PcdData::kAscii:
      return ReadAscii(data, header, selected, path);
    case detail::PcdData::kBinary:
      return ReadBinary(data, header, selected, path);
    case detail::PcdData::kBinaryCompressed:
      return ReadCompressed(data, header, selected, path);
  }
  Fail(path, "unknown DATA encoding");
}

}  // namespace lidarclust::io
