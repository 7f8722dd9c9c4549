#pragma once
/// The one test every calibration reader and the camera model apply to a rotation block.

#include <Eigen/Core>
#include <Eigen/LU>

namespace lidarclust::io {

/// True when R is a rotation to the precision of KITTI's calibration files (7 significant
/// digits: orthonormal to about 1e-7): R^T R within 1e-5 of I, entry by entry, and det R > 0
/// (not a reflection). False for any non-finite entry.
[[nodiscard]] inline bool IsRotation(const Eigen::Matrix3d& R) {
  const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return error <= 1e-5 && R.determinant() > 0.0;
}

}  // namespace lidarclust::io
