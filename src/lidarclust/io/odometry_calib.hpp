#pragma once
/// KITTI odometry `sequences/NN/calib.txt` (odometry devkit readme.txt): the rectified
/// projection matrices P0..P3 and Tr, velodyne -> rectified camera 0. SemanticKITTI ships the
/// same file.

#include <filesystem>
#include <string_view>

#include <Eigen/Core>

namespace lidarclust::io {

/// The calibration of one odometry sequence (devkit names).
struct OdometryCalib {
  /// Projection matrices of cameras 0-3 (rectified camera 0 coordinates -> pixels); P2 is the
  /// left colour camera (image_2).
  Eigen::Matrix<double, 3, 4> P0, P1, P2, P3;
  /// Velodyne -> rectified camera 0, metres (already rectified: no R0_rect in odometry).
  Eigen::Matrix<double, 3, 4> Tr;

  /// Tr as one homogeneous transform [Tr; 0 0 0 1].
  [[nodiscard]] Eigen::Matrix4d T_cam_velo() const;
};

/// Reads an odometry `calib.txt`: lines `KEY: 12 numbers` with exactly the keys P0, P1, P2, P3
/// and Tr, each once, in any order; blank lines and CRLF allowed. Unknown, repeated or missing
/// keys, wrong counts and non-finite values throw std::runtime_error("<path>:<line>: ...").
[[nodiscard]] OdometryCalib ReadOdometryCalib(const std::filesystem::path& path);
/// ReadOdometryCalib on text already in memory; `path` only names the file in errors.
[[nodiscard]] OdometryCalib ParseOdometryCalib(std::string_view text,
                                               const std::filesystem::path& path);

}  // namespace lidarclust::io
