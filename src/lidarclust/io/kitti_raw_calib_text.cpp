#include "lidarclust/io/kitti_raw_calib_text.hpp"

#include <fmt/core.h>

#include "lidarclust/io/atomic_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace lidarclust::io::detail {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::vector<std::string> SplitTokens(std::string_view text) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsSpace(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !IsSpace(text[i])) ++i;
    if (i > start) tokens.emplace_back(text.substr(start, i - start));
  }
  return tokens;
}

}  // namespace

void FailAtLine(const std::filesystem::path& path, int line, std::string_view what) {
  throw std::runtime_error(fmt::format("{}:{}: {}", path.string(), line, what));
}

std::vector<CalibLine> ReadCalibLines(const std::filesystem::path& path) {
  return ParseCalibLines(ReadWholeFile(path), path);
}

std::vector<CalibLine> ParseCalibLines(std::string_view file_text,
                                       const std::filesystem::path& path) {
  std::istringstream in{std::string(file_text)};
  std::vector<CalibLine> lines;
  std::map<std::string, int, std::less<>> first_line_of_key;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    const std::string_view view(text);
    std::size_t begin = 0;
    while (begin < view.size() && IsSpace(view[begin])) ++begin;
    if (begin == view.size()) continue;
    const std::size_t colon = view.find(':', begin);
    const std::string_view key =
        colon == std::string_view::npos ? std::string_view() : view.substr(begin, colon - begin);
    const bool key_ok = !key.empty() && std::none_of(key.begin(), key.end(), IsSpace);
    if (!key_ok) {
      FailAtLine(path, line_no,
                 fmt::format("expected 'KEY: values', got '{}'", view.substr(begin, 40)));
    }
    if (const auto it = first_line_of_key.find(key); it != first_line_of_key.end()) {
      FailAtLine(path, line_no, fmt::format("{} given twice (first on line {})", key, it->second));
    }
    first_line_of_key.emplace(std::string(key), line_no);
    lines.push_back({std::string(key), SplitTokens(view.substr(colon + 1)), line_no});
  }
  if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
  return lines;
}

std::vector<double> CalibNumbers(const CalibLine& line, std::size_t count,
                                 const std::filesystem::path& path) {
  if (line.tokens.size() != count) {
    FailAtLine(path, line.line,
               fmt::format("{} has {} values, expected {}", line.key, line.tokens.size(), count));
  }
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string& token = line.tokens[i];
    const char* begin = token.data();
    const char* end = token.data() + token.size();
    if (begin != end && *begin == '+') ++begin;  // from_chars rejects a leading '+'
    const auto [ptr, ec] = std::from_chars(begin, end, values[i]);
    if (ec != std::errc() || ptr != end) {
      FailAtLine(path, line.line, fmt::format("{}: '{}' is not a number", line.key, token));
    }
    if (!std::isfinite(values[i])) {
      FailAtLine(path, line.line, fmt::format("{}: '{}' is not finite", line.key, token));
    }
  }
  return values;
}

}  // namespace lidarclust::io::detail
