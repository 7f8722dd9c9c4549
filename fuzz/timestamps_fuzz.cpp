// libFuzzer target: a timestamp file, either format (io::ParseTimestamps); the result must be
// strictly increasing.
#include <cstdint>
#include <string>
#include <string_view>

#include "lidarclust/io/timestamps.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ParsesOrFailsClearly(fuzz::kPath, [&] {
    const auto times = io::ParseTimestamps(bytes, std::string(fuzz::kPath));
    for (std::size_t i = 1; i < times.size(); ++i) {
      if (times[i] <= times[i - 1]) fuzz::Abort("timestamps", "not strictly increasing");
    }
  });
  return 0;
}
