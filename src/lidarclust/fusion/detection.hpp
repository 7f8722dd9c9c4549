#pragma once
/// 2D detections in an image: the box, the class and the score, with the box overlap and the
/// per-class non-maximum suppression every detector ends with.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace lidarclust::fusion {

/// One object found in an image.
struct Detection {
  /// Left, top, right, bottom, pixels of the image (right >= left, bottom >= top).
  Eigen::Vector4f box = Eigen::Vector4f::Zero();
  /// The detector's class index (COCO index for YOLOX/YOLOv5; KittiTypeIndex for label_2).
  int class_id = 0;
  /// The class's name ("car", "person", ... or the label_2 type "Car", "Pedestrian", ...).
  std::string class_name;
  /// Confidence in [0, 1] (1 for the label_2 oracle).
  float score = 1.0F;
};

/// Area of a box, pixels^2 (0 for an inverted or degenerate box).
[[nodiscard]] float BoxArea(const Eigen::Vector4f& box);

/// Intersection over union of two boxes (0 when both are empty).
[[nodiscard]] float BoxIou(const Eigen::Vector4f& a, const Eigen::Vector4f& b);

/// Greedy non-maximum suppression per class id: in decreasing score (ties: input order), a
/// detection is dropped when its IoU with a kept detection of the same class_id is above
/// `iou_threshold`. Returns the kept detections in that order. Throws std::invalid_argument
/// naming iou_threshold when it is outside [0, 1].
[[nodiscard]] std::vector<Detection> NonMaxSuppression(std::vector<Detection> detections,
                                                       float iou_threshold);

/// The detections whose class_name is one of `class_names` (all of them when it is empty), in
/// input order. Names compare case-insensitively.
[[nodiscard]] std::vector<Detection> KeepClasses(const std::vector<Detection>& detections,
                                                 const std::vector<std::string>& class_names);

}  // namespace lidarclust::fusion
