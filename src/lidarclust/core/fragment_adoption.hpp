#pragma once
/// Gives the points that no cluster took (fragments below the clustering's minimum size: a
/// car's roof ring cut off by its windows, a mirror, a wheel arch) to the nearest cluster within
/// a reach that grows with range, as the rings spread apart.

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// Settings of AdoptFragments.
struct FragmentAdoptionParams {
  /// The reach at the sensor, metres (> 0).
  float radius_m = 0.45F;
  /// Growth of the reach per metre of the point's distance from the sensor (>= 0).
  float radius_growth_per_m = 0.0225F;

  /// Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

/// Relabels every finite unassigned point (kUnassigned) whose nearest clustered point (label
/// >= 0) is closer than radius_m + radius_growth_per_m * |p| (|p| the point's distance from the
/// origin) with that point's cluster (ties: the smaller cloud index). Ground points (kGround)
/// are left alone. Distances are to the clusters as given: adopted points do not attract
/// further ones. Throws std::invalid_argument for bad params or labels not sized to the cloud.
void AdoptFragments(const PointCloud& cloud, const FragmentAdoptionParams& params, Labels& labels);

}  // namespace lidarclust
