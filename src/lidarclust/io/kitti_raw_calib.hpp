#pragma once
/// KITTI raw calibration files (raw data devkit readme.txt, "Calibration"):
/// `calib_cam_to_cam.txt` (intrinsics, distortion, extrinsics and rectification of cameras
/// 00-03) and `calib_velo_to_cam.txt` (velodyne -> unrectified camera 00). Names follow the
/// devkit: camera xx maps a point of camera 00 as x_xx = R_xx * x_00 + T_xx; the rectified
/// image xx sees y = P_rect_xx * R_rect_00 * x_00.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "lidarclust/io/kitti_object.hpp"

namespace lidarclust::io {

/// The block of one camera xx in `calib_cam_to_cam.txt` (devkit names, metres and pixels).
struct KittiRawCamera {
  /// S_xx: image size before rectification, pixels.
  ImageSize S;
  /// K_xx: calibration matrix before rectification, pixels.
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  /// D_xx: distortion k1 k2 p1 p2 k3 before rectification (OpenCV order).
  Eigen::Matrix<double, 5, 1> D = Eigen::Matrix<double, 5, 1>::Zero();
  /// R_xx: rotation camera 00 -> camera xx.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  /// T_xx: translation camera 00 -> camera xx, metres.
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  /// S_rect_xx: image size after rectification, pixels.
  ImageSize S_rect;
  /// R_rect_xx: rectifying rotation of camera xx.
  Eigen::Matrix3d R_rect = Eigen::Matrix3d::Identity();
  /// P_rect_xx: projection matrix after rectification (rectified camera 00 -> pixels of xx).
  Eigen::Matrix<double, 3, 4> P_rect = Eigen::Matrix<double, 3, 4>::Zero();
};

/// `calib_cam_to_cam.txt`: the cameras present (KITTI has 00-03; KITTI-360's perspective.txt
/// only 00 and 01).
struct KittiRawCamToCam {
  /// calib_time as written (e.g. "09-Jan-2012 13:57:47"); empty when absent.
  std::string calib_time;
  /// corner_dist: checkerboard square size used by the calibration, metres (0 when absent).
  double corner_dist = 0.0;
  /// Camera blocks by index 0..3; empty where the file has no keys of that camera.
  std::array<std::optional<KittiRawCamera>, 4> cameras;

  /// The block of camera `index`; throws std::invalid_argument when the file has none.
  [[nodiscard]] const KittiRawCamera& Camera(int index) const;
};

/// Reads `calib_cam_to_cam.txt`. Keys: calib_time, corner_dist (optional) and, per camera xx
/// present, all eight of S_xx, K_xx, D_xx, R_xx, T_xx, S_rect_xx, R_rect_xx, P_rect_xx. Camera
/// 00 must be present (its R_rect_00 rectifies every camera). Blank lines and CRLF are allowed;
/// an unknown or repeated key, a wrong value count, a non-finite or non-integer size, or a
/// missing key throws std::runtime_error("<path>:<line>: ...").
[[nodiscard]] KittiRawCamToCam ReadKittiRawCamToCam(const std::filesystem::path& path);
/// ReadKittiRawCamToCam on text already in memory; `path` only names the file in errors.
[[nodiscard]] KittiRawCamToCam ParseKittiRawCamToCam(std::string_view text,
                                                     const std::filesystem::path& path);

/// `calib_velo_to_cam.txt`: velodyne -> unrectified camera 00.
struct KittiRawVeloToCam {
  /// calib_time as written; empty when absent.
  std::string calib_time;
  /// R: rotation velodyne -> camera 00.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  /// T: translation velodyne -> camera 00, metres.
  Eigen::Vector3d T = Eigen::Vector3d::Zero();

  /// [R T; 0 1] as one homogeneous transform (velodyne -> unrectified camera 00).
  [[nodiscard]] Eigen::Matrix4d T_cam0_velo() const;
};

/// Reads `calib_velo_to_cam.txt`: R (9 numbers) and T (3) required; calib_time, delta_f and
/// delta_c (2 numbers each, unused by the devkit) allowed. Other keys, repeats, wrong counts
/// or non-finite values throw std::runtime_error("<path>:<line>: ...").
[[nodiscard]] KittiRawVeloToCam ReadKittiRawVeloToCam(const std::filesystem::path& path);
/// ReadKittiRawVeloToCam on text already in memory; `path` only names the file in errors.
[[nodiscard]] KittiRawVeloToCam ParseKittiRawVeloToCam(std::string_view text,
                                                       const std::filesystem::path& path);

}  // namespace lidarclust::io
