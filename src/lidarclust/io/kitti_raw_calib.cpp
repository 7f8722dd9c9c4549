#include "lidarclust/io/kitti_raw_calib.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/kitti_raw_calib_text.hpp"

namespace lidarclust::io {
namespace {

using detail::CalibLine;
using detail::CalibMatrix;
using detail::FailAtLine;

// The per-camera keys of calib_cam_to_cam.txt, without their `_xx` suffix.
constexpr std::array<std::string_view, 8> kCameraKeys{"S", "K",      "D",      "R",
                                                      "T", "S_rect", "R_rect", "P_rect"};

/// An image size written as two floats ("1.392000e+03 5.120000e+02"): whole positive numbers.
ImageSize ParseSize(const CalibLine& line, const std::filesystem::path& path) {
  const Eigen::Matrix<double, 1, 2> v = CalibMatrix<1, 2>(line, path);
  for (int i = 0; i < 2; ++i) {
    if (v(i) < 1.0 || v(i) > 1e6 || v(i) != std::floor(v(i))) {
      FailAtLine(path, line.line,
                 fmt::format("{}: size {} is not a positive whole number", line.key, v(i)));
    }
  }
  return {static_cast<int>(v(0)), static_cast<int>(v(1))};
}

/// Splits `K_02` into ("K", 2); returns false for keys that are not per-camera keys.
bool SplitCameraKey(std::string_view key, std::string_view& base, int& camera) {
  if (key.size() < 4 || key[key.size() - 3] != '_' || key[key.size() - 2] != '0') return false;
  const char digit = key.back();
  if (digit < '0' || digit > '3') return false;
  base = key.substr(0, key.size() - 3);
  camera = digit - '0';
  return std::find(kCameraKeys.begin(), kCameraKeys.end(), base) != kCameraKeys.end();
}

std::string JoinTokens(const CalibLine& line) {
  std::string text;
  for (const auto& token : line.tokens) text += (text.empty() ? "" : " ") + token;
  return text;
}

}  // namespace

const KittiRawCamera& KittiRawCamToCam::Camera(int index) const {
  if (index < 0 || index > 3 || !cameras[static_cast<std::size_t>(index)]) {
    throw std::invalid_argument(
        fmt::format("KittiRawCamToCam::Camera: the file has no camera {:02d}", index));
  }
  return *cameras[static_cast<std::size_t>(index)];
}

KittiRawCamToCam ReadKittiRawCamToCam(const std::filesystem::path& path) {
  return ParseKittiRawCamToCam(ReadWholeFile(path), path);
}

KittiRawCamToCam ParseKittiRawCamToCam(std::string_view text, const std::filesystem::path& path) {
  const std::vector<CalibLine> lines = detail::ParseCalibLines(text, path);
  KittiRawCamToCam calib;
  std::array<int, 4> keys_seen{};  // per camera, a bit per key of kCameraKeys
  std::array<int, 4> first_line{};
  for (const CalibLine& line : lines) {
    if (line.key == "calib_time") {
      calib.calib_time = JoinTokens(line);
      continue;
    }
    if (line.key == "corner_dist") {
      calib.corner_dist = detail::CalibNumbers(line, 1, path)[0];
      continue;
    }
    std::string_view base;
    int cam = 0;
    if (!SplitCameraKey(line.key, base, cam)) {
      FailAtLine(path, line.line, fmt::format("unknown calibration key '{}'", line.key));
    }
    auto& camera = calib.cameras[static_cast<std::size_t>(cam)];
    if (!camera) {
      camera.emplace();
      first_line[static_cast<std::size_t>(cam)] = line.line;
    }
    const auto bit = std::find(kCameraKeys.begin(), kCameraKeys.end(), base) - kCameraKeys.begin();
    keys_seen[static_cast<std::size_t>(cam)] |= 1 << bit;
    if (base == "S") camera->S = ParseSize(line, path);
    if (base == "K") camera->K = CalibMatrix<3, 3>(line, path);
    if (base == "D") camera->D = CalibMatrix<5, 1>(line, path);
    if (base == "R") camera->R = CalibMatrix<3, 3>(line, path);
    if (base == "T") camera->T = CalibMatrix<3, 1>(line, path);
    if (base == "S_rect") camera->S_rect = ParseSize(line, path);
    if (base == "R_rect") camera->R_rect = CalibMatrix<3, 3>(line, path);
    if (base == "P_rect") camera->P_rect = CalibMatrix<3, 4>(line, path);
  }
  for (std::size_t cam = 0; cam < 4; ++cam) {
    if (!calib.cameras[cam]) continue;
    for (std::size_t k = 0; k < kCameraKeys.size(); ++k) {
      if ((keys_seen[cam] & (1 << k)) == 0) {
        FailAtLine(path, first_line[cam],
                   fmt::format("camera {:02d} (first key here) has no {}_{:02d}", cam,
                               kCameraKeys[k], cam));
      }
    }
  }
  if (!calib.cameras[0]) {
    throw std::runtime_error(fmt::format(
        "{}: no camera 00 keys ({} lines with keys read): R_rect_00 is needed to rectify",
        path.string(), lines.size()));
  }
  return calib;
}

Eigen::Matrix4d KittiRawVeloToCam::T_cam0_velo() const {
  Eigen::Matrix4d T_cam_velo = Eigen::Matrix4d::Identity();
  T_cam_velo.topLeftCorner<3, 3>() = R;
  T_cam_velo.topRightCorner<3, 1>() = T;
  return T_cam_velo;
}

KittiRawVeloToCam ReadKittiRawVeloToCam(const std::filesystem::path& path) {
  return ParseKittiRawVeloToCam(ReadWholeFile(path), path);
}

KittiRawVeloToCam ParseKittiRawVeloToCam(std::string_view text, const std::filesystem::path& path) {
  const std::vector<CalibLine> lines = detail::ParseCalibLines(text, path);
  KittiRawVeloToCam calib;
  bool has_r = false;
  bool has_t = false;
  for (const CalibLine& line : lines) {
    if (line.key == "calib_time") {
      calib.calib_time = JoinTokens(line);
    } else if (line.key == "R") {
      calib.R = CalibMatrix<3, 3>(line, path);
      has_r = true;
    } else if (line.key == "T") {
      calib.T = CalibMatrix<3, 1>(line, path);
      has_t = true;
    } else if (line.key == "delta_f" || line.key == "delta_c") {
      (void)detail::CalibNumbers(line, 2, path);
    } else {
      FailAtLine(path, line.line, fmt::format("unknown calibration key '{}'", line.key));
    }
  }
  if (!has_r || !has_t) {
    throw std::runtime_error(fmt::format("{}: missing calibration key '{}' ({} lines read)",
                                         path.string(), has_r ? "T" : "R", lines.size()));
  }
  return calib;
}

}  // namespace lidarclust::io
