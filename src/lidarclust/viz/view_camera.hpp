#pragma once
/// Virtual cameras for offscreen renders: a pinhole (perspective) camera looking at the scene and
/// a top-down orthographic camera (bird's-eye view). Pixel centres are at integer coordinates
/// (OpenCV's convention): the pixel of (u, v) is (round(u), round(v)).

#include <optional>

#include <Eigen/Geometry>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust::viz {

/// How camera coordinates become pixels.
enum class Projection {
  kPerspective,   ///< u = focal_px * x / z + cx_px (a pinhole)
  kOrthographic,  ///< u = px_per_m * x + cx_px (bird's-eye views)
};

/// A virtual camera. Camera frame as OpenCV and KITTI: x right, y down, z forward (viewing
/// direction); depth is z.
struct ViewCamera {
  /// Perspective or orthographic.
  Projection projection = Projection::kPerspective;
  /// Image width, pixels.
  int width_px = 1280;
  /// Image height, pixels.
  int height_px = 720;
  /// Sensor frame -> camera frame, metres.
  Eigen::Isometry3f T_cam_sensor = Eigen::Isometry3f::Identity();
  /// Focal length of the perspective projection, pixels.
  float focal_px = 800.0F;
  /// Scale of the orthographic projection, pixels per metre.
  float px_per_m = 10.0F;
  /// Principal point column, pixels.
  float cx_px = 639.5F;
  /// Principal point row, pixels.
  float cy_px = 359.5F;
  /// Points nearer than this depth are not drawn (perspective), metres.
  float near_m = 0.1F;

  /// Throws std::invalid_argument naming the field: sizes below 1 or above 16384 pixels, a
  /// non-positive or non-finite focal_px, px_per_m or near_m, a non-finite principal point.
  void Validate() const;
};

/// A point's image position and depth.
struct PixelDepth {
  /// Column, pixels.
  float u_px = 0.0F;
  /// Row, pixels.
  float v_px = 0.0F;
  /// Depth along the viewing direction, metres.
  float depth_m = 0.0F;
};

/// Image position and depth of a point given in camera coordinates; nullopt when a perspective
/// camera has it nearer than near_m (or behind) or it is not finite.
[[nodiscard]] std::optional<PixelDepth> ProjectCamera(const ViewCamera& camera,
                                                      const Eigen::Vector3f& p_cam);

/// Image position and depth of a sensor-frame point (see ProjectCamera).
[[nodiscard]] std::optional<PixelDepth> Project(const ViewCamera& camera, const Point3f& p_sensor);

/// A perspective camera at `eye_m` looking at `target_m` with `up` pointing up in the image,
/// vertical field of view `vertical_fov_deg` (degrees, in (0, 180)), principal point at the
/// image centre. Throws std::invalid_argument when eye and target coincide, up is parallel to
/// the viewing direction, or a size or angle is out of range.
[[nodiscard]] ViewCamera LookAtCamera(const Point3f& eye_m, const Point3f& target_m,
                                      const Eigen::Vector3f& up, float vertical_fov_deg,
                                      int width_px, int height_px);

/// A top-down orthographic camera: sensor +x (forward) points up in the image, +y (left) to
/// the left; `center_m` (x, y) lands at the image centre; depth is the distance below
/// `eye_height_m`. Throws std::invalid_argument for a bad size or scale.
[[nodiscard]] ViewCamera BirdsEyeCamera(const Eigen::Vector2f& center_m, float px_per_m,
                                        int width_px, int height_px, float eye_height_m = 100.0F);

/// The bird's-eye camera that shows the rectangle [min_m, max_m] (x, y) whole, centred, with
/// `margin_px` pixels free on every side. Throws std::invalid_argument for an empty or
/// non-finite rectangle or a margin that leaves no room.
[[nodiscard]] ViewCamera FitBirdsEye(const Eigen::Vector2f& min_m, const Eigen::Vector2f& max_m,
                                     int width_px, int height_px, int margin_px);

}  // namespace lidarclust::viz
