#include "lidarclust/io/pcd_header.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>

#include "lidarclust/io/text_scan.hpp"

namespace lidarclust::io::detail {
namespace {

// The header keywords of PCD v0.7 (pointclouds.org, "The PCD (Point Cloud Data) file format").
constexpr std::string_view kKeywords[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",  "COUNT",
                                          "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS"};
// Larger COUNT values are refused so that sizes never overflow.
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 24;

struct Entry {
  std::size_t line = 0;
  std::vector<std::string_view> values;
};

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::filesystem::path& path)
      : bytes_(bytes), path_(path) {}

  PcdHeader Parse() {
    LineScanner lines(bytes_);
    bool found_data = false;
    while (const auto line = lines.Next()) {
      std::string_view rest = *line;
      const std::string_view keyword = PopToken(&rest);
      if (keyword.empty() || keyword.front() == '#') continue;
      Entry entry{lines.Line(), {}};
      for (auto v = PopToken(&rest); !v.empty(); v = PopToken(&rest)) entry.values.push_back(v);
      if (keyword == "DATA") {
        ParseData(entry);
        header_.data_offset = lines.Offset();
        header_.data_line = lines.Line() + 1;
        found_data = true;
        break;
      }
      if (std::find(std::begin(kKeywords), std::end(kKeywords), keyword) == std::end(kKeywords)) {
        Fail(entry.line, "unknown PCD header keyword " + Quoted(keyword) +
                             " (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, "
                             "VIEWPOINT, POINTS or DATA)");
      }
      if (const auto it = entries_.find(keyword); it != entries_.end()) {
        Fail(entry.line, std::string(keyword) + " given twice (first on line " +
                             std::to_string(it->second.line) + ")");
      }
      entries_.emplace(keyword, std::move(entry));
    }
    if (!found_data) Fail(lines.Line(), "the PCD header has no DATA line");
    CheckVersionAndViewpoint();
    BuildFields();
    BuildShape();
    return std::move(header_);
  }

 private:
  [[noreturn]] void Fail(std::size_t line, const std::string& what) const {
    throw std::runtime_error(path_.string() + ":" + std::to_string(line) + ": " + what);
  }

  [[nodiscard]] const Entry& Require(std::string_view keyword, std::size_t data_line) const {
    const auto it = entries_.find(keyword);
    if (it == entries_.end()) {
      Fail(data_line, "the PCD header has no " + std::string(keyword) + " line");
    }
    return it->second;
  }

  [[nodiscard]] std::uint64_t SingleCount(std::string_view keyword) const {
    const Entry& e = Require(keyword, header_.data_line - 1);
    const auto value = e.values.size() == 1 ? ParseCount(e.values[0]) : std::nullopt;
    if (!value) Fail(e.line, std::string(keyword) + " needs one non-negative integer");
    return *value;
  }

  void ParseData(const Entry& e) {
    const std::string_view v = e.values.size() == 1 ? e.values[0] : std::string_view{};
    if (v == "ascii") {
      header_.data = PcdData::kAscii;
    } else if (v == "binary") {
      header_.data = PcdData::kBinary;
    } else if (v == "binary_compressed") {
      header_.data = PcdData::kBinaryCompressed;
    } else {
      Fail(e.line, "unknown DATA " + Quoted(v) + " (expected ascii, binary or binary_compressed)");
    }
  }

  void CheckVersionAndViewpoint() const {
    if (const auto it = entries_.find("VERSION"); it != entries_.end()) {
      const auto& v = it->second.values;
      if (v.size() != 1 || (v[0] != "0.7" && v[0] != ".7")) {
        Fail(it->second.line, "PCD VERSION " + (v.empty() ? std::string("''") : Quoted(v[0])) +
                                  " is not supported (only 0.7)");
      }
    }
    if (const auto it = entries_.find("VIEWPOINT"); it != entries_.end()) {
      const auto& v = it->second.values;
      bool ok = v.size() == 7;
      for (const auto token : v) {
        const auto value = ParseScalar(token, ScalarType::kFloat64);
        ok = ok && value && std::isfinite(*value);
      }
      if (!ok) Fail(it->second.line, "VIEWPOINT needs 7 finite numbers (tx ty tz qw qx qy qz)");
    }
  }

  void BuildFields() {
    const std::size_t end = header_.data_line - 1;
    const Entry& names = Require("FIELDS", end);
    const Entry& sizes = Require("SIZE", end);
    const Entry& types = Require("TYPE", end);
    const auto counts_it = entries_.find("COUNT");
    const std::size_t n = names.values.size();
    if (n == 0) Fail(names.line, "FIELDS lists no field");
    const auto check_length = [&](const Entry& e, std::string_view keyword) {
      if (e.values.size() != n) {
        Fail(e.line, std::string(keyword) + " has " + std::to_string(e.values.size()) +
                         " entries but FIELDS has " + std::to_string(n));
      }
    };
    check_length(sizes, "SIZE");
    check_length(types, "TYPE");
    if (counts_it != entries_.end()) check_length(counts_it->second, "COUNT");
    for (std::size_t i = 0; i < n; ++i) {
      PcdField field;
      field.name = std::string(names.values[i]);
      if (field.name != "_" && header_.Find(field.name) != nullptr) {
        Fail(names.line, "field " + Quoted(field.name) + " is listed twice");
      }
      const auto size = ParseCount(sizes.values[i]);
      if (!size) Fail(sizes.line, "SIZE " + Quoted(sizes.values[i]) + " is not a number");
      const std::string_view letter = types.values[i];
      const auto type = letter.size() == 1 ? PcdScalarType(letter[0], *size) : std::nullopt;
      if (!type) {
        Fail(types.line, "field " + Quoted(field.name) + ": TYPE " + Quoted(letter) +
                             " with SIZE " + std::to_string(*size) +
                             " is not a PCD type (I or U: 1, 2, 4, 8 "
                             "bytes; F: 4, 8)");
      }
      field.type = *type;
      if (counts_it != entries_.end()) {
        const auto count = ParseCount(counts_it->second.values[i]);
        if (!count || *count == 0 || *count > kMaxCount) {
          Fail(counts_it->second.line, "field " + Quoted(field.name) + ": COUNT " +
                                           Quoted(counts_it->second.values[i]) +
                                           " is not a count from 1 to 2^24");
        }
        field.count = *count;
      }
      field.offset = header_.point_size;
      header_.point_size += ScalarSize(field.type) * field.count;
      header_.values_per_point += field.count;
      header_.fields.push_back(std::move(field));
    }
    for (const char* axis : {"x", "y", "z"}) {
      const PcdField* f = header_.Find(axis);
      if (f == nullptr) Fail(names.line, std::string("FIELDS has no ") + axis);
      if (f->count != 1 || !IsFloatType(f->type)) {
        Fail(types.line, std::string("field ") + axis + " must be one float (F 4 or F 8), not " +
                             std::to_string(f->count) + " x " + std::string(ScalarName(f->type)));
      }
    }
  }

  void BuildShape() {
    const std::uint64_t width = SingleCount("WIDTH");
    const std::uint64_t height = SingleCount("HEIGHT");
    const std::uint64_t points = SingleCount("POINTS");
    const std::size_t points_line = entries_.at("POINTS").line;
    if (points > UINT32_MAX) Fail(points_line, "POINTS " + std::to_string(points) + " > 2^32 - 1");
    if (width > UINT32_MAX || height > UINT32_MAX || width * height != points) {
      Fail(points_line, "POINTS " + std::to_string(points) + " is not WIDTH x HEIGHT = " +
                            std::to_string(width) + " x " + std::to_string(height));
    }
    header_.width = width;
    header_.height = height;
    header_.points = points;
  }

  std::string_view bytes_;
  const std::filesystem::path& path_;
  std::map<std::string_view, Entry, std::less<>> entries_;
  PcdHeader header_;
};

}  // namespace

const PcdField* PcdHeader::Find(std::string_view name) const {
  for (const auto& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

PcdHeader ParsePcdHeader(std::string_view bytes, const std::filesystem::path& path) {
  return HeaderParser(bytes, path).Parse();
}

bool LooksLikePcd(std::string_view prefix) {
  LineScanner lines(prefix);
  while (const auto line = lines.Next()) {
    if (line->starts_with("# .PCD")) return true;
    std::string_view rest = *line;
    const std::string_view keyword = PopToken(&rest);
    if (keyword.empty() || keyword.front() == '#') continue;
    return keyword == "VERSION" || keyword == "FIELDS";
  }
  return false;
}

}  // namespace lidarclust::io::detail
