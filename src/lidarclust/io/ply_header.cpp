#include "lidarclust/io/ply_header.hpp"

#include <stdexcept>

#include "lidarclust/io/text_scan.hpp"

namespace lidarclust::io::detail {
namespace {

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::filesystem::path& path)
      : bytes_(bytes), path_(path) {}

  PlyHeader Parse() {
    LineScanner lines(bytes_);
    const auto magic = lines.Next();
    if (!magic || *magic != "ply") Fail(1, "not a PLY file: the first line is not 'ply'");
    bool have_format = false;
    while (const auto line = lines.Next()) {
      std::string_view rest = *line;
      const std::string_view keyword = PopToken(&rest);
      const std::size_t at = lines.Line();
      if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
      if (keyword == "end_header") {
        if (!have_format) Fail(at, "the PLY header has no format line");
        header_.data_offset = lines.Offset();
        header_.data_line = at + 1;
        return std::move(header_);
      }
      if (keyword == "format") {
        if (have_format) Fail(at, "format given twice");
        ParseFormat(rest, at);
        have_format = true;
      } else if (keyword == "element") {
        ParseElement(rest, at);
      } else if (keyword == "property") {
        ParseProperty(rest, at);
      } else {
        Fail(at, "unknown PLY header keyword " + Quoted(keyword) +
                     " (expected format, comment, obj_info, element, property or end_header)");
      }
    }
    Fail(lines.Line(), "the PLY header has no end_header line");
  }

 private:
  [[noreturn]] void Fail(std::size_t line, const std::string& what) const {
    throw std::runtime_error(path_.string() + ":" + std::to_string(line) + ": " + what);
  }

  void ParseFormat(std::string_view rest, std::size_t at) {
    const std::string_view format = PopToken(&rest);
    const std::string_view version = PopToken(&rest);
    if (format == "binary_big_endian") {
      Fail(at,
           "format binary_big_endian PLY is not supported (only ascii and "
           "binary_little_endian)");
    }
    if (format != "ascii" && format != "binary_little_endian") {
      Fail(at, "unknown PLY format " + Quoted(format));
    }
    if (version != "1.0" || !PopToken(&rest).empty()) {
      Fail(at, "PLY format version " + Quoted(version) + " is not supported (only 1.0)");
    }
    header_.ascii = format == "ascii";
  }

  void ParseElement(std::string_view rest, std::size_t at) {
    PlyElement element;
    element.name = std::string(PopToken(&rest));
    const auto count = ParseCount(PopToken(&rest));
    if (element.name.empty() || !count || !PopToken(&rest).empty()) {
      Fail(at, "expected 'element <name> <count>'");
    }
    for (const auto& e : header_.elements) {
      if (e.name == element.name) Fail(at, "element " + Quoted(element.name) + " given twice");
    }
    element.count = *count;
    element.line = at;
    header_.elements.push_back(std::move(element));
  }

  [[nodiscard]] ScalarType Type(std::string_view name, std::size_t at) const {
    const auto type = PlyScalarType(name);
    if (!type) Fail(at, "unknown PLY property type " + Quoted(name));
    return *type;
  }

  void ParseProperty(std::string_view rest, std::size_t at) {
    if (header_.elements.empty()) Fail(at, "property before any element");
    PlyProperty property;
    std::string_view type = PopToken(&rest);
    if (type == "list") {
      property.is_list = true;
      property.count_type = Type(PopToken(&rest), at);
      if (IsFloatType(property.count_type)) Fail(at, "a list length must have an integer type");
      type = PopToken(&rest);
    }
    property.type = Type(type, at);
    property.name = std::string(PopToken(&rest));
    if (property.name.empty() || !PopToken(&rest).empty()) {
      Fail(at, "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
    }
    PlyElement& element = header_.elements.back();
    for (const auto& p : element.properties) {
      if (p.name == property.name) {
        Fail(at, "property " + Quoted(property.name) + " given twice in element " + element.name);
      }
    }
    element.properties.push_back(std::move(property));
  }

  std::string_view bytes_;
  const std::filesystem::path& path_;
  PlyHeader header_;
};

}  // namespace

bool PlyElement::HasLists() const {
  for (const auto& p : properties) {
    if (p.is_list) return true;
  }
  return false;
}

std::size_t PlyElement::MinBinarySize() const {
  std::size_t size = 0;
  for (const auto& p : properties) size += ScalarSize(p.is_list ? p.count_type : p.type);
  return size;
}

PlyHeader ParsePlyHeader(std::string_view bytes, const std::filesystem::path& path) {
  return HeaderParser(bytes, path).Parse();
}

bool LooksLikePly(std::string_view prefix) {
  return prefix.starts_with("ply\n") || prefix.starts_with("ply\r\n");
}

}  // namespace lidarclust::io::detail
