#pragma once
/// Euclidean clustering: the connected components of the graph that joins two points closer
/// than a tolerance, i.e. the partition of PCL's EuclideanClusterExtraction, computed on a cell
/// grid with a concurrent union-find instead of a KD-tree radius search per point.

#include <cstddef>
#include <limits>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// Settings of EuclideanClusters. Two points p, q of the subset are neighbours when
/// |p - q|^2 < t^2, computed in float32 as PCL/FLANN do (((dx*dx + dy*dy) + dz*dz) < t*t, strict),
/// with t = tolerance_m + tolerance_growth_per_m * min(|p|, |q|) and |p| the distance of p from
/// the origin of the cloud's frame (the sensor). A cluster is a connected component of that
/// relation.
struct EuclideanParams {
  /// Neighbour distance at the sensor, metres (> 0; PCL's cluster tolerance).
  float tolerance_m = 0.5F;
  /// Fewest points of a cluster; smaller components are labelled kUnassigned.
  std::size_t min_points = 10;
  /// Most points of a cluster; larger components are labelled kUnassigned (>= min_points).
  std::size_t max_points = std::numeric_limits<std::size_t>::max();
  /// Growth of the neighbour distance with range, metres per metre of the nearer point's range
  /// (>= 0; 0 = PCL's fixed tolerance). Searched in range bands, each on a grid sized by its
  /// own nearest tolerance (the same partition as one search over the whole cloud).
  float tolerance_growth_per_m = 0.0F;

  /// Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

/// Clusters the points of `subset` (distinct indices into `cloud`, any order). Returns one label
/// per point of the cloud: kUnassigned outside the subset, for non-finite points and for
/// components whose size is outside [min_points, max_points]; cluster ids 0..K-1 in increasing
/// order of each cluster's smallest cloud index. The same labels for every thread count.
/// Throws std::invalid_argument for bad params or a subset index out of range or repeated.
[[nodiscard]] Labels EuclideanClusters(const PointCloud& cloud, const Indices& subset,
                                       const EuclideanParams& params);

}  // namespace lidarclust
