#include "lidarclust/io/cloud_size.hpp"

#include <stdexcept>
#include <string>
#include <system_error>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/io/pcd_header.hpp"
#include "lidarclust/io/ply_header.hpp"

namespace lidarclust::io {
namespace {

// Headers are a few hundred bytes; this much always holds a real one.
constexpr std::size_t kHeaderBytes = 1 << 20;

void ReadPcdSize(const std::filesystem::path& path, CloudFileSize& size) {
  const detail::PcdHeader header = detail::ParsePcdHeader(ReadFilePrefix(path, kHeaderBytes), path);
  size.points = header.points;
  if (header.data == detail::PcdData::kBinaryCompressed) {
    size.decoded_bytes = static_cast<std::uint64_t>(header.points) * header.point_size;
  }
  size.has_labels = header.Find("label") != nullptr;
  size.has_colors = header.Find("rgb") != nullptr || header.Find("rgba") != nullptr;
}

void ReadPlySize(const std::filesystem::path& path, CloudFileSize& size) {
  const detail::PlyHeader header = detail::ParsePlyHeader(ReadFilePrefix(path, kHeaderBytes), path);
  for (const auto& element : header.elements) {
    if (element.name != "vertex") continue;
    size.points = element.count;
    for (const auto& property : element.properties) {
      if (property.name == "label") size.has_labels = true;
      if (property.name == "red") size.has_colors = true;
    }
  }
}

}  // namespace

CloudFileSize PeekCloudFileSize(const std::filesystem::path& path) {
  CloudFileSize size;
  std::error_code error;
  size.file_bytes = std::filesystem::file_size(path, error);
  if (error) throw std::runtime_error(path.string() + ": cannot read: " + error.message());
  switch (DetectCloudFormat(path)) {
    case CloudFormat::kKittiBin:
      size.points = size.file_bytes / 16;
      break;
    case CloudFormat::kPcd:
      ReadPcdSize(path, size);
      break;
    case CloudFormat::kPly:
      ReadPlySize(path, size);
      break;
  }
  return size;
}

}  // namespace lidarclust::io
