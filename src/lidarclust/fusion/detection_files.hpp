#pragma once
/// Detections from files, so that any detector's output (or the ground truth) can drive the
/// fusion: KITTI `label_2` 2D boxes (the oracle detector) and a simple JSON / CSV format.
///
/// JSON: `{"detections": [{"box": [left, top, right, bottom], "class": "car", "score": 0.9,
/// "class_id": 2}, ...]}` or the bare array; "box" and "class" are required, "score" defaults
/// to 1 and "class_id" to -1. Pixels of the image the scan is projected into.
///
/// CSV: a header naming the columns `left,top,right,bottom,class` and optionally `score` and
/// `class_id` (any order), then one detection per line; blank lines and lines starting with
/// `#` are skipped; fields are separated by commas and trimmed of spaces.

#include <filesystem>
#include <string_view>
#include <vector>

#include "lidarclust/fusion/detection.hpp"
#include "lidarclust/io/kitti_object.hpp"

namespace lidarclust::fusion {

/// Index of a label_2 type in the devkit's order (Car 0, Van 1, Truck 2, Pedestrian 3,
/// Person_sitting 4, Cyclist 5, Tram 6, Misc 7), -1 for DontCare or any other type. Case is
/// ignored (the Argoverse conversion writes "PEDESTRIAN"), as protocol::KittiClassOf does.
[[nodiscard]] int KittiTypeIndex(std::string_view type);

/// The label_2 type of an index of KittiTypeIndex ("Car", ...); "" outside 0..7.
[[nodiscard]] std::string_view KittiTypeName(int index);

/// The 2D boxes of the label_2 objects of a known type (DontCare and unknown types dropped), in
/// file order, as detections: class_name = the type, class_id = KittiTypeIndex, score = the
/// results file's score when present, else 1.
[[nodiscard]] std::vector<Detection> DetectionsFromKittiLabels(
    const std::vector<io::KittiObject>& objects);

/// The label_2 objects of a known type as detections whose boxes are the image rectangles of
/// their 3D boxes: the 8 corners (rectified camera coordinates) projected with `P2` and
/// clipped to the image (for datasets whose 2D boxes are missing, like the Argoverse
/// conversion). Objects with a corner less than 0.1 m in front of the camera, or whose
/// rectangle leaves the image, are dropped. class_name = the type, score = 1.
[[nodiscard]] std::vector<Detection> DetectionsFromProjectedBoxes(
    const std::vector<io::KittiObject>& objects, const Eigen::Matrix<double, 3, 4>& P2,
    io::ImageSize image_size);

/// Reads a KITTI label_2 file as detections (io::ReadKittiLabels, then the above).
[[nodiscard]] std::vector<Detection> ReadKittiLabelDetections(const std::filesystem::path& path);

/// Reads the JSON format above. Throws std::runtime_error("<path>: ...") for malformed JSON, a
/// missing or mistyped field, a non-finite value, or a box with right < left or bottom < top.
[[nodiscard]] std::vector<Detection> ReadDetectionsJson(const std::filesystem::path& path);

/// Reads the CSV format above. Throws std::runtime_error("<path>:<line>: ...") for a missing
/// column, a wrong field count, a non-number, or a box with right < left or bottom < top.
[[nodiscard]] std::vector<Detection> ReadDetectionsCsv(const std::filesystem::path& path);

/// ReadDetectionsJson and ReadDetectionsCsv on text already in memory; `path` only names the
/// file in error messages.
[[nodiscard]] std::vector<Detection> ParseDetectionsJson(std::string_view text,
                                                         const std::filesystem::path& path);
[[nodiscard]] std::vector<Detection> ParseDetectionsCsv(std::string_view text,
                                                        const std::filesystem::path& path);

/// Reads `.json` or `.csv` by extension (case-insensitive); label_2 `.txt` files go through
/// ReadKittiLabelDetections. Throws std::runtime_error naming the path for any other extension.
[[nodiscard]] std::vector<Detection> ReadDetectionsFile(const std::filesystem::path& path);

}  // namespace lidarclust::fusion
