#pragma once
/// The text layout shared by the KITTI calibration files (raw `calib_*.txt`, odometry
/// `calib.txt`): one `KEY: v1 v2 ...` line per entry, keys unique. Used by kitti_raw_calib.cpp
/// and odometry_calib.cpp.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace lidarclust::io::detail {

/// One `KEY: tokens` line of a calibration file.
struct CalibLine {
  /// The key without its colon.
  std::string key;
  /// The whitespace-separated tokens after the colon.
  std::vector<std::string> tokens;
  /// 1-based line number in the file.
  int line = 0;
};

/// Reads every non-blank line as `KEY: tokens` (CRLF and tabs allowed). Throws
/// std::runtime_error("<path>:<line>: ...") for a line without `KEY:` or a key given twice.
[[nodiscard]] std::vector<CalibLine> ReadCalibLines(const std::filesystem::path& path);
/// ReadCalibLines on text already in memory; `path` only names the file in errors.
[[nodiscard]] std::vector<CalibLine> ParseCalibLines(std::string_view file_text,
                                                     const std::filesystem::path& path);

/// The tokens of a line as exactly `count` finite numbers; throws std::runtime_error naming the
/// path, line and key when the count differs or a token is not a finite number.
[[nodiscard]] std::vector<double> CalibNumbers(const CalibLine& line, std::size_t count,
                                               const std::filesystem::path& path);

/// A row-major R x C matrix from a line of exactly R * C numbers (see CalibNumbers).
template <int R, int C>
[[nodiscard]] Eigen::Matrix<double, R, C> CalibMatrix(const CalibLine& line,
                                                      const std::filesystem::path& path) {
  const std::vector<double> v = CalibNumbers(line, std::size_t{R} * C, path);
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c)
      m(r, c) = v[static_cast<std::size_t>(r) * C + static_cast<std::size_t>(c)];
  return m;
}

/// Throws std::runtime_error("<path>:<line>: <what>").
[[noreturn]] void FailAtLine(const std::filesystem::path& path, int line, std::string_view what);

}  // namespace lidarclust::io::detail
