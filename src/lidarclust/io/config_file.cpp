#include "lidarclust/io/config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <limits>
#include <stdexcept>
#include <string>

#include "lidarclust/io/atomic_file.hpp"

namespace lidarclust::io {
namespace {

nlohmann::json ScalarToJson(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return text;  // quoted: always a string
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  if (text == "null" || text == "~" || text.empty()) return nullptr;
  long long integer = 0;
  const char* end = text.data() + text.size();
  if (auto [ptr, ec] = std::from_chars(text.data(), end, integer);
      ec == std::errc() && ptr == end) {
    return integer;
  }
  double real = 0.0;
  if (auto [ptr, ec] = std::from_chars(text.data(), end, real); ec == std::errc() && ptr == end) {
    return real;
  }
  if (text == ".inf" || text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-.inf" || text == "-inf") return -std::numeric_limits<double>::infinity();
  return text;
}

/// Values a YAML config may expand to. A config has about a hundred; aliases of aliases ("billion
/// laughs": 8 lines of `&b [*a, *a, ...]`) would otherwise expand to 10^8 and more.
constexpr std::size_t kMaxYamlValues = 10'000;

/// Nesting a YAML config may have (it has 4); an alias inside its own anchor ("&a [*a]") is a
/// cycle that would otherwise recurse until the stack overflows.
constexpr int kMaxYamlDepth = 64;

/// Thrown by YamlToJson past kMaxYamlValues or kMaxYamlDepth (ReadConfigFile names the file).
struct TooManyValues {};
struct TooDeep {};

nlohmann::json YamlToJson(const YAML::Node& node, std::size_t& values, int depth = 0) {
  if (++values > kMaxYamlValues) throw TooManyValues{};
  if (depth > kMaxYamlDepth) throw TooDeep{};
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json object = nlohmann::json::object();
      for (const auto& entry : node)
        object[entry.first.as<std::string>()] = YamlToJson(entry.second, values, depth + 1);
      return object;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json array = nlohmann::json::array();
      for (const auto& item : node) array.push_back(YamlToJson(item, values, depth + 1));
      return array;
    }
    case YAML::NodeType::Scalar:
      return ScalarToJson(node);
    default:
      return nullptr;
  }
}

}  // namespace

nlohmann::json ReadConfigFile(const std::filesystem::path& path) {
  return ParseConfigFile(ReadWholeFile(path), path);
}

nlohmann::json ParseConfigFile(std::string_view text, const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  nlohmann::json j;
  if (ext == ".json") {
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      // parse_error, and out_of_range for a number beyond double ("1e999").
      throw std::runtime_error(path.string() + ": not valid JSON: " + e.what());
    }
  } else {
    try {
      std::size_t values = 0;
      j = YamlToJson(YAML::Load(std::string(text)), values);
    } catch (const TooDeep&) {
      throw std::runtime_error(path.string() + ": nested more than " +
                               std::to_string(kMaxYamlDepth) +
                               " levels deep (or an alias inside its own anchor)");
    } catch (const TooManyValues&) {
      throw std::runtime_error(path.string() + ": more than " + std::to_string(kMaxYamlValues) +
                               " values once its aliases are expanded (not a config)");
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(e.mark.line + 1) +
                               ": not valid YAML: " + e.msg);
    }
  }
  if (!j.is_object()) {
    throw std::runtime_error(path.string() + ": a config must be a mapping of settings");
  }
  return j;
}

}  // namespace lidarclust::io
