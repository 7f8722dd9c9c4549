#include "lidarclust/viz/run_renders.hpp"

#include <opencv2/imgcodecs.hpp>

#include <stdexcept>

#include "lidarclust/viz/camera_overlay.hpp"
#include "lidarclust/viz/png.hpp"
#include "lidarclust/viz/study_renders.hpp"

namespace lidarclust::viz {

std::optional<KittiFrameFiles> FindKittiFrameFiles(const std::filesystem::path& scan) {
  const std::string frame = scan.stem().string();
  const std::filesystem::path root = scan.parent_path().parent_path();
  KittiFrameFiles files{root / "calib" / (frame + ".txt"), root / "image_2" / (frame + ".png"),
                        root / "label_2" / (frame + ".txt")};
  if (!std::filesystem::is_regular_file(files.calib) ||
      !std::filesystem::is_regular_file(files.image)) {
    return std::nullopt;
  }
  if (!std::filesystem::is_regular_file(files.labels)) files.labels.clear();
  return files;
}

std::vector<std::filesystem::path> WriteRunRenders(const std::filesystem::path& dir,
                                                   const std::filesystem::path& scan,
                                                   const PointCloud& cloud,
                                                   const PipelineResult& result) {
  StudyRenderSettings settings;
  settings.frame = scan.stem().string();
  std::vector<std::filesystem::path> written = WriteStudyRenders(dir, cloud, result, settings);
  const auto files = FindKittiFrameFiles(scan);
  if (!files) return written;
  try {
    const io::KittiObjectCalib calib = io::ReadKittiObjectCalib(files->calib);
    const cv::Mat3b image = cv::imread(files->image.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error(files->image.string() + ": not a readable image");
    const fusion::CameraModel camera =
        fusion::CameraFromKittiObject(calib, {image.cols, image.rows});
    std::vector<ImageBox> boxes_2d;
    std::vector<SceneBox> boxes_3d;
    if (!files->labels.empty()) {
      for (const auto& object : io::ReadKittiLabels(files->labels)) {
        if (object.type == "DontCare") continue;
        boxes_2d.push_back({object.box_2d, {255, 230, 0}, object.type});
        boxes_3d.push_back({KittiBoxCornersVelo(object, calib), {80, 255, 80}, ""});
      }
    }
    OverlayStyle depth;
    depth.cluster_boxes = false;
    const auto depth_path = dir / "07_camera_depth.png";
    WritePng(depth_path, RenderCameraOverlay(image, camera, cloud, result.labels, result.clusters,
                                             boxes_3d, boxes_2d, depth));
    written.push_back(depth_path);
    OverlayStyle clusters;
    clusters.color_by = OverlayColorBy::kCluster;
    const auto clusters_path = dir / "08_camera_clusters.png";
    WritePng(clusters_path, RenderCameraOverlay(image, camera, cloud, result.labels,
                                                result.clusters, {}, {}, clusters));
    written.push_back(clusters_path);
  } catch (...) {
    std::error_code ignored;
    for (const auto& path : written) std::filesystem::remove(path, ignored);
    throw;
  }
  return written;
}

}  // namespace lidarclust::viz
