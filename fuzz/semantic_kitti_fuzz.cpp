// libFuzzer target: a SemanticKITTI .label read against a scan: the first 4 bytes give the scan's
// point count (little-endian, modulo 2^20), the rest is the .label file.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "lidarclust/io/semantic_kitti.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (size < 4) return 0;
  std::uint32_t points = 0;
  std::memcpy(&points, data, 4);
  points %= 1U << 20;
  fuzz::ParsesOrFailsClearly(fuzz::kPath, [&] {
    const auto labels =
        io::ParseSemanticKittiLabels(bytes.substr(4), std::string(fuzz::kPath), points);
    if (labels.size() != points) fuzz::Abort("labels", "count differs from the scan");
  });
  return 0;
}
