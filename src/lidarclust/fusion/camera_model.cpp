#include "lidarclust/fusion/camera_model.hpp"

#include <fmt/core.h>

#include <stdexcept>

#include <Eigen/LU>
#include <string>

#include "lidarclust/io/rotation.hpp"

namespace lidarclust::fusion {
namespace {

[[noreturn]] void Invalid(const std::string& what) {
  throw std::invalid_argument("CameraModel: " + what);
}

const Eigen::Matrix<double, 3, 4>& KittiP(const Eigen::Matrix<double, 3, 4>& P0,
                                          const Eigen::Matrix<double, 3, 4>& P1,
                                          const Eigen::Matrix<double, 3, 4>& P2,
                                          const Eigen::Matrix<double, 3, 4>& P3, int camera) {
  switch (camera) {
    case 0:
      return P0;
    case 1:
      return P1;
    case 2:
      return P2;
    case 3:
      return P3;
    default:
      throw std::invalid_argument(fmt::format("camera: {} is not a KITTI camera 0..3", camera));
  }
}

CameraModel Rectified(const Eigen::Matrix<double, 3, 4>& P, const Eigen::Matrix4d& T_rect_lidar,
                      io::ImageSize size) {
  CameraModel model;
  model.P = P;
  model.K = P.leftCols<3>();
  model.T_cam_lidar = T_rect_lidar;
  model.image_size = size;
  model.Validate();
  return model;
}

Eigen::Matrix4d Homogeneous(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

}  // namespace

Eigen::Matrix<double, 3, 4> CameraModel::LidarToPixel() const {
  if (P) return *P * T_cam_lidar;
  return K * T_cam_lidar.topRows<3>();
}

bool CameraModel::HasDistortion() const { return (distortion.array() != 0.0).any(); }

void CameraModel::Validate() const {
  if (!K.allFinite()) Invalid("K has a non-finite entry");
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) Invalid("K: fx and fy must be positive");
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    Invalid("K: the bottom row must be [0 0 1] and K(1,0) zero");
  }
  if (!distortion.allFinite()) Invalid("distortion has a non-finite entry");
  if (image_size.width < 1 || image_size.height < 1) {
    Invalid(fmt::format("image_size {} x {} is not positive", image_size.width, image_size.height));
  }
  if (!T_cam_lidar.allFinite()) Invalid("T_cam_lidar has a non-finite entry");
  if (T_cam_lidar.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    Invalid("T_cam_lidar: the last row must be [0 0 0 1]");
  }
  const Eigen::Matrix3d R = T_cam_lidar.topLeftCorner<3, 3>();
  if (!io::IsRotation(R)) {
    Invalid("T_cam_lidar: the rotation block is not a rotation");
  }
  if (P) {
    if (!P->allFinite()) Invalid("P has a non-finite entry");
    if (HasDistortion()) Invalid("P (rectified projection) given together with distortion");
    if ((*P)(2, 0) != 0.0 || (*P)(2, 1) != 0.0 || (*P)(2, 2) != 1.0) {
      Invalid("P: the bottom row must be [0 0 1 tz]");
    }
    if (P->leftCols<3>() != K) Invalid("K must be the left 3x3 block of P");
  }
}

CameraModel CameraFromKittiObject(const io::KittiObjectCalib& calib, io::ImageSize image_size,
                                  int camera) {
  return Rectified(KittiP(calib.P0, calib.P1, calib.P2, calib.P3, camera), calib.T_cam_velo(),
                   image_size);
}

CameraModel CameraFromKittiRaw(const io::KittiRawCamToCam& cam_to_cam,
                               const io::KittiRawVeloToCam& velo_to_cam, int camera,
                               bool rectified) {
  const io::KittiRawCamera& cam = cam_to_cam.Camera(camera);
  const Eigen::Matrix4d T_cam0_velo = velo_to_cam.T_cam0_velo();
  if (rectified) {
    // Raw devkit: y = P_rect_xx * R_rect_00 * (R|T)_velo_to_cam * x.
    const Eigen::Matrix4d rect = Homogeneous(cam_to_cam.Camera(0).R_rect, Eigen::Vector3d::Zero());
    return Rectified(cam.P_rect, rect * T_cam0_velo, cam.S_rect);
  }
  CameraModel model;
  model.K = cam.K;
  model.distortion = cam.D;
  model.image_size = cam.S;
  model.T_cam_lidar = Homogeneous(cam.R, cam.T) * T_cam0_velo;
  model.Validate();
  return model;
}

CameraModel CameraFromOdometry(const io::OdometryCalib& calib, io::ImageSize image_size,
                               int camera) {
  return Rectified(KittiP(calib.P0, calib.P1, calib.P2, calib.P3, camera), calib.T_cam_velo(),
                   image_size);
}

CameraModel CameraFromYaml(const io::CameraYaml& yaml) {
  CameraModel model;
  model.K = yaml.camera_matrix;
  model.distortion = yaml.distortion;
  model.image_size = yaml.image_size;
  if (yaml.T_cam_lidar) model.T_cam_lidar = *yaml.T_cam_lidar;
  model.P = yaml.projection_matrix;
  model.Validate();
  return model;
}

io::CameraYaml CameraToYaml(const CameraModel& camera) {
  io::CameraYaml yaml;
  yaml.camera_matrix = camera.K;
  yaml.distortion = camera.distortion;
  yaml.image_size = camera.image_size;
  yaml.T_cam_lidar = camera.T_cam_lidar;
  yaml.projection_matrix = camera.P;
  return yaml;
}

}  // namespace lidarclust::fusion
