#pragma once
/// Frame timestamp files, read into int64 nanoseconds so that matching is exact:
/// KITTI raw / KITTI-360 `timestamps.txt` (one `YYYY-MM-DD HH:MM:SS.fffffffff` line per frame,
/// raw data devkit readme.txt) and plain lists of seconds (one number per line, e.g. KITTI
/// odometry `times.txt`).

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace lidarclust::io {

/// Nanoseconds since 1970-01-01 00:00:00 of a `YYYY-MM-DD HH:MM:SS[.f...]` date-time (1 to 9
/// fraction digits, taken as written: no time zone is applied, so only differences are
/// meaningful for KITTI's local times). Returns false for any other text, an invalid date, or a
/// date outside what int64 nanoseconds hold (about 1677-09-22 .. 2262-04-11).
[[nodiscard]] bool ParseDateTimeNs(std::string_view text, std::int64_t& ns);

/// Reads a KITTI `timestamps.txt`: one date-time per non-blank line (see ParseDateTimeNs),
/// strictly increasing. Throws std::runtime_error("<path>:<line>: ...") for a malformed line or
/// a time not after the previous line's (naming both lines).
[[nodiscard]] std::vector<std::int64_t> ReadKittiTimestamps(const std::filesystem::path& path);

/// Reads a list of seconds: one finite number per non-blank line (e.g. `1.037359e-01`),
/// strictly increasing, returned as nanoseconds rounded to the nearest. Errors as
/// ReadKittiTimestamps.
[[nodiscard]] std::vector<std::int64_t> ReadSecondsTimestamps(const std::filesystem::path& path);

/// Reads either format, chosen by the first non-blank line (a date-time or a number).
[[nodiscard]] std::vector<std::int64_t> ReadTimestamps(const std::filesystem::path& path);

/// ReadKittiTimestamps, ReadSecondsTimestamps and ReadTimestamps on text already in memory;
/// `path` only names the file in error messages.
[[nodiscard]] std::vector<std::int64_t> ParseKittiTimestamps(std::string_view text,
                                                             const std::filesystem::path& path);
[[nodiscard]] std::vector<std::int64_t> ParseSecondsTimestamps(std::string_view text,
                                                               const std::filesystem::path& path);
[[nodiscard]] std::vector<std::int64_t> ParseTimestamps(std::string_view text,
                                                        const std::filesystem::path& path);

}  // namespace lidarclust::io
