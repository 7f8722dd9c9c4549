#pragma once
/// Offscreen pictures of a labelled scan: points splatted with a depth buffer (coloured by
/// cluster, height, reflectance or ground), axis-aligned and oriented box wireframes, cluster
/// centre markers, lines from the sensor to the centres with their distance written, range
/// rings, a legend, a scale bar and a title. Deterministic: the same inputs give the same pixels.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/viz/canvas.hpp"
#include "lidarclust/viz/point_colors.hpp"

namespace lidarclust::viz {

/// What a scene render shows and how.
struct SceneStyle {
  /// What the point colours show.
  ColorBy color_by = ColorBy::kCluster;
  /// Colour map ranges (height, reflectance).
  ColorSettings colors;
  /// Draw ground points (label kGround).
  bool show_ground = true;
  /// Draw unassigned points (label kUnassigned).
  bool show_unassigned = true;
  /// Draw clustered points (label >= 0).
  bool show_clusters = true;
  /// When set, ground points take this colour whatever color_by says (dim context).
  std::optional<Rgb> ground_color;
  /// When set, unassigned points take this colour whatever color_by says.
  std::optional<Rgb> unassigned_color;
  /// Axis-aligned box wireframes of the clusters.
  bool aabb = false;
  /// Oriented box wireframes of the clusters (in the cluster's colour).
  bool obb = false;
  /// A marker at each cluster centre (centroid).
  bool centers = false;
  /// A line from the sensor origin to each cluster centre.
  bool distance_lines = false;
  /// How many clusters, nearest first, get their distance written (labels that would overlap
  /// an earlier one are left out).
  std::size_t distance_labels = 40;
  /// Write each decorated cluster's id beside its centre.
  bool cluster_ids = false;
  /// Only these cluster ids get boxes, markers and lines, and the other points are dimmed;
  /// empty: every cluster, nothing dimmed.
  std::vector<std::int32_t> focus;
  /// Brightness kept by points outside `focus`, in [0, 1].
  float dim_factor = 0.3F;
  /// Circles about the sensor every ring_step_m up to ring_max_m, on the ground.
  bool range_rings = true;
  /// Spacing of the range rings, metres.
  float ring_step_m = 10.0F;
  /// Radius of the outermost ring, metres.
  float ring_max_m = 50.0F;
  /// Height of the ground under the sensor for the rings and scale bar, metres (KITTI HDL-64E
  /// mounted 1.73 m above the road).
  float ground_z_m = -1.73F;
  /// A marker at the sensor origin.
  bool sensor_marker = true;
  /// The colour legend (top right).
  bool legend = true;
  /// A scale bar (bottom right): metres per pixel in a bird's-eye view, metres per pixel at the
  /// view centre's ground depth in a perspective view.
  bool scale_bar = true;
  /// Title (top left); empty: none.
  std::string title;
  /// A second line under the title; empty: none.
  std::string caption;
  /// Background colour.
  Rgb background = {14, 15, 20};
  /// How points are splatted.
  SplatStyle splat;
  /// Anti-aliased lines and markers.
  bool antialias = true;
  /// Thickness of box and distance lines, pixels.
  int line_thickness_px = 1;
  /// Scale of text (cv::FONT_HERSHEY_SIMPLEX; 1 is about 22 pixels high).
  double text_scale = 0.45;

  /// Throws std::invalid_argument naming the field for an out-of-range setting.
  void Validate() const;
};

/// Renders the labelled cloud as seen by `camera`. `labels` holds one label per point; clusters
/// are the pipeline's summaries (clusters[i].id == i). Throws std::invalid_argument for
/// mismatched inputs or bad settings.
[[nodiscard]] cv::Mat3b RenderScene(const PointCloud& cloud, const Labels& labels,
                                    const std::vector<ClusterInfo>& clusters,
                                    const ViewCamera& camera, const SceneStyle& style);

}  // namespace lidarclust::viz
