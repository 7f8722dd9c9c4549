// libFuzzer target: the detections files of the fusion: the first byte picks JSON (even) or CSV
// (odd), the rest is the file (fusion::ParseDetectionsJson, fusion::ParseDetectionsCsv).
#include <cstdint>
#include <string>
#include <string_view>

#include "lidarclust/fusion/detection_files.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (size < 1) return 0;
  const bool json = data[0] % 2 == 0;
  const std::string path = json ? "fuzz-input.json" : "fuzz-input.csv";
  fuzz::ParsesOrFailsClearly(path, [&] {
    const auto detections = json ? fusion::ParseDetectionsJson(bytes.substr(1), path)
                                 : fusion::ParseDetectionsCsv(bytes.substr(1), path);
    for (const fusion::Detection& d : detections) {
      if (!d.box.allFinite() || d.box[2] < d.box[0] || d.box[3] < d.box[1]) {
        fuzz::Abort("detections", "a box that is not finite or not ordered was returned");
      }
    }
  });
  return 0;
}
