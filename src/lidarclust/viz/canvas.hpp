#pragma once
/// A picture being drawn: a BGR image with a depth buffer, and the primitives the renders are
/// made of (points splatted as depth-tested disks, 3D segments clipped at the near plane, box
/// wireframes, outlined text). Drawing functions paint onto the canvas they are given, like
/// OpenCV's own drawing functions.

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/pipeline/palette.hpp"
#include "lidarclust/viz/view_camera.hpp"

namespace lidarclust::viz {

/// An image (8-bit BGR) and the depth of the nearest point drawn at each pixel (+inf: none).
struct Canvas {
  /// The picture, BGR.
  cv::Mat3b image;
  /// Depth per pixel, metres.
  cv::Mat1f depth_m;
};

/// A canvas of the camera's size filled with `background` and an empty depth buffer.
[[nodiscard]] Canvas MakeCanvas(const ViewCamera& camera, const Rgb& background);

/// The OpenCV colour (B, G, R) of an RGB colour.
[[nodiscard]] cv::Scalar ToScalar(const Rgb& color);

/// How points are splatted.
struct SplatStyle {
  /// Diameter of a point in the scene, metres: its disk shrinks with depth (perspective).
  float point_size_m = 0.08F;
  /// Smallest disk radius, pixels (0: a single pixel).
  float min_radius_px = 0.0F;
  /// Largest disk radius, pixels.
  float max_radius_px = 4.0F;
  /// Fraction of brightness lost at fade_distance_m and beyond (0: no fading), in [0, 1].
  float depth_fade = 0.0F;
  /// Depth at which the fade is complete, metres.
  float fade_distance_m = 80.0F;

  /// Throws std::invalid_argument naming the field for a negative, NaN or inverted value.
  void Validate() const;
};

/// Disk radius of a point at `depth_m`, pixels (clamped to the style's limits).
[[nodiscard]] float SplatRadiusPx(const ViewCamera& camera, const SplatStyle& style, float depth_m);

/// Paints a disk of `radius_px` (0..64, in half-pixel steps) about (round(u), round(v)) at
/// `depth_m`: a pixel takes it only when it is nearer than what the pixel holds.
void SplatDisk(Canvas& canvas, float u_px, float v_px, float depth_m, float radius_px,
               const cv::Vec3b& bgr);

/// Splats the points at `indices` (in that order) with their colours (`colors[i]` for point i)
/// as disks centred on round(u), round(v); a pixel takes a point only when the point is nearer
/// than what the pixel holds (ties keep the earlier point). std::invalid_argument when colors
/// does not match the points or an index is out of range.
void SplatPoints(Canvas& canvas, const ViewCamera& camera, const std::vector<Point3f>& points,
                 const Indices& indices, const std::vector<Rgb>& colors, const SplatStyle& style);

/// How lines and text are drawn.
struct LineStyle {
  /// Colour.
  Rgb color = {255, 255, 255};
  /// Thickness, pixels (at least 1).
  int thickness_px = 1;
  /// Anti-aliased (cv::LINE_AA) instead of 8-connected lines.
  bool antialias = true;
};

/// Draws the 3D segment a-b (sensor frame) on top of the image, clipped at the camera's near
/// plane; nothing when it lies wholly behind it.
void DrawSegment(Canvas& canvas, const ViewCamera& camera, const Point3f& a, const Point3f& b,
                 const LineStyle& style);

/// The 8 corners of an axis-aligned box: bit 0 of the index selects max x, bit 1 max y, bit 2
/// max z.
[[nodiscard]] std::array<Point3f, 8> BoxCorners(const Aabb& box);
/// The 8 corners of an oriented box: bit 0 of the index selects +length/2 (along yaw), bit 1
/// +width/2, bit 2 the top.
[[nodiscard]] std::array<Point3f, 8> BoxCorners(const OrientedBox& box);
/// The 12 edges of a box as pairs of corner indices (in BoxCorners' numbering).
[[nodiscard]] const std::array<std::array<int, 2>, 12>& BoxEdges();

/// Draws the 12 edges of a box given by its corners.
void DrawBoxWireframe(Canvas& canvas, const ViewCamera& camera,
                      const std::array<Point3f, 8>& corners, const LineStyle& style);

/// Pixel size of `text` at `scale` (cv::FONT_HERSHEY_SIMPLEX), including its outline.
[[nodiscard]] cv::Size TextSize(const std::string& text, double scale);
/// Writes `text` with its baseline-left corner at `origin_px`, with a dark outline so it reads on
/// any background.
void DrawText(Canvas& canvas, const std::string& text, cv::Point origin_px, double scale,
              const Rgb& color);

}  // namespace lidarclust::viz
