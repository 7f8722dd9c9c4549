#include "lidarclust/io/timestamps.hpp"

#include <fmt/core.h>

#include "lidarclust/io/atomic_file.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lidarclust::io {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

/// Parses exactly `digits` decimal digits at `text[at]`.
bool Digits(std::string_view text, std::size_t at, std::size_t digits, int& value) {
  if (at + digits > text.size()) return false;
  value = 0;
  for (std::size_t i = at; i < at + digits; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    value = value * 10 + (text[i] - '0');
  }
  return true;
}

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

bool ParseSecondsNs(std::string_view text, std::int64_t& ns) {
  double seconds = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, seconds);
  // |seconds| < 9.2e9 keeps the nanoseconds inside int64.
  if (ec != std::errc() || ptr != end || !std::isfinite(seconds) || std::abs(seconds) > 9.2e9) {
    return false;
  }
  ns = std::llround(seconds * 1e9);
  return true;
}

/// Reads non-blank lines through `parse`, checking strict increase.
std::vector<std::int64_t> ParseLines(
    std::string_view file_text, const std::filesystem::path& path,
    const std::function<bool(std::string_view, std::int64_t&)>& parse, std::string_view expected) {
  std::istringstream in{std::string(file_text)};
  std::vector<std::int64_t> times;
  std::string line;
  int line_no = 0;
  int previous_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = Trim(line);
    if (text.empty()) continue;
    std::int64_t ns = 0;
    if (!parse(text, ns)) {
      throw std::runtime_error(fmt::format("{}:{}: expected {}, got '{}'", path.string(), line_no,
                                           expected, text.substr(0, 60)));
    }
    if (!times.empty() && ns <= times.back()) {
      throw std::runtime_error(fmt::format(
          "{}:{}: time is {} line {} (timestamps must be strictly increasing)", path.string(),
          line_no, ns == times.back() ? "the same as on" : "before that of", previous_line));
    }
    times.push_back(ns);
    previous_line = line_no;
  }
  if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
  return times;
}

}  // namespace

bool ParseDateTimeNs(std::string_view text, std::int64_t& ns) {
  // YYYY-MM-DD HH:MM:SS, then optionally '.' and 1..9 digits.
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  if (text.size() < 19 || !Digits(text, 0, 4, year) || text[4] != '-' ||
      !Digits(text, 5, 2, month) || text[7] != '-' || !Digits(text, 8, 2, day) || text[10] != ' ' ||
      !Digits(text, 11, 2, hour) || text[13] != ':' || !Digits(text, 14, 2, minute) ||
      text[16] != ':' || !Digits(text, 17, 2, second)) {
    return false;
  }
  std::int64_t fraction_ns = 0;
  if (text.size() > 19) {
    const std::size_t digits = text.size() - 20;
    if (text[19] != '.' || digits < 1 || digits > 9) return false;
    int value = 0;
    if (!Digits(text, 20, digits, value)) return false;
    fraction_ns = value;
    for (std::size_t i = digits; i < 9; ++i) fraction_ns *= 10;
  }
  const std::chrono::year_month_day date{std::chrono::year{year},
                                         std::chrono::month{static_cast<unsigned>(month)},
                                         std::chrono::day{static_cast<unsigned>(day)}};
  if (!date.ok() || hour > 23 || minute > 59 || second > 59) return false;
  const std::int64_t days = std::chrono::sys_days{date}.time_since_epoch().count();
  const std::int64_t seconds = ((days * 24 + hour) * 60 + minute) * 60 + second;
  // int64 nanoseconds span 1677-09-21 .. 2262-04-11: refuse what would overflow.
  std::int64_t whole_ns = 0;
  return !__builtin_mul_overflow(seconds, kNsPerSecond, &whole_ns) &&
         !__builtin_add_overflow(whole_ns, fraction_ns, &ns);
}

std::vector<std::int64_t> ReadKittiTimestamps(const std::filesystem::path& path) {
  return ParseKittiTimestamps(ReadWholeFile(path), path);
}

std::vector<std::int64_t> ReadSecondsTimestamps(const std::filesystem::path& path) {
  return ParseSecondsTimestamps(ReadWholeFile(path), path);
}

std::vector<std::int64_t> ReadTimestamps(const std::filesystem::path& path) {
  return ParseTimestamps(ReadWholeFile(path), path);
}

std::vector<std::int64_t> ParseKittiTimestamps(std::string_view text,
                                               const std::filesystem::path& path) {
  return ParseLines(text, path, ParseDateTimeNs, "a date-time 'YYYY-MM-DD HH:MM:SS.fffffffff'");
}

std::vector<std::int64_t> ParseSecondsTimestamps(std::string_view text,
                                                 const std::filesystem::path& path) {
  return ParseLines(text, path, ParseSecondsNs, "a time in seconds");
}

std::vector<std::int64_t> ParseTimestamps(std::string_view file_text,
                                          const std::filesystem::path& path) {
  std::istringstream in{std::string(file_text)};
  std::string line;
  while (std::getline(in, line)) {
    const std::string_view text = Trim(line);
    if (text.empty()) continue;
    // A date-time starts "YYYY-" where a number of seconds never has a '-' at index 4.
    if (text.size() >= 19 && text[4] == '-' && text[10] == ' ') {
      return ParseKittiTimestamps(file_text, path);
    }
    return ParseSecondsTimestamps(file_text, path);
  }
  return {};
}

}  // namespace lidarclust::io
