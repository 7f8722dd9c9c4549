#pragma once
/// What every fuzz target checks besides the sanitizers: a parser either returns or throws the
/// error it documents (std::runtime_error, or std::invalid_argument where stated) whose message
/// starts with the file's path. Any other exception escapes and libFuzzer reports it as a crash;
/// a message that does not name the file aborts with the message.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "lidarclust/io/loaded_cloud.hpp"

namespace lidarclust::fuzz {

/// The path the fuzz targets give the parsers (never opened: the bytes come from memory).
inline constexpr std::string_view kPath = "fuzz-input";

[[noreturn]] inline void Abort(std::string_view why, std::string_view what) {
  std::fprintf(stderr, "fuzz check failed: %.*s: %.*s\n", static_cast<int>(why.size()), why.data(),
               static_cast<int>(what.size()), what.data());
  std::abort();
}

/// Runs `parse(path)`; returns true when it returned, false when it threw a clear error.
template <typename Parse>
bool ParsesOrFailsClearly(std::string_view path, Parse&& parse) {
  try {
    parse();
    return true;
  } catch (const std::runtime_error& e) {
    const std::string_view what = e.what();
    if (what.substr(0, path.size()) != path || what.size() <= path.size() ||
        what[path.size()] != ':') {
      Abort("the error does not start with '<path>:'", what);
    }
  }
  return false;
}

/// The invariants of a cloud a reader returns: finite points, channels parallel to the points,
/// file indices increasing and inside width x height, the drop count adding up.
inline void CheckLoadedCloud(const io::LoadedCloud& c) {
  const std::size_t n = c.cloud.size();
  for (const auto& p : c.cloud.points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
      Abort("LoadedCloud", "a non-finite point was kept");
    }
  }
  if (!c.cloud.intensity.empty() && c.cloud.intensity.size() != n) {
    Abort("LoadedCloud", "intensity not parallel to the points");
  }
  if (!c.labels.empty() && c.labels.size() != n) Abort("LoadedCloud", "labels not parallel");
  if (!c.colors.empty() && c.colors.size() != n) Abort("LoadedCloud", "colors not parallel");
  if (c.file_index.size() != n) Abort("LoadedCloud", "file_index not parallel");
  if (n + c.dropped_non_finite != c.width * c.height) {
    Abort("LoadedCloud", "kept + dropped != width x height");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<std::size_t>(c.file_index[i]) >= c.width * c.height ||
        (i > 0 && c.file_index[i] <= c.file_index[i - 1])) {
      Abort("LoadedCloud", "file_index not increasing inside width x height");
    }
  }
}

}  // namespace lidarclust::fuzz
