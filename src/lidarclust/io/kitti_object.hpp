#pragma once
/// KITTI 3D object benchmark files: `calib/NNNNNN.txt`, `label_2/NNNNNN.txt` and the size of
/// `image_2/NNNNNN.png`. Field names follow the KITTI object devkit (readme.txt,
/// cpp/evaluate_object).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace lidarclust::io {

/// The calibration of one KITTI object frame (devkit names). Rectified camera coordinates are
/// x right, y down, z forward; a velodyne point p maps to `R0_rect * Tr_velo_to_cam * p`.
struct KittiObjectCalib {
  /// Projection matrices of cameras 0-3 (rectified coordinates -> pixels); P2 is image_2.
  Eigen::Matrix<double, 3, 4> P0, P1, P2, P3;
  /// Rectifying rotation of camera 0.
  Eigen::Matrix3d R0_rect;
  /// Velodyne -> (unrectified) camera 0, metres.
  Eigen::Matrix<double, 3, 4> Tr_velo_to_cam;
  /// IMU -> velodyne, metres.
  Eigen::Matrix<double, 3, 4> Tr_imu_to_velo;

  /// Velodyne -> rectified camera 0 as one homogeneous transform: [R0_rect 0; 0 1] * [Tr; 0 1].
  [[nodiscard]] Eigen::Matrix4d T_cam_velo() const;
};

/// Reads a KITTI object `calib/*.txt`: lines `KEY: v1 ... vn` with exactly the keys P0, P1, P2,
/// P3, Tr_velo_to_cam, Tr_imu_to_velo (12 numbers each) and R0_rect (9 numbers), each once, in
/// any order. Blank lines are allowed; any other line (unknown or repeated key, wrong count,
/// non-finite or non-numeric value, missing key) throws std::runtime_error("<path>:<line>: ...").
[[nodiscard]] KittiObjectCalib ReadKittiObjectCalib(const std::filesystem::path& path);
/// ReadKittiObjectCalib on text already in memory; `path` only names the file in errors.
[[nodiscard]] KittiObjectCalib ParseKittiObjectCalib(std::string_view text,
                                                     const std::filesystem::path& path);

/// One object of a KITTI `label_2` file (devkit readme.txt, "Data Format Description").
struct KittiObject {
  /// Car, Van, Truck, Pedestrian, Person_sitting, Cyclist, Tram, Misc or DontCare (kept verbatim).
  std::string type;
  /// Fraction of the object leaving the image, 0 (inside) .. 1 (-1 for DontCare).
  float truncated = 0.0F;
  /// 0 fully visible, 1 partly occluded, 2 largely occluded, 3 unknown (-1 for DontCare).
  int occluded = 0;
  /// Observation angle of the object, radians, [-pi, pi].
  float alpha = 0.0F;
  /// 2D box in image_2, pixels: left, top, right, bottom.
  Eigen::Vector4f box_2d = Eigen::Vector4f::Zero();
  /// 3D box height, width, length, metres.
  float h = 0.0F, w = 0.0F, l = 0.0F;
  /// Bottom centre of the 3D box in rectified camera coordinates, metres.
  Eigen::Vector3f location = Eigen::Vector3f::Zero();
  /// Rotation about the camera y axis, radians, [-pi, pi].
  float rotation_y = 0.0F;
  /// Detection confidence (16th column, results files only).
  std::optional<float> score;
};

/// Reads a KITTI `label_2` file: one object per line, 15 whitespace-separated fields (16 with a
/// score). Blank lines are skipped; an empty file has no objects. A wrong field count, a
/// non-number or an occlusion outside -1..3 throws std::runtime_error("<path>:<line>: ...").
[[nodiscard]] std::vector<KittiObject> ReadKittiLabels(const std::filesystem::path& path);
/// ReadKittiLabels on text already in memory; `path` only names the file in errors.
[[nodiscard]] std::vector<KittiObject> ParseKittiLabels(std::string_view text,
                                                        const std::filesystem::path& path);

/// Width and height of an image, pixels.
struct ImageSize {
  /// Columns, pixels.
  int width = 0;
  /// Rows, pixels.
  int height = 0;
};

/// Reads the size of a PNG from its IHDR header (bytes 16-23, big-endian), without decoding it.
/// Throws std::runtime_error naming the file when it is not a PNG or is truncated.
[[nodiscard]] ImageSize ReadPngSize(const std::filesystem::path& path);

}  // namespace lidarclust::io
