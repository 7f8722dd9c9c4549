#include "lidarclust/fusion/frustum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "lidarclust/fusion/projection.hpp"

namespace lidarclust::fusion {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("FrustumParams.") + what);
}

void CheckSubset(const PointCloud& cloud, const Indices& subset, const char* who) {
  for (const auto i : subset) {
    if (i >= cloud.size()) {
      throw std::invalid_argument(std::string(who) + ": subset index " + std::to_string(i) +
                                  " is outside the cloud of " + std::to_string(cloud.size()));
    }
  }
}

}  // namespace

void FrustumParams::Validate() const {
  Require(shrink_x >= 0.0F && shrink_x < 0.5F, "shrink_x must be in [0, 0.5)");
  Require(shrink_y >= 0.0F && shrink_y < 0.5F, "shrink_y must be in [0, 0.5)");
  Require(min_depth_m > 0.0F && std::isfinite(min_depth_m),
          "min_depth_m must be a finite value > 0 (metres)");
}

Eigen::Vector4f ShrinkBox(const Eigen::Vector4f& box, float shrink_x, float shrink_y) {
  const float dx = shrink_x * (box[2] - box[0]);
  const float dy = shrink_y * (box[3] - box[1]);
  return {box[0] + dx, box[1] + dy, box[2] - dx, box[3] - dy};
}

Frustums ComputeFrustums(const PointCloud& cloud, const Indices& subset, const CameraModel& camera,
                         const std::vector<Eigen::Vector4f>& boxes, const FrustumParams& params) {
  params.Validate();
  CheckSubset(cloud, subset, "ComputeFrustums");
  Frustums f;
  for (const Eigen::Vector4f& b : boxes)
    f.boxes.push_back(ShrinkBox(b, params.shrink_x, params.shrink_y));
  f.box_points.assign(boxes.size(), 0);
  f.box_offsets.push_back(0);
  // The union of the boxes' rectangles bounds every frustum: one test rejects most points.
  Eigen::Vector4f hull(INFINITY, INFINITY, -INFINITY, -INFINITY);
  for (const Eigen::Vector4f& b : f.boxes) {
    hull = {std::min(hull[0], b[0]), std::min(hull[1], b[1]), std::max(hull[2], b[2]),
            std::max(hull[3], b[3])};
  }
  const Projection projected = ProjectPoints(cloud, subset, camera, {params.min_depth_m});
  for (std::size_t k = 0; k < subset.size(); ++k) {
    if (projected.in_image[k] == 0) continue;
    const Eigen::Vector2f& px = projected.pixel[k];
    if (px.x() < hull[0] || px.x() > hull[2] || px.y() < hull[1] || px.y() > hull[3]) continue;
    const std::size_t before = f.box_ids.size();
    for (std::size_t b = 0; b < f.boxes.size(); ++b) {
      const Eigen::Vector4f& r = f.boxes[b];
      if (px.x() >= r[0] && px.x() <= r[2] && px.y() >= r[1] && px.y() <= r[3]) {
        f.box_ids.push_back(static_cast<std::uint32_t>(b));
        ++f.box_points[b];
      }
    }
    if (f.box_ids.size() == before) continue;
    f.points.push_back(subset[k]);
    f.pixel.push_back(px);
    f.depth_m.push_back(projected.depth_m[k]);
    f.box_offsets.push_back(static_cast<std::uint32_t>(f.box_ids.size()));
  }
  return f;
}

Indices PointsInImage(const PointCloud& cloud, const Indices& subset, const CameraModel& camera,
                      float min_depth_m) {
  CheckSubset(cloud, subset, "PointsInImage");
  const Projection projected = ProjectPoints(cloud, subset, camera, {min_depth_m});
  Indices out;
  for (std::size_t k = 0; k < subset.size(); ++k) {
    if (projected.in_image[k] != 0) out.push_back(subset[k]);
  }
  return out;
}

}  // namespace lidarclust::fusion
