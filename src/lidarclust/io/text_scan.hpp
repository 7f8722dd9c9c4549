#pragma once
/// Line and token scanning for the text formats (PCD headers and ascii data, PLY headers and
/// ascii data), counting lines for error messages, and shortest round-trip number printing.
/// Internal to the readers and writers.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace lidarclust::io::detail {

/// True for the whitespace that separates tokens inside a line (space, tab, CR, VT, FF).
[[nodiscard]] constexpr bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Splits text into lines ('\n'; a trailing '\r' is removed), numbering them.
class LineScanner {
 public:
  /// Scans `text`, whose first line has number `first_line`.
  explicit LineScanner(std::string_view text, std::size_t first_line = 1)
      : text_(text), next_line_(first_line) {}
  /// The next line, or nullopt at the end of the text.
  [[nodiscard]] std::optional<std::string_view> Next();
  /// Number of the line Next() returned last.
  [[nodiscard]] std::size_t Line() const { return next_line_ - 1; }
  /// Byte offset just after the line Next() returned last (after its '\n').
  [[nodiscard]] std::size_t Offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t next_line_;
};

/// Whitespace-separated tokens of text that may span lines, numbering the line of each token.
class TokenScanner {
 public:
  /// Scans `text`, whose first line has number `first_line`.
  explicit TokenScanner(std::string_view text, std::size_t first_line = 1)
      : text_(text), line_(first_line) {}
  /// The next token, or nullopt when only whitespace is left.
  [[nodiscard]] std::optional<std::string_view> Next();
  /// Line of the token Next() returned last (or of the end of the text).
  [[nodiscard]] std::size_t Line() const { return line_; }
  /// Bytes not yet scanned.
  [[nodiscard]] std::size_t Remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_;
};

/// The first whitespace-separated token of `*rest`, removed from it (empty when none is left).
[[nodiscard]] std::string_view PopToken(std::string_view* rest);

/// Parses a whole token as a non-negative integer (no sign, no spaces); nullopt otherwise.
[[nodiscard]] std::optional<std::uint64_t> ParseCount(std::string_view token);

/// A token quoted for an error message, cut to 40 characters, non-printable bytes as '?'.
[[nodiscard]] std::string Quoted(std::string_view token);

/// Appends the shortest text that parses back to exactly `value` ("nan", "inf" included).
void AppendFloat(std::string* out, float value);
/// Appends an integer in decimal.
void AppendInt(std::string* out, std::int64_t value);

}  // namespace lidarclust::io::detail
