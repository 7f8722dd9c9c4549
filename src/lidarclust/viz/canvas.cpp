#include "lidarclust/viz/canvas.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lidarclust::viz {
namespace {

constexpr float kMaxRadiusPx = 64.0F;
constexpr int kLineShift = 4;  // cv::line sub-pixel bits: coordinates in 1/16 pixel
constexpr double kTextOutlinePx = 3.0;

/// Offsets (dx, dy) of the pixels within `radius_px` of a centre pixel.
std::vector<cv::Point> DiskOffsets(float radius_px) {
  std::vector<cv::Point> offsets;
  const int r = static_cast<int>(std::floor(radius_px));
  const float r2 = radius_px * radius_px + 1e-3F;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (static_cast<float>(dx * dx + dy * dy) <= r2) offsets.emplace_back(dx, dy);
    }
  }
  return offsets;
}

/// Liang-Barsky clipping of the 2D segment p0-p1 to [lo, hi]; false when nothing is left.
bool ClipSegment2d(cv::Point2d& p0, cv::Point2d& p1, const cv::Point2d& lo, const cv::Point2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = p1.x - p0.x, dy = p1.y - p0.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {p0.x - lo.x, hi.x - p0.x, p0.y - lo.y, hi.y - p0.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const cv::Point2d a = p0, d(dx, dy);
  p0 = a + t0 * d;
  p1 = a + t1 * d;
  return true;
}

cv::Point Fixed(const cv::Point2d& p) {
  constexpr double kScale = 1 << kLineShift;
  return {static_cast<int>(std::lround(p.x * kScale)), static_cast<int>(std::lround(p.y * kScale))};
}

}  // namespace

Canvas MakeCanvas(const ViewCamera& camera, const Rgb& background) {
  camera.Validate();
  Canvas canvas;
  canvas.image = cv::Mat3b(camera.height_px, camera.width_px,
                           cv::Vec3b(background[2], background[1], background[0]));
  canvas.depth_m =
      cv::Mat1f(camera.height_px, camera.width_px, std::numeric_limits<float>::infinity());
  return canvas;
}

cv::Scalar ToScalar(const Rgb& color) {
  return {double(color[2]), double(color[1]), double(color[0])};
}

void SplatStyle::Validate() const {
  auto check = [](float value, const char* field, float hi) {
    if (!(value >= 0.0F && value <= hi)) {
      throw std::invalid_argument(std::string("SplatStyle.") + field + " must be in [0, " +
                                  std::to_string(hi) + "], got " + std::to_string(value));
    }
  };
  check(point_size_m, "point_size_m", std::numeric_limits<float>::max());
  check(min_radius_px, "min_radius_px", kMaxRadiusPx);
  check(max_radius_px, "max_radius_px", kMaxRadiusPx);
  check(depth_fade, "depth_fade", 1.0F);
  if (max_radius_px < min_radius_px) {
    throw std::invalid_argument("SplatStyle.max_radius_px must be >= min_radius_px");
  }
  if (!(fade_distance_m > 0.0F && std::isfinite(fade_distance_m))) {
    throw std::invalid_argument("SplatStyle.fade_distance_m must be positive and finite");
  }
}

float SplatRadiusPx(const ViewCamera& camera, const SplatStyle& style, float depth_m) {
  const float radius = camera.projection == Projection::kOrthographic
                           ? 0.5F * style.point_size_m * camera.px_per_m
                           : 0.5F * style.point_size_m * camera.focal_px / depth_m;
  return std::clamp(radius, style.min_radius_px, style.max_radius_px);
}

void SplatDisk(Canvas& canvas, float u_px, float v_px, float depth_m, float radius_px,
               const cv::Vec3b& bgr) {
  // Disks for radii 0..64 in half-pixel steps, built once.
  static const std::vector<std::vector<cv::Point>> kDisks = [] {
    std::vector<std::vector<cv::Point>> disks;
    for (int s = 0; s <= static_cast<int>(2 * kMaxRadiusPx); ++s)
      disks.push_back(DiskOffsets(0.5F * s));
    return disks;
  }();
  const float u = std::round(u_px), v = std::round(v_px);
  const int width = canvas.image.cols, height = canvas.image.rows;
  if (!(u > -kMaxRadiusPx - 1 && u < width + kMaxRadiusPx + 1 && v > -kMaxRadiusPx - 1 &&
        v < height + kMaxRadiusPx + 1)) {
    return;
  }
  const float step = std::clamp(std::round(radius_px * 2.0F), 0.0F, 2 * kMaxRadiusPx);
  const auto& disk = kDisks[static_cast<std::size_t>(step)];
  const int cu = static_cast<int>(u), cv_row = static_cast<int>(v);
  for (const auto& d : disk) {
    const int x = cu + d.x, y = cv_row + d.y;
    if (x < 0 || y < 0 || x >= width || y >= height) continue;
    float& z = canvas.depth_m(y, x);
    if (depth_m < z) {
      z = depth_m;
      canvas.image(y, x) = bgr;
    }
  }
}

void SplatPoints(Canvas& canvas, const ViewCamera& camera, const std::vector<Point3f>& points,
                 const Indices& indices, const std::vector<Rgb>& colors, const SplatStyle& style) {
  style.Validate();
  if (colors.size() != points.size()) {
    throw std::invalid_argument("SplatPoints: colors must hold one colour per point");
  }
  for (const auto i : indices) {
    if (i >= points.size()) throw std::invalid_argument("SplatPoints: index out of range");
    const auto pixel = Project(camera, points[i]);
    if (!pixel) continue;
    const float depth = pixel->depth_m;
    const float fade = 1.0F - style.depth_fade * std::min(1.0F, depth / style.fade_distance_m);
    const Rgb& c = colors[i];
    const cv::Vec3b bgr(static_cast<std::uint8_t>(std::lround(c[2] * fade)),
                        static_cast<std::uint8_t>(std::lround(c[1] * fade)),
                        static_cast<std::uint8_t>(std::lround(c[0] * fade)));
    SplatDisk(canvas, pixel->u_px, pixel->v_px, depth, SplatRadiusPx(camera, style, depth), bgr);
  }
}

void DrawSegment(Canvas& canvas, const ViewCamera& camera, const Point3f& a, const Point3f& b,
                 const LineStyle& style) {
  Eigen::Vector3f a_cam = camera.T_cam_sensor * a;
  Eigen::Vector3f b_cam = camera.T_cam_sensor * b;
  if (camera.projection == Projection::kPerspective) {
    const float near = camera.near_m;
    if (a_cam.z() < near && b_cam.z() < near) return;
    if (a_cam.z() < near || b_cam.z() < near) {
      const float t = (near - a_cam.z()) / (b_cam.z() - a_cam.z());
      const Eigen::Vector3f cut = a_cam + t * (b_cam - a_cam);
      (a_cam.z() < near ? a_cam : b_cam) = Eigen::Vector3f(cut.x(), cut.y(), near);
    }
  }
  const auto pa = ProjectCamera(camera, a_cam);
  const auto pb = ProjectCamera(camera, b_cam);
  if (!pa || !pb) return;
  cv::Point2d p0(pa->u_px, pa->v_px), p1(pb->u_px, pb->v_px);
  // A guard band around the image keeps coordinates small for cv::line's fixed-point maths.
  const double w = canvas.image.cols, h = canvas.image.rows;
  if (!ClipSegment2d(p0, p1, {-w - 16, -h - 16}, {2 * w + 16, 2 * h + 16})) return;
  cv::line(canvas.image, Fixed(p0), Fixed(p1), ToScalar(style.color),
           std::max(1, style.thickness_px), style.antialias ? cv::LINE_AA : cv::LINE_8, kLineShift);
}

std::array<Point3f, 8> BoxCorners(const Aabb& box) {
  std::array<Point3f, 8> corners;
  for (int k = 0; k < 8; ++k) {
    corners[static_cast<std::size_t>(k)] =
        Point3f((k & 1) ? box.max_m.x() : box.min_m.x(), (k & 2) ? box.max_m.y() : box.min_m.y(),
                (k & 4) ? box.max_m.z() : box.min_m.z());
  }
  return corners;
}

std::array<Point3f, 8> BoxCorners(const OrientedBox& box) {
  const float c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const Eigen::Vector3f along(c, s, 0.0F), across(-s, c, 0.0F);
  std::array<Point3f, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const float l = (k & 1) ? 0.5F : -0.5F, w = (k & 2) ? 0.5F : -0.5F, h = (k & 4) ? 0.5F : -0.5F;
    corners[static_cast<std::size_t>(k)] = box.center_m + l * box.size_m.x() * along +
                                           w * box.size_m.y() * across +
                                           Eigen::Vector3f(0.0F, 0.0F, h * box.size_m.z());
  }
  return corners;
}

const std::array<std::array<int, 2>, 12>& BoxEdges() {
  static constexpr std::array<std::array<int, 2>, 12> kEdges = {{{0, 1},
                                                                 {2, 3},
                                                                 {4, 5},
                                                                 {6, 7},
                                                                 {0, 2},
                                                                 {1, 3},
                                                                 {4, 6},
                                                                 {5, 7},
                                                                 {0, 4},
                                                                 {1, 5},
                                                                 {2, 6},
                                                                 {3, 7}}};
  return kEdges;
}

void DrawBoxWireframe(Canvas& canvas, const ViewCamera& camera,
                      const std::array<Point3f, 8>& corners, const LineStyle& style) {
  for (const auto& [i, j] : BoxEdges()) {
    DrawSegment(canvas, camera, corners[static_cast<std::size_t>(i)],
                corners[static_cast<std::size_t>(j)], style);
  }
}

cv::Size TextSize(const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  const int pad = static_cast<int>(kTextOutlinePx);
  return {size.width + 2 * pad, size.height + baseline + 2 * pad};
}

void DrawText(Canvas& canvas, const std::string& text, cv::Point origin_px, double scale,
              const Rgb& color) {
  cv::putText(canvas.image, text, origin_px, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0),
              static_cast<int>(kTextOutlinePx), cv::LINE_AA);
  cv::putText(canvas.image, text, origin_px, cv::FONT_HERSHEY_SIMPLEX, scale, ToScalar(color), 1,
              cv::LINE_AA);
}

}  // namespace lidarclust::viz
