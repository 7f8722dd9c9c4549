// libFuzzer target: a pipeline config file: the first byte picks JSON (even) or YAML (odd), the
// rest is the file (io::ParseConfigFile), then applied to the default preset and validated as
// `lidarclust run --config` does (std::invalid_argument is its documented error).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "lidarclust/io/config_file.hpp"
#include "lidarclust/pipeline/config.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (size < 1) return 0;
  const std::string path = data[0] % 2 == 0 ? "fuzz-input.json" : "fuzz-input.yaml";
  nlohmann::json j;
  if (!fuzz::ParsesOrFailsClearly(path, [&] { j = io::ParseConfigFile(bytes.substr(1), path); })) {
    return 0;
  }
  try {
    const PipelineConfig config = ApplyConfigJson(PresetConfig(PresetNames().front()), j);
    config.Validate();
    (void)ConfigToJson(config);
  } catch (const std::invalid_argument&) {
    // A setting of the wrong type or out of range: the documented error.
  }
  return 0;
}
