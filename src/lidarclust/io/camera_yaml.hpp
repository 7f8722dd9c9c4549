#pragma once
/// lidarclust's own camera file (YAML): intrinsics, distortion, image size and the LiDAR ->
/// camera transform, as `lidarclust calibrate` writes them. Example:
///
///     image_size: [1242, 375]                     # width, height, pixels
///     camera_matrix: [[721.5, 0, 609.6], [0, 721.5, 172.9], [0, 0, 1]]
///     distortion: [0, 0, 0, 0, 0]                 # k1 k2 p1 p2 k3 (OpenCV order)
///     T_cam_lidar: [[...], [...], [...], [0, 0, 0, 1]]   # optional, metres
///     projection_matrix: [[...], [...], [...]]    # optional: rectified P (KITTI)
///     reprojection_rms_px: 0.21                   # optional: from intrinsic calibration

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "lidarclust/io/kitti_object.hpp"

namespace lidarclust::io {

/// The contents of a camera YAML file, key by key.
struct CameraYaml {
  /// image_size: width and height, pixels.
  ImageSize image_size;
  /// camera_matrix: [fx 0 cx; 0 fy cy; 0 0 1], pixels (a skew entry is kept as given).
  Eigen::Matrix3d camera_matrix = Eigen::Matrix3d::Identity();
  /// distortion: k1 k2 p1 p2 k3 (OpenCV order); zeros when the key is absent.
  Eigen::Matrix<double, 5, 1> distortion = Eigen::Matrix<double, 5, 1>::Zero();
  /// T_cam_lidar: LiDAR -> camera, metres; absent for an intrinsics-only file.
  std::optional<Eigen::Matrix4d> T_cam_lidar;
  /// projection_matrix: rectified projection P (pixels = P * T_cam_lidar * x), KITTI style.
  std::optional<Eigen::Matrix<double, 3, 4>> projection_matrix;
  /// reprojection_rms_px: RMS reprojection error of the intrinsic calibration, pixels.
  std::optional<double> reprojection_rms_px;
};

/// Reads a camera YAML. Required: image_size (two positive integers), camera_matrix (3 rows of
/// 3, last row 0 0 1, fx and fy > 0). Optional: distortion (4 or 5 numbers; k3 = 0 when 4),
/// T_cam_lidar (4 rows of 4, last row 0 0 0 1, a rotation block), projection_matrix (3 rows of
/// 4, its left 3x3 block equal to camera_matrix, distortion then zero), reprojection_rms_px
/// (>= 0). Any other key, a wrong shape, a non-finite number or a YAML
/// syntax error throws std::runtime_error("<path>:<line>: ...").
[[nodiscard]] CameraYaml ReadCameraYaml(const std::filesystem::path& path);
/// ReadCameraYaml on text already in memory; `path` only names the file in error messages.
[[nodiscard]] CameraYaml ParseCameraYaml(std::string_view text, const std::filesystem::path& path);

/// The YAML text of a camera file (numbers in shortest round-trip form: reading it back gives
/// the same doubles).
[[nodiscard]] std::string CameraYamlText(const CameraYaml& camera);

/// Writes CameraYamlText(camera) to `path` atomically; throws std::runtime_error naming it.
void WriteCameraYaml(const std::filesystem::path& path, const CameraYaml& camera);

}  // namespace lidarclust::io
