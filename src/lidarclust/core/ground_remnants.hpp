#pragma once
/// Gives back to the clusters the ground points that touch them: the lowest few centimetres of
/// a car (tyres, sills) fall inside the ground model's band above the road and are lost to the
/// object otherwise.

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// Settings of AttachGroundRemnants.
struct GroundRemnantParams {
  /// A ground point closer than this to a clustered point joins its cluster, metres (> 0).
  float radius_m = 0.2F;

  /// Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

/// Relabels every finite ground point (kGround) whose nearest clustered point (label >= 0) is
/// closer than radius_m with that point's cluster (ties: the smaller cloud index). Distances are
/// to the clusters as given: attached points do not attract further ground points. Throws
/// std::invalid_argument for bad params or labels not sized to the cloud.
void AttachGroundRemnants(const PointCloud& cloud, const GroundRemnantParams& params,
                          Labels& labels);

}  // namespace lidarclust
