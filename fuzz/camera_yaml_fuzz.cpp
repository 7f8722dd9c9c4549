// libFuzzer target: a camera YAML (io::ParseCameraYaml).
#include <cstdint>
#include <string>
#include <string_view>

#include "lidarclust/io/camera_yaml.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ParsesOrFailsClearly(fuzz::kPath,
                             [&] { (void)io::ParseCameraYaml(bytes, std::string(fuzz::kPath)); });
  return 0;
}
