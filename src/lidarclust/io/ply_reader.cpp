// Reads the vertex element of a PLY file, skipping every other property and element by its
// declared types (ascii: token by token; binary little-endian: byte by byte for lists).
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_builder.hpp"
#include "lidarclust/io/ply.hpp"
#include "lidarclust/io/ply_header.hpp"
#include "lidarclust/io/ply_vertex.hpp"
#include "lidarclust/io/text_scan.hpp"

namespace lidarclust::io {
namespace {

using detail::PlyElement;
using detail::PlyHeader;
using detail::PlyProperty;
using detail::ScalarType;

using Role = detail::PlyRole;
using Vertex = detail::PlyVertex;

[[noreturn]] void Fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& what) {
  throw std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + what);
}

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

// Steps over one binary instance of `e` at `pos`, copying its scalar properties packed into
// `packed` when given; returns the position after it.
std::size_t WalkInstance(std::string_view data, std::size_t pos, const PlyElement& e, char* packed,
                         const std::filesystem::path& path) {
  const auto need = [&](std::uint64_t bytes) {
    if (bytes > data.size() - pos) {
      Fail(path, "truncated: the data ends inside element " + e.name + " (declared count " +
                     std::to_string(e.count) + ")");
    }
  };
  for (const PlyProperty& p : e.properties) {
    if (!p.is_list) {
      const std::size_t size = detail::ScalarSize(p.type);
      need(size);
      if (packed != nullptr) {
        std::memcpy(packed, data.data() + pos, size);
        packed += size;
      }
      pos += size;
      continue;
    }
    need(detail::ScalarSize(p.count_type));
    const double length = detail::LoadAsDouble(data.data() + pos, p.count_type);
    if (length < 0) Fail(path, "negative list length in element " + e.name);
    pos += detail::ScalarSize(p.count_type);
    const auto bytes = static_cast<std::uint64_t>(length) * detail::ScalarSize(p.type);
    need(bytes);
    pos += bytes;
  }
  return pos;
}

LoadedCloud ReadBinary(std::string_view data, const PlyHeader& h, const Vertex& v,
                       const std::filesystem::path& path) {
  std::size_t pos = h.data_offset;
  LoadedCloud cloud;
  for (const PlyElement& e : h.elements) {
    const std::uint64_t min_size = e.MinBinarySize();
    if (min_size != 0 && e.count > (data.size() - pos) / min_size) {
      Fail(path, "truncated: element " + e.name + " declares " + std::to_string(e.count) +
                     " instances of at least " + std::to_string(min_size) + " bytes, " +
                     std::to_string(data.size() - pos) + " bytes are left");
    }
    if (&e != v.element) {
      if (!e.HasLists()) {
        pos += e.count * min_size;
      } else {
        for (std::uint64_t i = 0; i < e.count; ++i) pos = WalkInstance(data, pos, e, nullptr, path);
      }
      continue;
    }
    // The scalar properties as packed records: the file's own bytes unless lists sit between.
    std::size_t packed_size = 0;
    detail::BinaryLayout layout;
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      const PlyProperty& p = e.properties[j];
      if (p.is_list) continue;
      const detail::FieldRef ref{p.type, packed_size, 0};
      switch (v.roles[j]) {
        case Role::kX:
          layout.x = ref;
          break;
        case Role::kY:
          layout.y = ref;
          break;
        case Role::kZ:
          layout.z = ref;
          break;
        case Role::kIntensity:
          layout.intensity = ref;
          break;
        case Role::kRed:
          layout.red = ref;
          break;
        case Role::kGreen:
          layout.green = ref;
          break;
        case Role::kBlue:
          layout.blue = ref;
          break;
        case Role::kLabel:
          layout.label = ref;
          break;
        case Role::kSkip:
          break;
      }
      packed_size += detail::ScalarSize(p.type);
    }
    for (auto* f : {&layout.x, &layout.y, &layout.z}) f->stride = packed_size;
    for (auto* f : {&layout.intensity, &layout.red, &layout.green, &layout.blue, &layout.label}) {
      if (*f) (*f)->stride = packed_size;
    }
    std::string packed;
    std::string_view records;
    if (!e.HasLists()) {
      records = data.substr(pos, e.count * packed_size);
      pos += records.size();
    } else {
      packed.resize(e.count * packed_size);
      for (std::uint64_t i = 0; i < e.count; ++i) {
        pos = WalkInstance(data, pos, e, packed.data() + i * packed_size, path);
      }
      records = packed;
    }
    cloud = detail::DecodeBinaryPoints(records, e.count, layout, e.count, 1);
  }
  if (pos != data.size()) {
    Fail(path, std::to_string(data.size() - pos) + " bytes after the last element");
  }
  return cloud;
}

LoadedCloud ReadAscii(std::string_view data, const PlyHeader& h, const Vertex& v,
                      const std::filesystem::path& path) {
  detail::TokenScanner tokens(data.substr(h.data_offset), h.data_line);
  const auto next = [&](ScalarType type, const PlyElement& e, const PlyProperty& p) {
    const auto token = tokens.Next();
    if (!token) {
      Fail(path, tokens.Line(),
           "truncated: the data ends inside element " + e.name + " (declared count " +
               std::to_string(e.count) + ")");
    }
    const auto value = detail::ParseScalar(*token, type);
    if (!value) {
      Fail(path, tokens.Line(),
           "bad value " + detail::Quoted(*token) + " for property " + p.name + " (" +
               std::string(detail::ScalarName(type)) + ")");
    }
    return *value;
  };
  // Reads one instance; values of the scalar properties land in `values` (lists: skipped).
  const auto instance = [&](const PlyElement& e, std::vector<double>* values) {
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      const PlyProperty& p = e.properties[j];
      if (!p.is_list) {
        const double value = next(p.type, e, p);
        if (values != nullptr) (*values)[j] = value;
        continue;
      }
      const double length = next(p.count_type, e, p);
      if (length < 0) Fail(path, tokens.Line(), "negative list length in element " + e.name);
      for (double k = 0; k < length; ++k) (void)next(p.type, e, p);
    }
  };
  LoadedCloud cloud;
  for (const PlyElement& e : h.elements) {
    if (e.properties.empty()) continue;
    if (&e != v.element) {
      for (std::uint64_t i = 0; i < e.count; ++i) instance(e, nullptr);
      continue;
    }
    // Each value takes at least one character and a separator: refuse counts the text cannot
    // hold before reserving memory for them.
    if (e.count * 2 * e.properties.size() > tokens.Remaining() + 1) {
      Fail(path, e.line,
           "truncated: element vertex declares " + std::to_string(e.count) +
               " vertices, the file has " + std::to_string(tokens.Remaining()) + " bytes of data");
    }
    detail::CloudBuilder builder(e.count, v.channels);
    std::vector<double> values(e.properties.size(), 0.0);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      instance(e, &values);
      float xyz[3] = {0, 0, 0};
      float intensity = 0.0F;
      std::int32_t label = 0;
      Rgb8 color{};
      for (std::size_t j = 0; j < values.size(); ++j) {
        const double value = values[j];
        switch (v.roles[j]) {
          case Role::kX:
            xyz[0] = static_cast<float>(value);
            break;
          case Role::kY:
            xyz[1] = static_cast<float>(value);
            break;
          case Role::kZ:
            xyz[2] = static_cast<float>(value);
            break;
          case Role::kIntensity:
            intensity = static_cast<float>(value);
            break;
          case Role::kRed:
            color[0] = static_cast<std::uint8_t>(value);
            break;
          case Role::kGreen:
            color[1] = static_cast<std::uint8_t>(value);
            break;
          case Role::kBlue:
            color[2] = static_cast<std::uint8_t>(value);
            break;
          case Role::kLabel:
            label = detail::LabelFromValue(value, e.properties[j].type);
            break;
          case Role::kSkip:
            break;
        }
      }
      builder.Add(static_cast<std::uint32_t>(i), xyz[0], xyz[1], xyz[2], intensity, label, color);
    }
    cloud = std::move(builder).Finish(e.count, 1);
  }
  if (const auto extra = tokens.Next()) {
    Fail(path, tokens.Line(), "data after the last element: " + detail::Quoted(*extra));
  }
  return cloud;
}

}  // namespace

LoadedCloud ReadPly(const std::filesystem::path& path) {
  return ParsePly(ReadWholeFile(path), path);
}

LoadedCloud ParsePly(std::string_view bytes, const std::filesystem::path& path) {
  if (!detail::LooksLikePly(bytes)) Fail(path, 1, "not a PLY file: the first line is not 'ply'");
  const PlyHeader header = detail::ParsePlyHeader(bytes, path);
  const Vertex vertex = detail::SelectPlyVertex(header, path);
  return header.ascii ? ReadAscii(bytes, header, vertex, path)
                      : ReadBinary(bytes, header, vertex, path);
}

}  // namespace lidarclust::io
