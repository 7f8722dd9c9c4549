#include "lidarclust/io/kitti_object.hpp"

#include <fmt/core.h>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/rotation.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace lidarclust::io {
namespace {

/// Splits a line at spaces and tabs (a trailing '\r' of CRLF files is whitespace too).
std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

[[noreturn]] void Fail(const std::filesystem::path& path, int line, std::string_view what) {
  throw std::runtime_error(fmt::format("{}:{}: {}", path.string(), line, what));
}

/// Parses a whole token as a finite number of type T (float, double or int).
template <typename T>
T ParseNumber(std::string_view token, const std::filesystem::path& path, int line,
              std::string_view field) {
  T value{};
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (!token.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) {
    Fail(path, line, fmt::format("{}: '{}' is not a number", field, token));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value))
      Fail(path, line, fmt::format("{}: '{}' is not finite", field, token));
  }
  return value;
}

}  // namespace

Eigen::Matrix4d KittiObjectCalib::T_cam_velo() const {
  Eigen::Matrix4d rect = Eigen::Matrix4d::Identity();
  rect.topLeftCorner<3, 3>() = R0_rect;
  Eigen::Matrix4d velo_to_cam = Eigen::Matrix4d::Identity();
  velo_to_cam.topRows<3>() = Tr_velo_to_cam;
  return rect * velo_to_cam;
}

KittiObjectCalib ReadKittiObjectCalib(const std::filesystem::path& path) {
  return ParseKittiObjectCalib(ReadWholeFile(path), path);
}

KittiObjectCalib ParseKittiObjectCalib(std::string_view text, const std::filesystem::path& path) {
  std::istringstream in{std::string(text)};
  KittiObjectCalib calib;
  // The keys of the devkit's object calibration files; values are row-major.
  constexpr std::array<std::string_view, 7> kKeys{
      "P0", "P1", "P2", "P3", "R0_rect", "Tr_velo_to_cam", "Tr_imu_to_velo"};
  std::map<std::string_view, int> seen_at_line;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto fields = SplitFields(line);
    if (fields.empty()) continue;
    std::string_view key = fields[0];
    if (key.size() < 2 || key.back() != ':') {
      Fail(path, line_no, fmt::format("expected 'KEY: values', got '{}'", key));
    }
    key.remove_suffix(1);
    const auto* known = std::find(kKeys.begin(), kKeys.end(), key);
    if (known == kKeys.end()) Fail(path, line_no, fmt::format("unknown calibration key '{}'", key));
    if (const auto it = seen_at_line.find(*known); it != seen_at_line.end()) {
      Fail(path, line_no, fmt::format("{} given twice (first on line {})", key, it->second));
    }
    seen_at_line[*known] = line_no;
    const std::size_t expected = key == "R0_rect" ? 9 : 12;
    if (fields.size() - 1 != expected) {
      Fail(path, line_no,
           fmt::format("{} has {} values, expected {}", key, fields.size() - 1, expected));
    }
    std::array<double, 12> v{};
    for (std::size_t i = 0; i < expected; ++i) {
      v[i] = ParseNumber<double>(fields[i + 1], path, line_no, key);
    }
    if (key == "R0_rect") {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) calib.R0_rect(r, c) = v[3 * r + c];
      continue;
    }
    Eigen::Matrix<double, 3, 4> m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
    if (key == "P0") calib.P0 = m;
    if (key == "P1") calib.P1 = m;
    if (key == "P2") calib.P2 = m;
    if (key == "P3") calib.P3 = m;
    if (key == "Tr_velo_to_cam") calib.Tr_velo_to_cam = m;
    if (key == "Tr_imu_to_velo") calib.Tr_imu_to_velo = m;
  }
  if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
  for (const std::string_view name : kKeys) {
    if (!seen_at_line.contains(name)) {
      throw std::runtime_error(fmt::format("{}: missing calibration key '{}' ({} lines read)",
                                           path.string(), name, line_no));
    }
  }
  // The two matrices the velodyne -> camera transform is made of must be rotations (KITTI's
  // carry 7 significant digits: orthonormal to about 1e-7), or every projection is wrong
  // (or, for huge finite values, infinite).
  const auto check_rotation = [&](std::string_view name, const Eigen::Matrix3d& R) {
    if (!IsRotation(R)) {
      Fail(path, seen_at_line.at(name),
           fmt::format("{}{} is not a rotation (not orthonormal to 1e-5, or a reflection)", name,
                       name == "R0_rect" ? "" : "'s left 3 x 3 block"));
    }
  };
  check_rotation("R0_rect", calib.R0_rect);
  check_rotation("Tr_velo_to_cam", calib.Tr_velo_to_cam.leftCols<3>());
  if (!calib.T_cam_velo().allFinite()) {
    Fail(path, seen_at_line.at("Tr_velo_to_cam"),
         "Tr_velo_to_cam's translation is too large (R0_rect * Tr_velo_to_cam is not finite)");
  }
  return calib;
}

std::vector<KittiObject> ReadKittiLabels(const std::filesystem::path& path) {
  return ParseKittiLabels(ReadWholeFile(path), path);
}

std::vector<KittiObject> ParseKittiLabels(std::string_view text,
                                          const std::filesystem::path& path) {
  std::istringstream in{std::string(text)};
  std::vector<KittiObject> objects;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto f = SplitFields(line);
    if (f.empty()) continue;
    if (f.size() != 15 && f.size() != 16) {
      Fail(path, line_no, fmt::format("{} fields, expected 15 (16 with a score)", f.size()));
    }
    const auto num = [&](std::size_t i, std::string_view name) {
      return ParseNumber<float>(f[i], path, line_no, name);
    };
    KittiObject o;
    o.type = std::string(f[0]);
    o.truncated = num(1, "truncated");
    o.occluded = ParseNumber<int>(f[2], path, line_no, "occluded");
    if (o.occluded < -1 || o.occluded > 3) {
      Fail(path, line_no, fmt::format("occluded: {} is outside -1..3", o.occluded));
    }
    o.alpha = num(3, "alpha");
    o.box_2d = {num(4, "bbox left"), num(5, "bbox top"), num(6, "bbox right"),
                num(7, "bbox bottom")};
    o.h = num(8, "height");
    o.w = num(9, "width");
    o.l = num(10, "length");
    o.location = {num(11, "location x"), num(12, "location y"), num(13, "location z")};
    o.rotation_y = num(14, "rotation_y");
    if (f.size() == 16) o.score = num(15, "score");
    objects.push_back(std::move(o));
  }
  if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
  return objects;
}

ImageSize ReadPngSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  if (in.gcount() != static_cast<std::streamsize>(head.size())) {
    throw std::runtime_error(path.string() + ": too short for a PNG header");
  }
  // PNG spec 5.2 and 11.2.2: 8-byte signature, then the IHDR chunk (length, "IHDR", width,
  // height as big-endian uint32).
  constexpr std::array<unsigned char, 8> kSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (!std::equal(kSignature.begin(), kSignature.end(), head.begin()) || head[12] != 'I' ||
      head[13] != 'H' || head[14] != 'D' || head[15] != 'R') {
    throw std::runtime_error(path.string() + ": not a PNG file (no PNG signature and IHDR)");
  }
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{head[at]} << 24) | (std::uint32_t{head[at + 1]} << 16) |
           (std::uint32_t{head[at + 2]} << 8) | std::uint32_t{head[at + 3]};
  };
  const std::uint32_t width = be32(16);
  const std::uint32_t height = be32(20);
  if (width == 0 || height == 0 || width > (1U << 31) - 1 || height > (1U << 31) - 1) {
    throw std::runtime_error(
        fmt::format("{}: PNG size {} x {} is not valid", path.string(), width, height));
  }
  return {static_cast<int>(width), static_cast<int>(height)};
}

}  // namespace lidarclust::io
