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
  /// A ground point standing at least raised_height_m above the lowest ground around it joins
  /// within this radius instead (see AttachGroundRemnants): the sill or tyre of a far car, whose
  /// rings are far apart, and not the road under it. 0 = off; otherwise >= radius_m, metres.
  float raised_radius_m = 0.0F;
  /// See raised_radius_m, metres (>= 0).
  float raised_height_m = 0.12F;
  /// The raised radius applies only to ground points at least this far from the sensor's
  /// vertical axis (x, y distance from the origin), where rings are far apart; nearer, the
  /// lowest rings of an object are dense and a raised ground point is mostly a sidewalk under a
  /// hedge or a pole. Metres (>= 0).
  float raised_min_range_m = 10.0F;

  /// Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

/// Relabels every finite ground point (kGround) whose nearest clustered point (label >= 0) is
/// closer than radius_m with that point's cluster (ties: the smaller cloud index). With
/// raised_radius_m > 0, a ground point at least raised_height_m above the lowest ground point of
/// the 3 x 3 squares around its own (side s = max(1 m, 1.01 x max(radius_m, raised_radius_m)), on
/// a grid starting at the smallest x and y of the finite ground points) and at least
/// raised_min_range_m from the sensor's axis searches within raised_radius_m instead (a cloud whose
/// ground spans over 2^24 squares uses radius_m only). Distances are to the clusters as given:
/// attached points do not attract further ground points. Throws std::invalid_argument for bad
/// params or labels not sized to the cloud.
void AttachGroundRemnants(const PointCloud& cloud, const GroundRemnantParams& params,
                          Labels& labels);

}  // namespace lidarclust
