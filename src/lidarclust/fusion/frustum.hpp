#pragma once
/// The frustum constraint: the points of a scan that project inside each 2D detection box,
/// with their pixel and camera depth, and for each such point the boxes that contain it.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/fusion/camera_model.hpp"

namespace lidarclust::fusion {

/// Settings of ComputeFrustums.
struct FrustumParams {
  /// Share of each box's width removed on the left and on the right before the test, so that
  /// the background at a box's sides is left out ([0, 0.5)).
  float shrink_x = 0.0F;
  /// Share of each box's height removed at the top and at the bottom ([0, 0.5)).
  float shrink_y = 0.0F;
  /// Points nearer the camera than this depth are never in a frustum, metres (> 0).
  float min_depth_m = 0.5F;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// The points in at least one frustum, parallel arrays, and the box membership of each.
struct Frustums {
  /// Cloud indices of the points inside at least one (shrunk) box, increasing.
  Indices points;
  /// Pixel (u, v) of each of those points.
  std::vector<Eigen::Vector2f> pixel;
  /// Camera depth (w of the projection) of each, metres.
  std::vector<float> depth_m;
  /// Boxes holding point j: box_ids[box_offsets[j] .. box_offsets[j + 1]), increasing.
  std::vector<std::uint32_t> box_offsets;
  /// See box_offsets.
  std::vector<std::uint32_t> box_ids;
  /// The boxes as tested (after shrinking), pixels: left, top, right, bottom.
  std::vector<Eigen::Vector4f> boxes;
  /// Points per box.
  std::vector<std::uint32_t> box_points;
};

/// The box shrunk by the shares of FrustumParams (the centre kept).
[[nodiscard]] Eigen::Vector4f ShrinkBox(const Eigen::Vector4f& box, float shrink_x, float shrink_y);

/// Projects the points of `subset` through the camera model (distortion included, see
/// fusion/projection.hpp) and keeps those with depth >= min_depth_m inside the image and inside
/// at least one box (closed intervals). Deterministic and single-threaded. Throws
/// std::invalid_argument for bad params or a subset index outside the cloud.
[[nodiscard]] Frustums ComputeFrustums(const PointCloud& cloud, const Indices& subset,
                                       const CameraModel& camera,
                                       const std::vector<Eigen::Vector4f>& boxes,
                                       const FrustumParams& params);

/// The points of `subset` in front of the camera (depth >= min_depth_m) that project inside the
/// image, in subset order. Throws std::invalid_argument for a subset index outside the cloud.
[[nodiscard]] Indices PointsInImage(const PointCloud& cloud, const Indices& subset,
                                    const CameraModel& camera, float min_depth_m);

}  // namespace lidarclust::fusion
