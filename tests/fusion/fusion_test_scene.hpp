#pragma once
// A synthetic camera and scene builders shared by the fusion tests: a pinhole camera looking
// along the sensor's +x axis, so that a point (x, y, z) projects to
// u = 100 - 100 y / x, v = 50 - 100 z / x in a 200 x 100 image.

#include <vector>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/fusion/frustum.hpp"

namespace lidarclust::fusion::testing {

inline CameraModel ForwardCamera() {
  CameraModel camera;
  // Camera axes: x_cam = -y, y_cam = -z, z_cam = x; K = [100 0 100; 0 100 50; 0 0 1].
  camera.K << 100, 0, 100, 0, 100, 50, 0, 0, 1;
  camera.T_cam_lidar << 0, -1, 0, 0,  //
      0, 0, -1, 0,                    //
      1, 0, 0, 0,                     //
      0, 0, 0, 1;
  camera.image_size = {200, 100};
  return camera;
}

/// Appends a solid grid of points filling [lo, hi] with the given spacing; returns the indices.
inline Indices AddBlock(PointCloud& cloud, const Point3f& lo, const Point3f& hi, float step) {
  Indices added;
  for (float x = lo.x(); x <= hi.x() + 1e-4F; x += step) {
    for (float y = lo.y(); y <= hi.y() + 1e-4F; y += step) {
      for (float z = lo.z(); z <= hi.z() + 1e-4F; z += step) {
        added.push_back(static_cast<std::uint32_t>(cloud.points.size()));
        cloud.points.emplace_back(x, y, z);
      }
    }
  }
  return added;
}

/// The image rectangle of a block seen by ForwardCamera (its near face bounds it from x = lo.x),
/// grown by half a pixel so that the grid's float rounding keeps its edge points inside.
inline Eigen::Vector4f BlockBox(const Point3f& lo, const Point3f& hi) {
  const float x = lo.x();
  return {100.0F - 100.0F * hi.y() / x - 0.5F, 50.0F - 100.0F * hi.z() / x - 0.5F,
          100.0F - 100.0F * lo.y() / x + 0.5F, 50.0F - 100.0F * lo.z() / x + 0.5F};
}

}  // namespace lidarclust::fusion::testing
