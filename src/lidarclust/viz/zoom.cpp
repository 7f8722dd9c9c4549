#include "lidarclust/viz/zoom.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lidarclust::viz {
namespace {

float Radians(float deg) { return deg * static_cast<float>(std::numbers::pi) / 180.0F; }

}  // namespace

std::vector<std::int32_t> NearestClusters(const std::vector<ClusterInfo>& clusters,
                                          std::size_t count) {
  std::vector<std::pair<float, std::int32_t>> order;
  order.reserve(clusters.size());
  for (const auto& c : clusters) order.emplace_back(c.distance_m, c.id);
  std::sort(order.begin(), order.end());
  std::vector<std::int32_t> ids;
  for (std::size_t i = 0; i < std::min(count, order.size()); ++i) ids.push_back(order[i].second);
  return ids;
}

void ZoomStyle::Validate() const {
  if (tile_width_px < 16 || tile_height_px < 16) {
    throw std::invalid_argument("ZoomStyle.tile_width_px and tile_height_px must be >= 16");
  }
  if (columns < 1) throw std::invalid_argument("ZoomStyle.columns must be >= 1");
  if (!(fov_deg > 1.0F && fov_deg < 170.0F)) {
    throw std::invalid_argument("ZoomStyle.fov_deg must be in (1, 170)");
  }
  if (!(elevation_deg >= 0.0F && elevation_deg < 89.0F)) {
    throw std::invalid_argument("ZoomStyle.elevation_deg must be in [0, 89)");
  }
  if (!(margin >= 1.0F && std::isfinite(margin))) {
    throw std::invalid_argument("ZoomStyle.margin must be >= 1 and finite");
  }
  scene.Validate();
}

ViewCamera ZoomCamera(const ClusterInfo& cluster, const ZoomStyle& style) {
  const Point3f target = cluster.obb.center_m;
  Eigen::Vector2f horizontal(target.x(), target.y());
  // Seen from the sensor's side; a cluster at the origin is seen from behind (-x).
  horizontal = horizontal.norm() > 1e-3F ? horizontal.normalized() : Eigen::Vector2f(1.0F, 0.0F);
  const float radius = std::max(0.5F * cluster.obb.size_m.norm(), 0.5F);
  const float distance = style.margin * radius / std::sin(0.5F * Radians(style.fov_deg));
  const float elevation = Radians(style.elevation_deg);
  const Point3f eye =
      target - distance * std::cos(elevation) * Point3f(horizontal.x(), horizontal.y(), 0.0F) +
      Point3f(0.0F, 0.0F, distance * std::sin(elevation));
  ViewCamera camera = LookAtCamera(eye, target, Eigen::Vector3f::UnitZ(), style.fov_deg,
                                   style.tile_width_px, style.tile_height_px);
  camera.near_m = 0.05F;
  return camera;
}

cv::Mat3b RenderZoom(const PointCloud& cloud, const Labels& labels,
                     const std::vector<ClusterInfo>& clusters, const std::vector<std::int32_t>& ids,
                     const ZoomStyle& style) {
  style.Validate();
  for (const auto id : ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= clusters.size()) {
      throw std::invalid_argument("RenderZoom: no cluster " + std::to_string(id));
    }
  }
  const int tiles = std::max<int>(1, static_cast<int>(ids.size()));
  const int columns = std::min(style.columns, tiles);
  const int rows = (tiles + columns - 1) / columns;
  constexpr int kGap = 2;
  cv::Mat3b mosaic(rows * style.tile_height_px + (rows - 1) * kGap,
                   columns * style.tile_width_px + (columns - 1) * kGap, cv::Vec3b(60, 60, 60));
  if (ids.empty()) {
    SceneStyle empty = style.scene;
    empty.title = "no cluster to enlarge";
    Canvas canvas =
        MakeCanvas(BirdsEyeCamera({0, 0}, 1.0F, mosaic.cols, mosaic.rows), empty.background);
    DrawText(canvas, empty.title, {12, 30}, empty.text_scale * 1.35, {235, 235, 235});
    return canvas.image;
  }
  for (std::size_t t = 0; t < ids.size(); ++t) {
    const ClusterInfo& c = clusters[static_cast<std::size_t>(ids[t])];
    SceneStyle tile = style.scene;
    tile.focus = {c.id};
    tile.title = fmt::format("cluster id {}", c.id);
    tile.caption =
        fmt::format("{} points, {:.1f} m away, box {:.1f} x {:.1f} x {:.1f} m", c.num_points,
                    c.distance_m, c.obb.size_m.x(), c.obb.size_m.y(), c.obb.size_m.z());
    const cv::Mat3b image = RenderScene(cloud, labels, clusters, ZoomCamera(c, style), tile);
    const int row = static_cast<int>(t) / columns, col = static_cast<int>(t) % columns;
    image.copyTo(
        mosaic(cv::Rect(col * (style.tile_width_px + kGap), row * (style.tile_height_px + kGap),
                        style.tile_width_px, style.tile_height_px)));
  }
  return mosaic;
}

}  // namespace lidarclust::viz
