#include "lidarclust/viz/view_camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lidarclust::viz {
namespace {

constexpr int kMaxImageSide = 16384;

void CheckSize(int width_px, int height_px) {
  if (width_px < 1 || width_px > kMaxImageSide) {
    throw std::invalid_argument("ViewCamera.width_px must be in [1, 16384], got " +
                                std::to_string(width_px));
  }
  if (height_px < 1 || height_px > kMaxImageSide) {
    throw std::invalid_argument("ViewCamera.height_px must be in [1, 16384], got " +
                                std::to_string(height_px));
  }
}

void CheckPositive(float value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0F)) {
    throw std::invalid_argument(std::string("ViewCamera.") + field +
                                " must be positive and finite, got " + std::to_string(value));
  }
}

}  // namespace

void ViewCamera::Validate() const {
  CheckSize(width_px, height_px);
  CheckPositive(focal_px, "focal_px");
  CheckPositive(px_per_m, "px_per_m");
  CheckPositive(near_m, "near_m");
  if (!std::isfinite(cx_px) || !std::isfinite(cy_px)) {
    throw std::invalid_argument("ViewCamera.cx_px and cy_px must be finite");
  }
  if (!T_cam_sensor.matrix().allFinite()) {
    throw std::invalid_argument("ViewCamera.T_cam_sensor must be finite");
  }
}

std::optional<PixelDepth> ProjectCamera(const ViewCamera& camera, const Eigen::Vector3f& p_cam) {
  if (!p_cam.allFinite()) return std::nullopt;
  if (camera.projection == Projection::kOrthographic) {
    return PixelDepth{camera.px_per_m * p_cam.x() + camera.cx_px,
                      camera.px_per_m * p_cam.y() + camera.cy_px, p_cam.z()};
  }
  if (!(p_cam.z() >= camera.near_m)) return std::nullopt;
  const float inv_z = 1.0F / p_cam.z();
  return PixelDepth{camera.focal_px * p_cam.x() * inv_z + camera.cx_px,
                    camera.focal_px * p_cam.y() * inv_z + camera.cy_px, p_cam.z()};
}

std::optional<PixelDepth> Project(const ViewCamera& camera, const Point3f& p_sensor) {
  return ProjectCamera(camera, camera.T_cam_sensor * p_sensor);
}

ViewCamera LookAtCamera(const Point3f& eye_m, const Point3f& target_m, const Eigen::Vector3f& up,
                        float vertical_fov_deg, int width_px, int height_px) {
  CheckSize(width_px, height_px);
  if (!(vertical_fov_deg > 0.0F && vertical_fov_deg < 180.0F)) {
    throw std::invalid_argument("LookAtCamera: vertical_fov_deg must be in (0, 180), got " +
                                std::to_string(vertical_fov_deg));
  }
  if (!eye_m.allFinite() || !target_m.allFinite() || !up.allFinite()) {
    throw std::invalid_argument("LookAtCamera: eye_m, target_m and up must be finite");
  }
  const Eigen::Vector3f forward = target_m - eye_m;
  if (forward.norm() < 1e-6F) {
    throw std::invalid_argument("LookAtCamera: eye_m and target_m coincide");
  }
  const Eigen::Vector3f z_axis = forward.normalized();
  const Eigen::Vector3f right = z_axis.cross(up);
  if (right.norm() < 1e-6F * std::max(1.0F, up.norm())) {
    throw std::invalid_argument("LookAtCamera: up is parallel to the viewing direction");
  }
  const Eigen::Vector3f x_axis = right.normalized();
  const Eigen::Vector3f y_axis = z_axis.cross(x_axis);  // image down
  ViewCamera camera;
  camera.projection = Projection::kPerspective;
  camera.width_px = width_px;
  camera.height_px = height_px;
  Eigen::Matrix3f R_cam_sensor;
  R_cam_sensor.row(0) = x_axis.transpose();
  R_cam_sensor.row(1) = y_axis.transpose();
  R_cam_sensor.row(2) = z_axis.transpose();
  camera.T_cam_sensor.linear() = R_cam_sensor;
  camera.T_cam_sensor.translation() = -(R_cam_sensor * eye_m);
  const double half_fov_rad = 0.5 * vertical_fov_deg * std::numbers::pi / 180.0;
  camera.focal_px = static_cast<float>(0.5 * height_px / std::tan(half_fov_rad));
  camera.cx_px = 0.5F * static_cast<float>(width_px - 1);
  camera.cy_px = 0.5F * static_cast<float>(height_px - 1);
  return camera;
}

ViewCamera BirdsEyeCamera(const Eigen::Vector2f& center_m, float px_per_m, int width_px,
                          int height_px, float eye_height_m) {
  CheckSize(width_px, height_px);
  CheckPositive(px_per_m, "px_per_m");
  if (!center_m.allFinite() || !std::isfinite(eye_height_m)) {
    throw std::invalid_argument("BirdsEyeCamera: center_m and eye_height_m must be finite");
  }
  ViewCamera camera;
  camera.projection = Projection::kOrthographic;
  camera.width_px = width_px;
  camera.height_px = height_px;
  camera.px_per_m = px_per_m;
  // Camera x (right) = -sensor y, camera y (down) = -sensor x, camera z (depth) = -sensor z.
  Eigen::Matrix3f R_cam_sensor;
  R_cam_sensor << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  camera.T_cam_sensor.linear() = R_cam_sensor;
  camera.T_cam_sensor.translation() = Eigen::Vector3f(center_m.y(), center_m.x(), eye_height_m);
  camera.cx_px = 0.5F * static_cast<float>(width_px - 1);
  camera.cy_px = 0.5F * static_cast<float>(height_px - 1);
  return camera;
}

ViewCamera FitBirdsEye(const Eigen::Vector2f& min_m, const Eigen::Vector2f& max_m, int width_px,
                       int height_px, int margin_px) {
  CheckSize(width_px, height_px);
  if (!min_m.allFinite() || !max_m.allFinite() || !(max_m.x() > min_m.x()) ||
      !(max_m.y() > min_m.y())) {
    throw std::invalid_argument("FitBirdsEye: the rectangle must be finite and non-empty");
  }
  const int free_w = width_px - 2 * margin_px;
  const int free_h = height_px - 2 * margin_px;
  if (margin_px < 0 || free_w < 1 || free_h < 1) {
    throw std::invalid_argument("FitBirdsEye: margin_px must leave room in the image, got " +
                                std::to_string(margin_px));
  }
  // Sensor y runs along image columns, sensor x along rows.
  const float px_per_m = std::min(static_cast<float>(free_w) / (max_m.y() - min_m.y()),
                                  static_cast<float>(free_h) / (max_m.x() - min_m.x()));
  return BirdsEyeCamera(0.5F * (min_m + max_m), px_per_m, width_px, height_px);
}

}  // namespace lidarclust::viz
