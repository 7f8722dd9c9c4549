#include "lidarclust/fusion/detection_files.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "lidarclust/io/atomic_file.hpp"

namespace lidarclust::fusion {
namespace {

/// label_2 types in the order of the KITTI object devkit's readme.txt.
constexpr std::array<std::string_view, 8> kKittiTypes{
    "Car", "Van", "Truck", "Pedestrian", "Person_sitting", "Cyclist", "Tram", "Misc"};

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

void CheckBox(const Eigen::Vector4f& box, const std::string& where) {
  if (!box.allFinite()) throw std::runtime_error(where + "box is not finite");
  if (box[2] < box[0] || box[3] < box[1]) {
    throw std::runtime_error(where + "box has right < left or bottom < top");
  }
}

std::string Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(Trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

float ParseFloat(const std::string& text, const std::string& where) {
  float v = 0.0F;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw std::runtime_error(where + "'" + text + "' is not a finite number");
  }
  return v;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

int KittiTypeIndex(std::string_view type) {
  const std::string lower = Lower(std::string(type));
  for (std::size_t i = 0; i < kKittiTypes.size(); ++i) {
    if (Lower(std::string(kKittiTypes[i])) == lower) return static_cast<int>(i);
  }
  return -1;
}

std::string_view KittiTypeName(int index) {
  return index >= 0 && static_cast<std::size_t>(index) < kKittiTypes.size()
             ? kKittiTypes[static_cast<std::size_t>(index)]
             : std::string_view();
}

std::vector<Detection> DetectionsFromProjectedBoxes(const std::vector<io::KittiObject>& objects,
                                                    const Eigen::Matrix<double, 3, 4>& P2,
                                                    io::ImageSize image_size) {
  constexpr double kMinDepthM = 0.1;
  std::vector<Detection> out;
  for (const io::KittiObject& o : objects) {
    const int id = KittiTypeIndex(o.type);
    if (id < 0) continue;
    // Corners as in the devkit's computeBox3D: x = +-l/2, y = 0 or -h, z = +-w/2, rotated by
    // rotation_y about the camera y axis, moved to the bottom centre.
    const double c = std::cos(static_cast<double>(o.rotation_y));
    const double s = std::sin(static_cast<double>(o.rotation_y));
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    bool in_front = true;
    for (int corner = 0; corner < 8; ++corner) {
      const double x = (corner & 1 ? 0.5 : -0.5) * o.l;
      const double y = corner & 2 ? -static_cast<double>(o.h) : 0.0;
      const double z = (corner & 4 ? 0.5 : -0.5) * o.w;
      const Eigen::Vector3d p(c * x + s * z + o.location.x(), y + o.location.y(),
                              -s * x + c * z + o.location.z());
      if (p.z() < kMinDepthM) in_front = false;
      const Eigen::Vector3d uvw = P2.leftCols<3>() * p + P2.col(3);
      const Eigen::Vector2d px = uvw.head<2>() / uvw.z();
      lo = lo.cwiseMin(px);
      hi = hi.cwiseMax(px);
    }
    if (!in_front) continue;
    const Eigen::Vector4f box(
        static_cast<float>(std::clamp(lo.x(), 0.0, static_cast<double>(image_size.width))),
        static_cast<float>(std::clamp(lo.y(), 0.0, static_cast<double>(image_size.height))),
        static_cast<float>(std::clamp(hi.x(), 0.0, static_cast<double>(image_size.width))),
        static_cast<float>(std::clamp(hi.y(), 0.0, static_cast<double>(image_size.height))));
    if (box[2] <= box[0] || box[3] <= box[1]) continue;
    out.push_back({box, id, o.type, 1.0F});
  }
  return out;
}

std::vector<Detection> DetectionsFromKittiLabels(const std::vector<io::KittiObject>& objects) {
  std::vector<Detection> out;
  for (const io::KittiObject& o : objects) {
    const int id = KittiTypeIndex(o.type);
    if (id < 0) continue;
    out.push_back({o.box_2d, id, o.type, o.score.value_or(1.0F)});
  }
  return out;
}

std::vector<Detection> ReadKittiLabelDetections(const std::filesystem::path& path) {
  return DetectionsFromKittiLabels(io::ReadKittiLabels(path));
}

std::vector<Detection> ReadDetectionsJson(const std::filesystem::path& path) {
  return ParseDetectionsJson(io::ReadWholeFile(path), path);
}

std::vector<Detection> ParseDetectionsJson(std::string_view text,
                                           const std::filesystem::path& path) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) Fail(path, "not valid JSON");
  const nlohmann::json* list = &j;
  if (j.is_object()) {
    if (!j.contains("detections")) Fail(path, "no \"detections\" array");
    list = &j.at("detections");
  }
  if (!list->is_array()) Fail(path, "\"detections\" is not an array");
  std::vector<Detection> out;
  for (std::size_t k = 0; k < list->size(); ++k) {
    const nlohmann::json& e = (*list)[k];
    const std::string where = path.string() + ": detection " + std::to_string(k) + ": ";
    if (!e.is_object()) throw std::runtime_error(where + "not an object");
    const auto box = e.find("box");
    if (box == e.end() || !box->is_array() || box->size() != 4 ||
        !std::all_of(box->begin(), box->end(), [](const auto& v) { return v.is_number(); })) {
      throw std::runtime_error(where + "\"box\" must be [left, top, right, bottom]");
    }
    const auto cls = e.find("class");
    if (cls == e.end() || !cls->is_string()) {
      throw std::runtime_error(where + "\"class\" must be a string");
    }
    Detection d;
    for (int i = 0; i < 4; ++i) d.box[i] = (*box)[static_cast<std::size_t>(i)].get<float>();
    CheckBox(d.box, where);
    d.class_name = cls->get<std::string>();
    d.class_id = -1;
    if (const auto id = e.find("class_id"); id != e.end()) {
      if (!id->is_number_integer()) throw std::runtime_error(where + "\"class_id\" not an integer");
      d.class_id = id->get<int>();
    }
    if (const auto s = e.find("score"); s != e.end()) {
      if (!s->is_number() || !std::isfinite(s->get<double>())) {
        throw std::runtime_error(where + "\"score\" must be a finite number");
      }
      d.score = s->get<float>();
    }
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<Detection> ReadDetectionsCsv(const std::filesystem::path& path) {
  return ParseDetectionsCsv(io::ReadWholeFile(path), path);
}

std::vector<Detection> ParseDetectionsCsv(std::string_view text,
                                          const std::filesystem::path& path) {
  std::istringstream in{std::string(text)};
  std::string line;
  std::map<std::string, std::size_t> column;
  std::size_t fields = 0;
  std::vector<Detection> out;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const std::vector<std::string> f = SplitCommas(trimmed);
    const std::string where = path.string() + ":" + std::to_string(number) + ": ";
    if (column.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) column[Lower(f[i])] = i;
      for (const char* name : {"left", "top", "right", "bottom", "class"}) {
        if (!column.contains(name)) {
          throw std::runtime_error(where + "header lacks the column '" + name + "'");
        }
      }
      fields = f.size();
      continue;
    }
    if (f.size() != fields) {
      throw std::runtime_error(where + std::to_string(f.size()) + " fields, the header has " +
                               std::to_string(fields));
    }
    Detection d;
    const char* sides[] = {"left", "top", "right", "bottom"};
    for (int i = 0; i < 4; ++i) d.box[i] = ParseFloat(f[column.at(sides[i])], where);
    CheckBox(d.box, where);
    d.class_name = f[column.at("class")];
    d.class_id = -1;
    if (const auto it = column.find("score"); it != column.end()) {
      d.score = ParseFloat(f[it->second], where);
    }
    if (const auto it = column.find("class_id"); it != column.end()) {
      const std::string& t = f[it->second];
      const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), d.class_id);
      if (ec != std::errc() || ptr != t.data() + t.size()) {
        std::string message = where;
        message += "class_id '" + t + "' is not an integer";
        throw std::runtime_error(message);
      }
    }
    out.push_back(std::move(d));
  }
  if (column.empty()) Fail(path, "no header line");
  return out;
}

std::vector<Detection> ReadDetectionsFile(const std::filesystem::path& path) {
  const std::string ext = Lower(path.extension().string());
  if (ext == ".json") return ReadDetectionsJson(path);
  if (ext == ".csv") return ReadDetectionsCsv(path);
  if (ext == ".txt") return ReadKittiLabelDetections(path);
  Fail(path, "unknown detections format (expected .json, .csv or a label_2 .txt)");
}

}  // namespace lidarclust::fusion
