#include "lidarclust/fusion/frustum.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lidarclust::fusion {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("FrustumParams.") + what);
}

/// The projection rows in float for the per-point loop.
struct Projector {
  Eigen::Matrix<float, 3, 4> P;
  float width, height, min_depth;

  /// Pixel and depth of p; false when behind min_depth or outside the image.
  bool operator()(const Point3f& p, Eigen::Vector2f& px, float& depth) const {
    const Eigen::Vector3f uvw = P.leftCols<3>() * p + P.col(3);
    depth = uvw.z();
    if (!(depth >= min_depth)) return false;  // also rejects NaN
    px = uvw.head<2>() / depth;
    return px.x() >= 0.0F && px.x() < width && px.y() >= 0.0F && px.y() < height;
  }
};

Projector MakeProjector(const ImageProjection& projection, float min_depth_m) {
  return {projection.P_image_sensor.cast<float>(), static_cast<float>(projection.image_size.width),
          static_cast<float>(projection.image_size.height), min_depth_m};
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

ImageProjection KittiImage2Projection(const io::KittiObjectCalib& calib, io::ImageSize image_size) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRows<3>() = calib.Tr_velo_to_cam;
  Eigen::Matrix4d R0 = Eigen::Matrix4d::Identity();
  R0.topLeftCorner<3, 3>() = calib.R0_rect;
  return {calib.P2 * R0 * T, image_size};
}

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

Frustums ComputeFrustums(const PointCloud& cloud, const Indices& subset,
                         const ImageProjection& projection,
                         const std::vector<Eigen::Vector4f>& boxes, const FrustumParams& params) {
  params.Validate();
  CheckSubset(cloud, subset, "ComputeFrustums");
  Frustums f;
  for (const Eigen::Vector4f& b : boxes)
    f.boxes.push_back(ShrinkBox(b, params.shrink_x, params.shrink_y));
  f.box_points.assign(boxes.size(), 0);
  f.box_offsets.push_back(0);
  const Projector project = MakeProjector(projection, params.min_depth_m);
  // The union of the boxes' rectangles bounds every frustum: one test rejects most points.
  Eigen::Vector4f hull(INFINITY, INFINITY, -INFINITY, -INFINITY);
  for (const Eigen::Vector4f& b : f.boxes) {
    hull = {std::min(hull[0], b[0]), std::min(hull[1], b[1]), std::max(hull[2], b[2]),
            std::max(hull[3], b[3])};
  }
  for (const auto i : subset) {
    Eigen::Vector2f px;
    float depth = 0.0F;
    if (!project(cloud.points[i], px, depth)) continue;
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
    f.points.push_back(i);
    f.pixel.push_back(px);
    f.depth_m.push_back(depth);
    f.box_offsets.push_back(static_cast<std::uint32_t>(f.box_ids.size()));
  }
  return f;
}

Indices PointsInImage(const PointCloud& cloud, const Indices& subset,
                      const ImageProjection& projection, float min_depth_m) {
  CheckSubset(cloud, subset, "PointsInImage");
  const Projector project = MakeProjector(projection, min_depth_m);
  Indices out;
  for (const auto i : subset) {
    Eigen::Vector2f px;
    float depth = 0.0F;
    if (project(cloud.points[i], px, depth)) out.push_back(i);
  }
  return out;
}

}  // namespace lidarclust::fusion
