#pragma once
/// SemanticKITTI `.label` files: one little-endian uint32 per scan point, no header; the low 16
/// bits are the semantic class, the high 16 bits the instance id (semantic-kitti-api,
/// `auxiliary/laserscan.py`, SemLaserScan.open_label).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

namespace lidarclust::io {

/// The semantic class of a label (`label & 0xFFFF`; ids as in semantic-kitti.yaml).
[[nodiscard]] constexpr std::uint32_t SemanticClass(std::uint32_t label) { return label & 0xFFFFU; }

/// The instance id of a label (`label >> 16`; 0 for stuff classes).
[[nodiscard]] constexpr std::uint32_t InstanceId(std::uint32_t label) { return label >> 16; }

/// The label of a class and an instance id (the inverse of SemanticClass and InstanceId).
[[nodiscard]] constexpr std::uint32_t MakeSemanticLabel(std::uint16_t semantic_class,
                                                        std::uint16_t instance) {
  return (std::uint32_t{instance} << 16) | semantic_class;
}

/// Reads a `.label` file for a scan of `expected_points` points (the points of the `.bin`
/// file, before non-finite points are dropped: index the result with LoadedCloud::file_index).
/// Throws std::runtime_error naming the file when it cannot be read, its size is not a
/// multiple of 4, or it holds a different number of labels (the message gives both counts).
[[nodiscard]] std::vector<std::uint32_t> ReadSemanticKittiLabels(const std::filesystem::path& path,
                                                                 std::size_t expected_points);
/// ReadSemanticKittiLabels on bytes already in memory; `path` only names the file in errors.
[[nodiscard]] std::vector<std::uint32_t> ParseSemanticKittiLabels(std::string_view bytes,
                                                                  const std::filesystem::path& path,
                                                                  std::size_t expected_points);

/// Writes labels as a `.label` file, atomically.
void WriteSemanticKittiLabels(const std::filesystem::path& path,
                              std::span<const std::uint32_t> labels);

}  // namespace lidarclust::io
