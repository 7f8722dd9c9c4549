#pragma once
/// PNG files of renders, written whole or not at all (io::WriteFileAtomically).

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lidarclust::viz {

/// The PNG encoding of an 8-bit image (BGR, BGRA or grey); std::invalid_argument for an empty
/// image, std::runtime_error when OpenCV cannot encode it.
[[nodiscard]] std::vector<unsigned char> EncodePng(const cv::Mat& image);

/// Writes the image as a PNG file atomically; std::runtime_error naming the path on failure.
void WritePng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace lidarclust::viz
