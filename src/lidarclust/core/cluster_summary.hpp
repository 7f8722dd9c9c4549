#pragma once
/// Stage 8: stable cluster ids and one summary per cluster (centroid, axis-aligned and oriented
/// boxes, distance from the sensor).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lidarclust/core/oriented_box.hpp"
#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// An axis-aligned box, metres, sensor frame.
struct Aabb {
  /// Lowest x, y, z of the points.
  Point3f min_m = Point3f::Zero();
  /// Highest x, y, z of the points.
  Point3f max_m = Point3f::Zero();
};

/// The summary of one cluster.
struct ClusterInfo {
  /// The cluster id (the label of its points).
  std::int32_t id = 0;
  /// Points with this label.
  std::size_t num_points = 0;
  /// Mean of the points, metres (accumulated in double).
  Point3f centroid_m = Point3f::Zero();
  /// Axis-aligned bounds of the points.
  Aabb aabb;
  /// Minimum-area footprint box of the points (FitOrientedBox).
  OrientedBox obb;
  /// 3D Euclidean distance from the sensor origin to centroid_m, metres.
  float distance_m = 0.0F;
};

/// Renumbers the clusters 0..K-1 by decreasing point count, ties broken by increasing centroid
/// x, then y, then z, then old id, so that ids do not depend on how a clustering numbered them.
/// Negative labels are kept; ids without points vanish. Throws std::invalid_argument when labels
/// does not match the cloud, an id is not below the cloud size, or a clustered point is not
/// finite.
[[nodiscard]] Labels RelabelStable(const PointCloud& cloud, const Labels& labels);

/// One summary per cluster id 0..K-1 (K = largest id + 1), in id order, so summaries[id]
/// describes cluster id. Parallel over clusters (TBB), the same result for any thread count.
/// Throws std::invalid_argument as RelabelStable, and when an id below K has no points (run
/// RelabelStable after filters that empty clusters).
[[nodiscard]] std::vector<ClusterInfo> SummarizeClusters(const PointCloud& cloud,
                                                         const Labels& labels);

/// Stable labels and the summaries of their clusters.
struct StableClusters {
  /// RelabelStable(cloud, labels).
  Labels labels;
  /// SummarizeClusters(cloud, RelabelStable(cloud, labels)).
  std::vector<ClusterInfo> clusters;
};

/// RelabelStable, then SummarizeClusters of its labels, with the points grouped and the
/// centroids summed once (the same labels and summaries as the two calls). Throws
/// std::invalid_argument as RelabelStable.
[[nodiscard]] StableClusters RelabelAndSummarize(const PointCloud& cloud, const Labels& labels);

}  // namespace lidarclust
