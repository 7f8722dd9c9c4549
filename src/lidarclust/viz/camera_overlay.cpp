#include "lidarclust/viz/camera_overlay.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "lidarclust/fusion/projection.hpp"
#include "lidarclust/viz/canvas.hpp"
#include "lidarclust/viz/point_colors.hpp"

namespace lidarclust::viz {
namespace {

/// LiDAR -> camera (T_cam_lidar) and camera -> pixel (the model's intrinsics).
struct Projector {
  Eigen::Matrix4d T_cam_lidar;
  fusion::IntrinsicProjector intrinsics;
  bool distorted = false;

  [[nodiscard]] Eigen::Vector3d ToCam(const Point3f& p) const {
    return (T_cam_lidar * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0)).head<3>();
  }
  /// Pixel and depth of a camera point (depth = its z); nullopt where the model has none.
  [[nodiscard]] std::optional<PixelDepth> ToPixel(const Eigen::Vector3d& p_cam) const {
    const auto p = intrinsics.Project(p_cam);
    if (!p) return std::nullopt;
    return PixelDepth{static_cast<float>(p->pixel.x()), static_cast<float>(p->pixel.y()),
                      static_cast<float>(p_cam.z())};
  }
};

cv::Point ToPoint(const PixelDepth& p) {
  return {static_cast<int>(std::lround(std::clamp(static_cast<double>(p.u_px), -1e7, 1e7))),
          static_cast<int>(std::lround(std::clamp(static_cast<double>(p.v_px), -1e7, 1e7)))};
}

void DrawEdge(Canvas& canvas, const Projector& projector, Eigen::Vector3d a, Eigen::Vector3d b,
              double min_depth, const cv::Scalar& color, int thickness) {
  if (a.z() < min_depth && b.z() < min_depth) return;
  if (a.z() < min_depth || b.z() < min_depth) {
    const double t = (min_depth - a.z()) / (b.z() - a.z());
    (a.z() < min_depth ? a : b) = a + t * (b - a);
  }
  const cv::Rect guard(-4 * canvas.image.cols, -4 * canvas.image.rows, 9 * canvas.image.cols,
                       9 * canvas.image.rows);
  // A straight edge stays straight in a pinhole image; with distortion it bends: follow it.
  const int pieces = projector.distorted ? 16 : 1;
  std::optional<PixelDepth> previous = projector.ToPixel(a);
  for (int k = 1; k <= pieces; ++k) {
    const std::optional<PixelDepth> next =
        projector.ToPixel(a + (b - a) * (static_cast<double>(k) / pieces));
    if (previous && next) {
      cv::Point i0 = ToPoint(*previous), i1 = ToPoint(*next);
      if (cv::clipLine(guard, i0, i1))
        cv::line(canvas.image, i0, i1, color, thickness, cv::LINE_AA);
    }
    previous = next;
  }
}

void DrawBox(Canvas& canvas, const Projector& projector, const std::array<Point3f, 8>& corners,
             const Rgb& color, const std::string& text, const OverlayStyle& style) {
  std::array<Eigen::Vector3d, 8> rect;
  for (std::size_t k = 0; k < 8; ++k) rect[k] = projector.ToCam(corners[k]);
  for (const auto& [i, j] : BoxEdges()) {
    DrawEdge(canvas, projector, rect[static_cast<std::size_t>(i)],
             rect[static_cast<std::size_t>(j)], style.min_depth_m, ToScalar(color),
             style.line_thickness_px);
  }
  if (text.empty()) return;
  // Text above the highest visible top corner.
  std::optional<cv::Point> anchor;
  for (std::size_t k = 4; k < 8; ++k) {
    if (rect[k].z() < style.min_depth_m) continue;
    const std::optional<PixelDepth> p = projector.ToPixel(rect[k]);
    if (!p) continue;
    const cv::Point q = ToPoint(*p);
    if (!anchor || q.y < anchor->y) anchor = q;
  }
  if (anchor) DrawText(canvas, text, {anchor->x, anchor->y - 6}, style.text_scale, color);
}

}  // namespace

void OverlayStyle::Validate() const {
  if (!(min_depth_m > 0.0F && std::isfinite(min_depth_m))) {
    throw std::invalid_argument("OverlayStyle.min_depth_m must be positive and finite");
  }
  if (!(max_depth_m > min_depth_m && std::isfinite(max_depth_m))) {
    throw std::invalid_argument("OverlayStyle.max_depth_m must be finite and above min_depth_m");
  }
  if (!(point_radius_px >= 0.0F && point_radius_px <= 64.0F)) {
    throw std::invalid_argument("OverlayStyle.point_radius_px must be in [0, 64]");
  }
  if (line_thickness_px < 1 || line_thickness_px > 32) {
    throw std::invalid_argument("OverlayStyle.line_thickness_px must be in [1, 32]");
  }
  if (!(text_scale > 0.0 && text_scale <= 10.0)) {
    throw std::invalid_argument("OverlayStyle.text_scale must be in (0, 10]");
  }
}

Eigen::Matrix<double, 3, 4> VeloToImage2(const io::KittiObjectCalib& calib) {
  return calib.P2 * calib.T_cam_velo();
}

std::array<Point3f, 8> KittiBoxCornersVelo(const io::KittiObject& object,
                                           const io::KittiObjectCalib& calib) {
  // Devkit: x_corners = +-l/2, y_corners = 0 (bottom) or -h (top), z_corners = +-w/2, rotated
  // by rotation_y about y and moved to the bottom centre `location` (rectified camera frame).
  const double c = std::cos(object.rotation_y), s = std::sin(object.rotation_y);
  const Eigen::Matrix4d T_velo_rect = calib.T_cam_velo().inverse();
  std::array<Point3f, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const double x = ((k & 1) ? 0.5 : -0.5) * object.l;
    const double z = ((k & 2) ? 0.5 : -0.5) * object.w;
    const double y = (k & 4) ? -static_cast<double>(object.h) : 0.0;
    const Eigen::Vector4d rect(c * x + s * z + object.location.x(), y + object.location.y(),
                               -s * x + c * z + object.location.z(), 1.0);
    corners[static_cast<std::size_t>(k)] = (T_velo_rect * rect).head<3>().cast<float>();
  }
  return corners;
}

cv::Mat3b RenderCameraOverlay(const cv::Mat3b& image_bgr, const fusion::CameraModel& camera,
                              const PointCloud& cloud, const Labels& labels,
                              const std::vector<ClusterInfo>& clusters,
                              const std::vector<SceneBox>& scene_boxes,
                              const std::vector<ImageBox>& image_boxes, const OverlayStyle& style) {
  style.Validate();
  if (image_bgr.empty()) throw std::invalid_argument("RenderCameraOverlay: the image is empty");
  if (style.color_by == OverlayColorBy::kCluster && labels.size() != cloud.size()) {
    throw std::invalid_argument("RenderCameraOverlay: labels must hold one label per point");
  }
  if (camera.image_size.width != image_bgr.cols || camera.image_size.height != image_bgr.rows) {
    throw std::invalid_argument("RenderCameraOverlay: the camera's image size is not the image's");
  }
  const Projector projector{camera.T_cam_lidar,
                            fusion::IntrinsicProjector(camera, {style.min_depth_m}),
                            camera.HasDistortion()};
  Canvas canvas{image_bgr.clone(),
                cv::Mat1f(image_bgr.rows, image_bgr.cols, std::numeric_limits<float>::infinity())};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (style.color_by == OverlayColorBy::kCluster && labels[i] < 0) continue;
    const Eigen::Vector3d p_cam = projector.ToCam(cloud.points[i]);
    if (!(p_cam.z() >= style.min_depth_m)) continue;
    const std::optional<PixelDepth> projected = projector.ToPixel(p_cam);
    if (!projected) continue;
    const PixelDepth& p = *projected;
    const Rgb color = style.color_by == OverlayColorBy::kCluster
                          ? ClusterColor(labels[i])
                          : TurboColor(1.0F - (p.depth_m - style.min_depth_m) /
                                                  (style.max_depth_m - style.min_depth_m));
    SplatDisk(canvas, p.u_px, p.v_px, p.depth_m, style.point_radius_px,
              cv::Vec3b(color[2], color[1], color[0]));
  }
  if (style.cluster_boxes) {
    for (const auto& c : clusters) {
      DrawBox(canvas, projector, BoxCorners(c.obb), ClusterColor(c.id), "", style);
    }
  }
  for (const auto& box : scene_boxes) {
    DrawBox(canvas, projector, box.corners_velo, box.color, box.text, style);
  }
  for (const auto& box : image_boxes) {
    const cv::Point tl(static_cast<int>(std::lround(box.ltrb_px[0])),
                       static_cast<int>(std::lround(box.ltrb_px[1])));
    const cv::Point br(static_cast<int>(std::lround(box.ltrb_px[2])),
                       static_cast<int>(std::lround(box.ltrb_px[3])));
    cv::rectangle(canvas.image, tl, br, ToScalar(box.color), style.line_thickness_px, cv::LINE_AA);
    if (!box.text.empty()) {
      DrawText(canvas, box.text, {tl.x, tl.y - 6}, style.text_scale, box.color);
    }
  }
  return canvas.image;
}

}  // namespace lidarclust::viz
