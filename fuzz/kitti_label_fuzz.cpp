// libFuzzer target: a KITTI label_2 file (io::ParseKittiLabels), and its objects as detections
// (fusion::DetectionsFromKittiLabels).
#include <cstdint>
#include <string>
#include <string_view>

#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/io/kitti_object.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ParsesOrFailsClearly(fuzz::kPath, [&] {
    const auto objects = io::ParseKittiLabels(bytes, std::string(fuzz::kPath));
    (void)fusion::DetectionsFromKittiLabels(objects);
  });
  return 0;
}
