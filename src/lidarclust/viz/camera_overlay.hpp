#pragma once
/// Camera overlays: scan points projected into a camera image through a calibrated camera model
/// (fusion/camera_model.hpp: KITTI's P2 * R0_rect * Tr_velo_to_cam, or a pinhole with OpenCV
/// distortion), coloured by depth or by cluster, with 2D detection boxes and 3D boxes projected
/// as wireframes.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/fusion/camera_model.hpp"
#include "lidarclust/io/kitti_object.hpp"
#include "lidarclust/pipeline/palette.hpp"

namespace lidarclust::viz {

/// What the projected points' colours show.
enum class OverlayColorBy {
  kDepth,    ///< camera depth through the Turbo map (near red, far blue)
  kCluster,  ///< the cluster palette; ground and unassigned points are not drawn
};

/// A 2D box in the image (a detection or a label).
struct ImageBox {
  /// Left, top, right, bottom, pixels.
  Eigen::Vector4f ltrb_px = Eigen::Vector4f::Zero();
  /// Colour.
  Rgb color = {255, 255, 0};
  /// Text written above the box; empty: none.
  std::string text;
};

/// A 3D box given by its corners in the velodyne frame (BoxCorners numbering).
struct SceneBox {
  /// Corners, metres, velodyne frame.
  std::array<Point3f, 8> corners_velo;
  /// Colour.
  Rgb color = {0, 255, 0};
  /// Text written at the box's top; empty: none.
  std::string text;
};

/// How the overlay is drawn.
struct OverlayStyle {
  /// Colour mode of the points.
  OverlayColorBy color_by = OverlayColorBy::kDepth;
  /// Points nearer than this camera depth are not drawn, metres.
  float min_depth_m = 0.5F;
  /// Depth at the blue end of the depth map, metres.
  float max_depth_m = 60.0F;
  /// Radius of a projected point, pixels (0: one pixel).
  float point_radius_px = 1.5F;
  /// Project every cluster's oriented box as a wireframe in its colour.
  bool cluster_boxes = true;
  /// Thickness of box lines, pixels.
  int line_thickness_px = 2;
  /// Scale of box texts (cv::FONT_HERSHEY_SIMPLEX).
  double text_scale = 0.5;

  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The velodyne -> image_2 projection P2 * R0_rect * Tr_velo_to_cam (3 x 4).
[[nodiscard]] Eigen::Matrix<double, 3, 4> VeloToImage2(const io::KittiObjectCalib& calib);

/// The 8 corners of a KITTI label's 3D box in the velodyne frame (devkit computeBox3D: l along
/// the box's x, h up from the bottom centre, w across; rotation_y about the camera y axis),
/// in BoxCorners numbering (bit 0 +length, bit 1 +width, bit 2 top).
[[nodiscard]] std::array<Point3f, 8> KittiBoxCornersVelo(const io::KittiObject& object,
                                                         const io::KittiObjectCalib& calib);

/// Draws the overlay on a copy of `image_bgr` (an 8-bit BGR camera image): the points that lie
/// in front of the camera and inside the image (depth-tested, nearest on top), then the 3D boxes
/// (clusters' oriented boxes if enabled, then `scene_boxes`) clipped at min_depth_m, then the 2D
/// boxes. With distortion, box edges are drawn as polylines that follow it. `labels` must hold
/// one label per point in kCluster mode, and the camera's image size must be the image's (else
/// std::invalid_argument).
[[nodiscard]] cv::Mat3b RenderCameraOverlay(const cv::Mat3b& image_bgr,
                                            const fusion::CameraModel& camera,
                                            const PointCloud& cloud, const Labels& labels,
                                            const std::vector<ClusterInfo>& clusters,
                                            const std::vector<SceneBox>& scene_boxes,
                                            const std::vector<ImageBox>& image_boxes,
                                            const OverlayStyle& style = {});

}  // namespace lidarclust::viz
