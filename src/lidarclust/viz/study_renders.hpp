#pragma once
/// The study's sequence of pictures of one scan, as `lidarclust run --render` writes them:
/// 01_raw, 02_filtered (after ground and noise removal), 03_clusters, 04_boxes, 05_distances,
/// 06_zoom (enlarged views) and points_vs_distance.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/pipeline/pipeline.hpp"
#include "lidarclust/viz/distance_plot.hpp"
#include "lidarclust/viz/zoom.hpp"

namespace lidarclust::viz {

/// How the sequence is drawn.
struct StudyRenderSettings {
  /// Width of the scene pictures, pixels.
  int width_px = 1024;
  /// Height of the scene pictures, pixels.
  int height_px = 576;
  /// Draw the scene pictures from straight above (bird's-eye) instead of the perspective view.
  bool birds_eye = false;
  /// Eye of the perspective view, metres, sensor frame (behind, to the right of and above it).
  Point3f eye_m = Point3f(-14.0F, -12.0F, 16.0F);
  /// Point the perspective view looks at, metres, sensor frame.
  Point3f target_m = Point3f(14.0F, 2.0F, -2.0F);
  /// Vertical field of view of the perspective view, degrees.
  float fov_deg = 60.0F;
  /// Side of the square area a bird's-eye picture shows, metres, centred on birds_eye_center_m.
  float birds_eye_span_m = 90.0F;
  /// Centre of the bird's-eye pictures, metres (x, y).
  Eigen::Vector2f birds_eye_center_m = Eigen::Vector2f(12.0F, 0.0F);
  /// Clusters enlarged in 06_zoom when zoom_ids is empty: the nearest this many.
  std::size_t zoom_nearest = 4;
  /// Clusters enlarged in 06_zoom, by id (overrides zoom_nearest).
  std::vector<std::int32_t> zoom_ids;
  /// Frame name written in the titles (e.g. "000008"); empty: none.
  std::string frame;
  /// Look of the scene pictures (colour mode, boxes and titles are set per picture).
  SceneStyle scene;
  /// Layout of 06_zoom.
  ZoomStyle zoom;
  /// The points_vs_distance chart.
  DistancePlotStyle plot;

  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// One picture of the sequence and the file name it is written under.
struct NamedImage {
  /// File name, e.g. "03_clusters.png".
  std::string file_name;
  /// The picture, BGR.
  cv::Mat3b image;
};

/// The camera of the sequence's scene pictures.
[[nodiscard]] ViewCamera StudyCamera(const StudyRenderSettings& settings);

/// Renders the whole sequence of the pipeline's result on `cloud` (the cloud it ran on).
/// Throws std::invalid_argument when the result does not belong to the cloud.
[[nodiscard]] std::vector<NamedImage> RenderStudySequence(const PointCloud& cloud,
                                                          const PipelineResult& result,
                                                          const StudyRenderSettings& settings = {});

/// Renders the sequence and writes it into `dir` (created if missing) as PNG files; returns
/// the paths written. If a write fails, the files this call wrote are removed and the error
/// propagates.
std::vector<std::filesystem::path> WriteStudyRenders(const std::filesystem::path& dir,
                                                     const PointCloud& cloud,
                                                     const PipelineResult& result,
                                                     const StudyRenderSettings& settings = {});

}  // namespace lidarclust::viz
