#include "lidarclust/io/odometry_calib.hpp"

#include <fmt/core.h>

#include <array>
#include <stdexcept>
#include <string_view>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/kitti_raw_calib_text.hpp"

namespace lidarclust::io {

Eigen::Matrix4d OdometryCalib::T_cam_velo() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRows<3>() = Tr;
  return T;
}

OdometryCalib ReadOdometryCalib(const std::filesystem::path& path) {
  return ParseOdometryCalib(ReadWholeFile(path), path);
}

OdometryCalib ParseOdometryCalib(std::string_view text, const std::filesystem::path& path) {
  const std::vector<detail::CalibLine> lines = detail::ParseCalibLines(text, path);
  OdometryCalib calib;
  const std::array<std::pair<std::string_view, Eigen::Matrix<double, 3, 4>*>, 5> targets{{
      {"P0", &calib.P0},
      {"P1", &calib.P1},
      {"P2", &calib.P2},
      {"P3", &calib.P3},
      {"Tr", &calib.Tr},
  }};
  std::array<bool, 5> seen{};
  for (const detail::CalibLine& line : lines) {
    std::size_t k = 0;
    while (k < targets.size() && targets[k].first != line.key) ++k;
    if (k == targets.size()) {
      detail::FailAtLine(path, line.line, fmt::format("unknown calibration key '{}'", line.key));
    }
    *targets[k].second = detail::CalibMatrix<3, 4>(line, path);
    seen[k] = true;
  }
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (!seen[k]) {
      throw std::runtime_error(fmt::format("{}: missing calibration key '{}' ({} lines read)",
                                           path.string(), targets[k].first, lines.size()));
    }
  }
  return calib;
}

}  // namespace lidarclust::io
