#pragma once
/// detail: strict two-way mapping between settings structs and JSON. Each struct lists its
/// fields once in a Visit(visitor, struct) function; the writer and the strict reader (unknown
/// keys and wrong types are errors naming the key path) both walk that list.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/core/sensor_presets.hpp"

namespace lidarclust::detail {

/// An enum's names, for JSON.
template <typename E>
using EnumNames = std::vector<std::pair<E, const char*>>;

/// Declared per enum type (found by argument-dependent lookup on a tag).
template <typename E>
struct EnumTag {};

/// Writes a struct's fields into a JSON object.
class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& j) : j_(j) { j_ = nlohmann::json::object(); }
  template <typename T>
  void operator()(const char* key, const T& value) {
    j_[key] = Write(value);
  }

 private:
  static nlohmann::json Write(bool v) { return v; }
  template <typename I>
  requires(std::is_integral_v<I> && !std::is_same_v<I, bool>) static nlohmann::json Write(I v) {
    return v;
  }
  static nlohmann::json Write(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return v;
  }
  static nlohmann::json Write(float v) { return Write(static_cast<double>(v)); }
  static nlohmann::json Write(const std::string& v) { return v; }
  static nlohmann::json Write(const SensorPreset& v) { return std::string(v.name); }
  static nlohmann::json Write(const Point3f& v) {
    return {Write(v.x()), Write(v.y()), Write(v.z())};
  }
  template <typename T, std::size_t N>
  static nlohmann::json Write(const std::array<T, N>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& item : v) a.push_back(Write(item));
    return a;
  }
  template <typename T>
  static nlohmann::json Write(const std::optional<T>& v) {
    return v ? Write(*v) : nlohmann::json(nullptr);
  }
  template <typename E>
  requires std::is_enum_v<E>
  static nlohmann::json Write(E v) {
    for (const auto& [value, name] : Names(EnumTag<E>{})) {
      if (value == v) return name;
    }
    return nullptr;
  }
  template <typename S>
  requires std::is_class_v<S>
  static nlohmann::json Write(const S& s) {
    nlohmann::json j;
    JsonWriter writer(j);
    Visit(writer, const_cast<S&>(s));
    return j;
  }
  nlohmann::json& j_;
};

/// Reads the keys present in a JSON object into a struct; missing keys keep their value.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object())
      throw std::invalid_argument(Where("") + ": expected a mapping of settings");
  }
  template <typename T>
  void operator()(const char* key, T& value) {
    seen_.insert(key);
    if (const auto it = j_.find(key); it != j_.end()) Read(*it, Where(key), value);
  }
  /// Throws for any key of the object that no field took.
  void CheckAllKeysKnown() const {
    for (const auto& item : j_.items()) {
      if (!seen_.count(item.key())) {
        throw std::invalid_argument("unknown setting '" + Where(item.key()) + "'");
      }
    }
  }

 private:
  [[nodiscard]] std::string Where(const std::string& key) const {
    if (key.empty()) return path_.empty() ? "<config>" : path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  [[noreturn]] static void Fail(const std::string& where, const char* what) {
    throw std::invalid_argument("setting '" + where + "': expected " + what);
  }
  static double Number(const nlohmann::json& j, const std::string& where) {
    if (j.is_number()) return j.get<double>();
    if (j.is_string()) {
      const auto s = j.get<std::string>();
      if (s == "inf" || s == "+inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
    }
    Fail(where, "a number");
  }
  static void Read(const nlohmann::json& j, const std::string& w, bool& v) {
    if (!j.is_boolean()) Fail(w, "true or false");
    v = j.get<bool>();
  }
  template <typename I>
  requires(std::is_integral_v<I> &&
           !std::is_same_v<I, bool>) static void Read(const nlohmann::json& j, const std::string& w,
                                                      I& v) {
    if (!j.is_number_integer()) Fail(w, "a whole number");
    if (std::is_unsigned_v<I> && !j.is_number_unsigned() && j.get<long long>() < 0) {
      Fail(w, "a non-negative whole number");
    }
    v = j.get<I>();
  }
  static void Read(const nlohmann::json& j, const std::string& w, double& v) { v = Number(j, w); }
  static void Read(const nlohmann::json& j, const std::string& w, float& v) {
    v = static_cast<float>(Number(j, w));
  }
  static void Read(const nlohmann::json& j, const std::string& w, std::string& v) {
    if (!j.is_string()) Fail(w, "a string");
    v = j.get<std::string>();
  }
  static void Read(const nlohmann::json& j, const std::string& w, SensorPreset& v) {
    if (!j.is_string()) Fail(w, "a sensor name");
    try {
      v = SensorPresetByName(j.get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("setting '" + w + "': " + e.what());
    }
  }
  static void Read(const nlohmann::json& j, const std::string& w, Point3f& v) {
    if (!j.is_array() || j.size() != 3) Fail(w, "[x, y, z]");
    for (int i = 0; i < 3; ++i) v[i] = static_cast<float>(Number(j[i], w));
  }
  template <typename T, std::size_t N>
  static void Read(const nlohmann::json& j, const std::string& w, std::array<T, N>& v) {
    if (!j.is_array() || j.size() != N) Fail(w, ("a list of " + std::to_string(N)).c_str());
    for (std::size_t i = 0; i < N; ++i) Read(j[i], w + "[" + std::to_string(i) + "]", v[i]);
  }
  template <typename T>
  static void Read(const nlohmann::json& j, const std::string& w, std::optional<T>& v) {
    if (j.is_null()) {
      v.reset();
      return;
    }
    T value{};
    Read(j, w, value);
    v = value;
  }
  template <typename E>
  requires std::is_enum_v<E>
  static void Read(const nlohmann::json& j, const std::string& w, E& v) {
    std::string allowed;
    for (const auto& [value, name] : Names(EnumTag<E>{})) {
      if (j.is_string() && j.get<std::string>() == name) {
        v = value;
        return;
      }
      allowed += allowed.empty() ? name : std::string(", ") + name;
    }
    throw std::invalid_argument("setting '" + w + "': expected one of " + allowed);
  }
  template <typename S>
  requires std::is_class_v<S>
  static void Read(const nlohmann::json& j, const std::string& w, S& s) {
    JsonReader reader(j, w);
    Visit(reader, s);
    reader.CheckAllKeysKnown();
  }
  const nlohmann::json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

}  // namespace lidarclust::detail
