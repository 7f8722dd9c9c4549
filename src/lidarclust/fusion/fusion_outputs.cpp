#include "lidarclust/fusion/fusion_outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/pred.hpp"
#include "lidarclust/pipeline/run_outputs.hpp"

namespace lidarclust::fusion {
namespace {

nlohmann::ordered_json Vec(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

/// An angle wrapped into [-pi, pi).
double Wrap(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  return (a < 0.0 ? a + 2.0 * std::numbers::pi : a) - std::numbers::pi;
}

}  // namespace

std::string KittiTypeOfClass(const std::string& class_name) {
  if (const int id = KittiTypeIndex(class_name); id >= 0) return std::string(KittiTypeName(id));
  static const std::vector<std::pair<std::string, std::string>> kCoco = {
      {"car", "Car"},           {"truck", "Truck"},       {"bus", "Truck"},
      {"train", "Tram"},        {"person", "Pedestrian"}, {"bicycle", "Cyclist"},
      {"motorbike", "Cyclist"}, {"motorcycle", "Cyclist"}};
  for (const auto& [coco, kitti] : kCoco) {
    if (coco == class_name) return kitti;
  }
  return "Misc";
}

std::string KittiLabelLine(const FusedObject& object, const Eigen::Matrix4d& T_cam_velo) {
  const OrientedBox& b = object.cluster.obb;
  const Eigen::Matrix3d R = T_cam_velo.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T_cam_velo.topRightCorner<3, 1>();
  // label_2 location is the bottom centre of the box; the sensor's z is up.
  const Eigen::Vector3d bottom(b.center_m.x(), b.center_m.y(), b.center_m.z() - 0.5 * b.size_m.z());
  const Eigen::Vector3d loc = R * bottom + t;
  // rotation_y turns the camera x axis to the box's length direction about camera y:
  // R_y(ry) (1, 0, 0) = (cos ry, 0, -sin ry).
  const double yaw = b.yaw_rad;
  const Eigen::Vector3d dir = R * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  const double ry = Wrap(std::atan2(-dir.z(), dir.x()));
  const double alpha = Wrap(ry - std::atan2(loc.x(), loc.z()));  // devkit: ry - ray angle
  const Eigen::Vector4f& box = object.detection.box;
  return fmt::format(
      "{} 0.00 3 {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} {:.2f} "
      "{:.2f} {:.4f}\n",
      KittiTypeOfClass(object.detection.class_name), alpha, box[0], box[1], box[2], box[3],
      b.size_m.z(), b.size_m.y(), b.size_m.x(), loc.x(), loc.y(), loc.z(), ry,
      object.detection.score);
}

std::string KittiLabelText(const std::vector<FusedObject>& objects,
                           const Eigen::Matrix4d& T_cam_velo) {
  std::string text;
  for (const FusedObject& o : objects) {
    if (o.cluster.num_points > 0) text += KittiLabelLine(o, T_cam_velo);
  }
  return text;
}

nlohmann::ordered_json ObjectsJson(const std::string& frame, const FusionResult& result) {
  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  for (const FusedObject& o : result.objects) {
    const ClusterInfo& c = o.cluster;
    const Eigen::Vector4f& box = o.detection.box;
    nlohmann::ordered_json j = {{"id", o.index},
                                {"class", o.detection.class_name},
                                {"class_id", o.detection.class_id},
                                {"score", o.detection.score},
                                {"box_2d", {box[0], box[1], box[2], box[3]}},
                                {"points", c.num_points}};
    const bool has = c.num_points > 0;
    j["distance_m"] = has ? nlohmann::ordered_json(c.distance_m) : nullptr;
    j["centroid_m"] = has ? Vec(c.centroid_m) : nullptr;
    j["aabb"] =
        has ? nlohmann::ordered_json{{"min_m", Vec(c.aabb.min_m)}, {"max_m", Vec(c.aabb.max_m)}}
            : nullptr;
    j["obb"] = has ? nlohmann::ordered_json{{"center_m", Vec(c.obb.center_m)},
                                            {"size_m", Vec(c.obb.size_m)},
                                            {"yaw_rad", c.obb.yaw_rad}}
                   : nullptr;
    objects.push_back(std::move(j));
  }
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const StageTiming& s : result.stages) stages[s.name] = s.ms;
  return {{"frame", frame}, {"objects", objects}, {"stages_ms", stages}};
}

std::vector<std::filesystem::path> WriteFusionOutputs(const std::filesystem::path& dir,
                                                      const std::string& frame,
                                                      const io::LoadedCloud& loaded,
                                                      const FusionResult& result,
                                                      const Eigen::Matrix4d& T_cam_velo) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  try {
    const auto json = dir / "objects.json";
    io::WriteTextAtomically(json, ObjectsJson(frame, result).dump(2) + "\n");
    written.push_back(json);
    const auto label = dir / (frame + ".txt");
    io::WriteTextAtomically(label, KittiLabelText(result.objects, T_cam_velo));
    written.push_back(label);
    const auto pred = dir / (frame + ".pred");
    io::WritePred(pred, LabelsForFile(loaded, result.labels));
    written.push_back(pred);
  } catch (...) {
    std::error_code ignored;
    for (const auto& path : written) std::filesystem::remove(path, ignored);
    throw;
  }
  return written;
}

}  // namespace lidarclust::fusion
