#include "lidarclust/viz/scene_render.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "lidarclust/viz/overlays.hpp"

namespace lidarclust::viz {
namespace {

constexpr Rgb kRingColor = {58, 62, 74};
constexpr Rgb kRingTextColor = {120, 126, 140};
constexpr Rgb kAabbColor = {200, 200, 200};
constexpr Rgb kLabelColor = {240, 240, 240};
constexpr int kRingSegments = 180;

Rgb Scaled(const Rgb& c, float factor) {
  auto s = [factor](std::uint8_t v) { return static_cast<std::uint8_t>(std::lround(v * factor)); };
  return {s(c[0]), s(c[1]), s(c[2])};
}

/// Lighter version of a colour for lines drawn over points of that colour.
Rgb Lighter(const Rgb& c) {
  auto l = [](std::uint8_t v) { return static_cast<std::uint8_t>((v + 255) / 2); };
  return {l(c[0]), l(c[1]), l(c[2])};
}

void CheckInputs(const PointCloud& cloud, const Labels& labels,
                 const std::vector<ClusterInfo>& clusters) {
  if (labels.size() != cloud.size()) {
    throw std::invalid_argument("RenderScene: labels must hold one label per point");
  }
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (clusters[i].id != static_cast<std::int32_t>(i)) {
      throw std::invalid_argument("RenderScene: clusters[i].id must be i");
    }
  }
}

/// Where the camera's optical axis meets the ground plane, as a depth (nullopt: never).
std::optional<float> GroundDepthAtCentre(const ViewCamera& camera, float ground_z_m) {
  const Eigen::Matrix3f R = camera.T_cam_sensor.linear();
  const Eigen::Vector3f centre = -(R.transpose() * camera.T_cam_sensor.translation());
  const Eigen::Vector3f axis = R.transpose() * Eigen::Vector3f::UnitZ();
  if (!(axis.z() < -1e-3F)) return std::nullopt;
  const float depth = (ground_z_m - centre.z()) / axis.z();
  return depth > camera.near_m ? std::optional<float>(depth) : std::nullopt;
}

void DrawRangeRings(Canvas& canvas, const ViewCamera& camera, const SceneStyle& style) {
  const LineStyle line{kRingColor, 1, style.antialias};
  for (float r = style.ring_step_m; r <= style.ring_max_m + 1e-3F; r += style.ring_step_m) {
    for (int k = 0; k < kRingSegments; ++k) {
      const double a0 = 2.0 * std::numbers::pi * k / kRingSegments;
      const double a1 = 2.0 * std::numbers::pi * (k + 1) / kRingSegments;
      DrawSegment(canvas, camera,
                  Point3f(r * static_cast<float>(std::cos(a0)),
                          r * static_cast<float>(std::sin(a0)), style.ground_z_m),
                  Point3f(r * static_cast<float>(std::cos(a1)),
                          r * static_cast<float>(std::sin(a1)), style.ground_z_m),
                  line);
    }
    // Label on the ring, front right of the sensor.
    const auto at = Project(camera, Point3f(r * 0.7071F, -r * 0.7071F, style.ground_z_m));
    if (at) {
      DrawText(canvas, fmt::format("{:g} m", r),
               {static_cast<int>(std::lround(at->u_px)) + 4,
                static_cast<int>(std::lround(at->v_px)) - 4},
               style.text_scale * 0.85, kRingTextColor);
    }
  }
}

void DrawSensor(Canvas& canvas, const ViewCamera& camera, const SceneStyle& style) {
  const auto origin = Project(camera, Point3f::Zero());
  const auto ahead = Project(camera, Point3f(2.5F, 0.0F, 0.0F));
  if (!origin) return;
  const cv::Point c(static_cast<int>(std::lround(origin->u_px)),
                    static_cast<int>(std::lround(origin->v_px)));
  const int line_type = style.antialias ? cv::LINE_AA : cv::LINE_8;
  cv::circle(canvas.image, c, 5, cv::Scalar(0, 0, 0), cv::FILLED, line_type);
  cv::circle(canvas.image, c, 4, cv::Scalar(255, 255, 255), cv::FILLED, line_type);
  if (ahead) {
    cv::arrowedLine(
        canvas.image, c,
        {static_cast<int>(std::lround(ahead->u_px)), static_cast<int>(std::lround(ahead->v_px))},
        cv::Scalar(255, 255, 255), 2, line_type, 0, 0.3);
  }
}

}  // namespace

void SceneStyle::Validate() const {
  splat.Validate();
  if (!(dim_factor >= 0.0F && dim_factor <= 1.0F)) {
    throw std::invalid_argument("SceneStyle.dim_factor must be in [0, 1]");
  }
  if (range_rings) {
    if (!(ring_step_m > 0.0F && std::isfinite(ring_step_m))) {
      throw std::invalid_argument("SceneStyle.ring_step_m must be positive and finite");
    }
    if (!(ring_max_m >= 0.0F && std::isfinite(ring_max_m)) || ring_max_m / ring_step_m > 1000) {
      throw std::invalid_argument("SceneStyle.ring_max_m must be finite, at most 1000 rings");
    }
  }
  if (!std::isfinite(ground_z_m))
    throw std::invalid_argument("SceneStyle.ground_z_m must be finite");
  if (line_thickness_px < 1 || line_thickness_px > 32) {
    throw std::invalid_argument("SceneStyle.line_thickness_px must be in [1, 32]");
  }
  if (!(text_scale > 0.0 && text_scale <= 10.0)) {
    throw std::invalid_argument("SceneStyle.text_scale must be in (0, 10]");
  }
}

cv::Mat3b RenderScene(const PointCloud& cloud, const Labels& labels,
                      const std::vector<ClusterInfo>& clusters, const ViewCamera& camera,
                      const SceneStyle& style) {
  style.Validate();
  CheckInputs(cloud, labels, clusters);
  Canvas canvas = MakeCanvas(camera, style.background);
  if (style.range_rings) DrawRangeRings(canvas, camera, style);

  // Points: colour per mode, context overrides, dimming outside the focus.
  std::vector<Rgb> colors = PointColors(cloud, labels, style.color_by, style.colors);
  std::vector<bool> in_focus;
  if (!style.focus.empty()) {
    in_focus.assign(clusters.size(), false);
    for (const auto id : style.focus) {
      if (id < 0 || static_cast<std::size_t>(id) >= clusters.size()) {
        throw std::invalid_argument("SceneStyle.focus: no cluster " + std::to_string(id));
      }
      in_focus[static_cast<std::size_t>(id)] = true;
    }
  }
  Indices drawn;
  drawn.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t label = labels[i];
    const bool show = label == kGround ? style.show_ground
                      : label < 0      ? style.show_unassigned
                                       : style.show_clusters;
    if (!show) continue;
    if (label == kGround && style.ground_color) colors[i] = *style.ground_color;
    if (label == kUnassigned && style.unassigned_color) colors[i] = *style.unassigned_color;
    const bool dimmed =
        !in_focus.empty() && (label < 0 || !in_focus[static_cast<std::size_t>(label)]);
    if (dimmed) colors[i] = Scaled(colors[i], style.dim_factor);
    drawn.push_back(static_cast<std::uint32_t>(i));
  }
  SplatPoints(canvas, camera, cloud.points, drawn, colors, style.splat);

  // The clusters to decorate, farthest from the camera first so nearer boxes stay on top.
  std::vector<std::pair<float, std::int32_t>> decorated;
  for (const auto& c : clusters) {
    if (!in_focus.empty() && !in_focus[static_cast<std::size_t>(c.id)]) continue;
    const float depth = (camera.T_cam_sensor * c.centroid_m).z();
    decorated.emplace_back(-depth, c.id);
  }
  std::sort(decorated.begin(), decorated.end());
  const int thickness = style.line_thickness_px;
  for (const auto& [unused, id] : decorated) {
    const ClusterInfo& c = clusters[static_cast<std::size_t>(id)];
    const Rgb color = ClusterColor(c.id);
    if (style.distance_lines) {
      DrawSegment(canvas, camera, Point3f::Zero(), c.centroid_m,
                  {Scaled(Lighter(color), 0.8F), thickness, style.antialias});
    }
    if (style.aabb) {
      DrawBoxWireframe(canvas, camera, BoxCorners(c.aabb),
                       {kAabbColor, thickness, style.antialias});
    }
    if (style.obb) {
      DrawBoxWireframe(canvas, camera, BoxCorners(c.obb),
                       {Lighter(color), thickness, style.antialias});
    }
    if (style.centers) {
      if (const auto p = Project(camera, c.centroid_m)) {
        const cv::Point centre(static_cast<int>(std::lround(p->u_px)),
                               static_cast<int>(std::lround(p->v_px)));
        const int line_type = style.antialias ? cv::LINE_AA : cv::LINE_8;
        cv::circle(canvas.image, centre, 4, cv::Scalar(255, 255, 255), cv::FILLED, line_type);
        cv::circle(canvas.image, centre, 3, ToScalar(color), cv::FILLED, line_type);
      }
    }
  }
  if (style.sensor_marker) DrawSensor(canvas, camera, style);

  // Legend, scale bar and title first: the labels keep out of them.
  std::vector<cv::Rect> reserved;
  if (style.legend) {
    LegendContent legend;
    legend.color_by = style.color_by;
    legend.range = ColorRangeFor(cloud, style.color_by, style.colors);
    legend.clusters = &clusters;
    legend.ground = style.show_ground && style.color_by != ColorBy::kGround &&
                    (style.ground_color || style.color_by == ColorBy::kCluster);
    legend.ground_color = style.ground_color.value_or(ClusterColor(kGround));
    reserved.push_back(DrawLegend(canvas, legend, style.text_scale));
  }
  if (style.scale_bar) {
    if (camera.projection == Projection::kOrthographic) {
      reserved.push_back(DrawScaleBar(canvas, camera.px_per_m, "", style.text_scale));
    } else if (const auto depth = GroundDepthAtCentre(camera, style.ground_z_m)) {
      reserved.push_back(DrawScaleBar(canvas, camera.focal_px / *depth,
                                      fmt::format(" at {:.0f} m depth", *depth), style.text_scale));
    }
  }
  reserved.push_back(DrawTitle(canvas, style.title, style.caption, style.text_scale));

  // Distance (and id) labels, nearest clusters first, never overlapping.
  if (style.distance_lines || style.cluster_ids) {
    std::vector<std::pair<float, std::int32_t>> by_distance;
    by_distance.reserve(decorated.size());
    for (const auto& [unused, id] : decorated) {
      by_distance.emplace_back(clusters[static_cast<std::size_t>(id)].distance_m, id);
    }
    std::sort(by_distance.begin(), by_distance.end());
    LabelPlacer placer;
    for (const auto& rect : reserved) placer.Reserve(rect);
    std::size_t written = 0;
    for (const auto& [distance, id] : by_distance) {
      if (style.distance_lines && written >= style.distance_labels && !style.cluster_ids) break;
      const auto p = Project(camera, clusters[static_cast<std::size_t>(id)].centroid_m);
      if (!p) continue;
      const bool with_distance = style.distance_lines && written < style.distance_labels;
      const std::string text = style.cluster_ids
                                   ? (with_distance ? fmt::format("id {} {:.1f} m", id, distance)
                                                    : fmt::format("id {}", id))
                                   : fmt::format("{:.1f} m", distance);
      const cv::Size size = TextSize(text, style.text_scale);
      const cv::Point origin(static_cast<int>(std::lround(p->u_px)) + 7,
                             static_cast<int>(std::lround(p->v_px)) - 5);
      const cv::Rect rect(origin.x - 3, origin.y - size.height + 6, size.width, size.height);
      if (!placer.TryPlace(rect, canvas.image.size())) continue;
      DrawText(canvas, text, origin, style.text_scale, kLabelColor);
      ++written;
    }
  }

  return canvas.image;
}

}  // namespace lidarclust::viz
