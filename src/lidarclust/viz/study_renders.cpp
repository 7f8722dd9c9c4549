#include "lidarclust/viz/study_renders.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "lidarclust/viz/png.hpp"

namespace lidarclust::viz {
namespace {

/// Ground drawn dim behind the clusters, so they stand out but the road still reads.
constexpr Rgb kContextGround = {58, 58, 64};

std::string Titled(const StudyRenderSettings& settings, const std::string& what) {
  return settings.frame.empty() ? what : fmt::format("{}  (KITTI frame {})", what, settings.frame);
}

}  // namespace

void StudyRenderSettings::Validate() const {
  if (!eye_m.allFinite() || !target_m.allFinite()) {
    throw std::invalid_argument("StudyRenderSettings.eye_m and target_m must be finite");
  }
  if (!(birds_eye_span_m > 0.0F && std::isfinite(birds_eye_span_m))) {
    throw std::invalid_argument("StudyRenderSettings.birds_eye_span_m must be positive");
  }
  if (!birds_eye_center_m.allFinite()) {
    throw std::invalid_argument("StudyRenderSettings.birds_eye_center_m must be finite");
  }
  scene.Validate();
  zoom.Validate();
  plot.Validate();
  (void)StudyCamera(*this);  // sizes, field of view and eye/target checks
}

ViewCamera StudyCamera(const StudyRenderSettings& settings) {
  if (settings.birds_eye) {
    const Eigen::Vector2f half(0.5F * settings.birds_eye_span_m, 0.5F * settings.birds_eye_span_m);
    return FitBirdsEye(settings.birds_eye_center_m - half, settings.birds_eye_center_m + half,
                       settings.width_px, settings.height_px, 8);
  }
  return LookAtCamera(settings.eye_m, settings.target_m, Eigen::Vector3f::UnitZ(), settings.fov_deg,
                      settings.width_px, settings.height_px);
}

std::vector<NamedImage> RenderStudySequence(const PointCloud& cloud, const PipelineResult& result,
                                            const StudyRenderSettings& settings) {
  settings.Validate();
  if (result.labels.size() != cloud.size()) {
    throw std::invalid_argument("RenderStudySequence: the result's labels do not match the cloud");
  }
  const ViewCamera camera = StudyCamera(settings);
  std::size_t clustered = 0, unassigned = 0;
  for (const auto label : result.labels) {
    clustered += label >= 0 ? 1 : 0;
    unassigned += label == kUnassigned ? 1 : 0;
  }
  const Labels& labels = result.labels;
  const auto& clusters = result.clusters;
  std::vector<NamedImage> images;
  auto add = [&](const std::string& name, const SceneStyle& style) {
    images.push_back({name, RenderScene(cloud, labels, clusters, camera, style)});
  };
  SceneStyle base = settings.scene;
  if (!settings.birds_eye) {
    base.splat.depth_fade = std::max(base.splat.depth_fade, 0.45F);
  }

  SceneStyle raw = base;
  raw.color_by = ColorBy::kHeight;
  raw.title = Titled(settings, "01 raw scan");
  raw.caption = fmt::format("{} points, coloured by height", cloud.size());
  add("01_raw.png", raw);

  SceneStyle filtered = base;
  filtered.color_by = ColorBy::kHeight;
  filtered.show_ground = false;
  filtered.show_unassigned = false;
  filtered.title = Titled(settings, "02 after ground and noise removal");
  filtered.caption = fmt::format("{} points kept; {} ground, {} outside the region or noise",
                                 clustered, result.ground_points, unassigned);
  add("02_filtered.png", filtered);

  SceneStyle clusters_style = base;
  clusters_style.color_by = ColorBy::kCluster;
  clusters_style.show_unassigned = false;
  clusters_style.ground_color = kContextGround;
  clusters_style.title = Titled(settings, "03 clusters");
  clusters_style.caption =
      fmt::format("{} clusters, {} points; ground in grey", clusters.size(), clustered);
  add("03_clusters.png", clusters_style);

  SceneStyle boxes = clusters_style;
  boxes.obb = true;
  boxes.title = Titled(settings, "04 boxes");
  boxes.caption = "minimum-area oriented boxes in the cluster's colour (06 adds axis-aligned ones)";
  add("04_boxes.png", boxes);

  SceneStyle distances = clusters_style;
  distances.centers = true;
  distances.distance_lines = true;
  distances.title = Titled(settings, "05 distances");
  distances.caption =
      fmt::format("lines from the sensor to every cluster centre; the nearest {} distances written",
                  distances.distance_labels);
  add("05_distances.png", distances);

  ZoomStyle zoom = settings.zoom;
  zoom.scene.color_by = ColorBy::kCluster;
  zoom.scene.obb = true;
  zoom.scene.aabb = true;
  zoom.scene.centers = true;
  zoom.scene.show_unassigned = true;
  zoom.scene.ground_color = kContextGround;
  zoom.scene.legend = false;
  zoom.scene.range_rings = false;
  zoom.scene.sensor_marker = false;
  zoom.scene.splat.point_size_m = std::max(zoom.scene.splat.point_size_m, 0.06F);
  const std::vector<std::int32_t> ids = settings.zoom_ids.empty()
                                            ? NearestClusters(clusters, settings.zoom_nearest)
                                            : settings.zoom_ids;
  images.push_back({"06_zoom.png", RenderZoom(cloud, labels, clusters, ids, zoom)});

  DistancePlotStyle plot = settings.plot;
  if (!settings.frame.empty()) plot.title += fmt::format("  (KITTI frame {})", settings.frame);
  images.push_back({"points_vs_distance.png", RenderPointsVsDistance(clusters, plot)});
  return images;
}

std::vector<std::filesystem::path> WriteStudyRenders(const std::filesystem::path& dir,
                                                     const PointCloud& cloud,
                                                     const PipelineResult& result,
                                                     const StudyRenderSettings& settings) {
  const std::vector<NamedImage> images = RenderStudySequence(cloud, result, settings);
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  try {
    for (const auto& named : images) {
      const auto path = dir / named.file_name;
      WritePng(path, named.image);
      written.push_back(path);
    }
  } catch (...) {
    std::error_code ignored;
    for (const auto& path : written) std::filesystem::remove(path, ignored);
    throw;
  }
  return written;
}

}  // namespace lidarclust::viz
