#include "lidarclust/io/semantic_kitti.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "lidarclust/io/atomic_file.hpp"

namespace lidarclust::io {

std::vector<std::uint32_t> ReadSemanticKittiLabels(const std::filesystem::path& path,
                                                   std::size_t expected_points) {
  return ParseSemanticKittiLabels(ReadWholeFile(path), path, expected_points);
}

std::vector<std::uint32_t> ParseSemanticKittiLabels(std::string_view bytes,
                                                    const std::filesystem::path& path,
                                                    std::size_t expected_points) {
  if (bytes.size() % 4 != 0) {
    throw std::runtime_error(path.string() + ": SemanticKITTI .label size " +
                             std::to_string(bytes.size()) + " bytes is not a multiple of 4");
  }
  const std::size_t n = bytes.size() / 4;
  if (n != expected_points) {
    throw std::runtime_error(path.string() + ": " + std::to_string(n) + " labels for a scan of " +
                             std::to_string(expected_points) + " points");
  }
  std::vector<std::uint32_t> labels(n);
  if (n > 0) std::memcpy(labels.data(), bytes.data(), bytes.size());
  return labels;
}

void WriteSemanticKittiLabels(const std::filesystem::path& path,
                              std::span<const std::uint32_t> labels) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(labels.data()),
              static_cast<std::streamsize>(labels.size_bytes()));
  });
}

}  // namespace lidarclust::io
