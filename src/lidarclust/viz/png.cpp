#include "lidarclust/viz/png.hpp"

#include <opencv2/imgcodecs.hpp>

#include <stdexcept>

#include "lidarclust/io/atomic_file.hpp"

namespace lidarclust::viz {

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("EncodePng: the image is empty");
  std::vector<unsigned char> bytes;
  // Level 3: on the study's seven pictures of the sample frame level 9 took about 1.3 s for
  // files only 7 % smaller than level 3's 0.15 s (RenderStudySequence + EncodePng, median of 3).
  if (!cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3})) {
    throw std::runtime_error("EncodePng: OpenCV could not encode the image");
  }
  return bytes;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  const std::vector<unsigned char> bytes = EncodePng(image);
  io::WriteFileAtomically(path, [&bytes](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace lidarclust::viz
