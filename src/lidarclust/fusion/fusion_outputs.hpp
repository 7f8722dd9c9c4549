#pragma once
/// The files `lidarclust fuse` writes for one scan: `objects.json` (per detection its class,
/// score, 2D box, 3D boxes, distance and point count), `<frame>.txt` (the 3D objects in the
/// KITTI label_2 format) and `<frame>.pred` (cluster i = the i-th object of objects.json), each
/// written whole or not at all.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "lidarclust/fusion/fusion_pipeline.hpp"
#include "lidarclust/io/loaded_cloud.hpp"

namespace lidarclust::fusion {

/// The KITTI label_2 type for a detector class: COCO car -> Car, truck and bus -> Truck,
/// train -> Tram, person -> Pedestrian, bicycle, motorbike and motorcycle -> Cyclist; a label_2
/// type is kept; anything else becomes Misc.
[[nodiscard]] std::string KittiTypeOfClass(const std::string& class_name);

/// One object as a KITTI label_2 line (devkit readme.txt: type, truncated, occluded, alpha,
/// 2D box, h w l, bottom-centre location in rectified camera coordinates, rotation_y, score)
/// from its oriented box, `T_cam_velo` mapping the sensor frame to rectified camera 0 (KITTI:
/// R0_rect * Tr_velo_to_cam). truncated is 0 and occluded 3 (unknown). Requires points.
[[nodiscard]] std::string KittiLabelLine(const FusedObject& object,
                                         const Eigen::Matrix4d& T_cam_velo);

/// The label_2 file of the objects that have points, in object order.
[[nodiscard]] std::string KittiLabelText(const std::vector<FusedObject>& objects,
                                         const Eigen::Matrix4d& T_cam_velo);

/// objects.json: {"frame", "objects": [{"id", "class", "class_id", "score", "box_2d",
/// "points", "distance_m", "centroid_m", "aabb", "obb"}], "stages_ms"}; metres, radians,
/// pixels. An object without points has null geometry.
[[nodiscard]] nlohmann::ordered_json ObjectsJson(const std::string& frame,
                                                 const FusionResult& result);

/// Writes objects.json, `<frame>.txt` and `<frame>.pred` (labels for every point of the file)
/// into `dir` (created if missing); returns the paths. On a failure the files already written
/// are removed and the error propagates.
std::vector<std::filesystem::path> WriteFusionOutputs(const std::filesystem::path& dir,
                                                      const std::string& frame,
                                                      const io::LoadedCloud& loaded,
                                                      const FusionResult& result,
                                                      const Eigen::Matrix4d& T_cam_velo);

}  // namespace lidarclust::fusion
