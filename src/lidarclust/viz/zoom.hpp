#pragma once
/// Enlarged views of chosen clusters: one perspective tile per cluster, seen from the sensor's
/// side and above, with its boxes, centre and numbers; the other points dimmed around it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/viz/scene_render.hpp"

namespace lidarclust::viz {

/// The ids of the `count` clusters nearest the sensor (by distance_m, ties by id), nearest first.
[[nodiscard]] std::vector<std::int32_t> NearestClusters(const std::vector<ClusterInfo>& clusters,
                                                        std::size_t count);

/// How the enlarged views are laid out.
struct ZoomStyle {
  /// Width of one tile, pixels.
  int tile_width_px = 512;
  /// Height of one tile, pixels.
  int tile_height_px = 288;
  /// Tiles per row (at least 1).
  int columns = 2;
  /// Vertical field of view of each tile's camera, degrees.
  float fov_deg = 40.0F;
  /// Elevation of the viewing direction above the horizontal, degrees.
  float elevation_deg = 30.0F;
  /// How much larger than the cluster's bounding sphere the view is (>= 1).
  float margin = 1.5F;
  /// Look of each tile (focus, title and caption are set per tile).
  SceneStyle scene;

  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The camera of one enlarged view: looking at the cluster's centre from the sensor's side,
/// `elevation_deg` above the horizontal, far enough to show its box whole.
[[nodiscard]] ViewCamera ZoomCamera(const ClusterInfo& cluster, const ZoomStyle& style);

/// The enlarged views of the clusters `ids` (in that order) as one mosaic, tiles separated by a
/// 2-pixel line; a single tile saying so when `ids` is empty. Throws std::invalid_argument for
/// an id that is not a cluster.
[[nodiscard]] cv::Mat3b RenderZoom(const PointCloud& cloud, const Labels& labels,
                                   const std::vector<ClusterInfo>& clusters,
                                   const std::vector<std::int32_t>& ids, const ZoomStyle& style);

}  // namespace lidarclust::viz
