// `lidarclust fuse`: one 3D cluster per 2D detection of the camera image (issue 5, section 4),
// an object table with distances on stdout, objects.json, a KITTI label file and .pred in --out.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "config_options.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/fusion/camera_model.hpp"
#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/fusion/detector.hpp"
#include "lidarclust/fusion/fusion_outputs.hpp"
#include "lidarclust/io/camera_yaml.hpp"
#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/io/kitti_object.hpp"
#include "lidarclust/pipeline/memory_estimate.hpp"
#include "lidarclust/pipeline/palette.hpp"
#include "lidarclust/viz/camera_overlay.hpp"
#include "lidarclust/viz/png.hpp"
#include "memory_limit.hpp"

namespace lidarclust::cli {
namespace {

struct FuseOptions {
  std::string scan, image, calib;
  std::string detector;    // ONNX model
  std::string detections;  // JSON / CSV / label_2 file
  std::string oracle;      // label_2 file
  std::string layout = "yolox";
  float score = 0.3F;
  float nms = 0.45F;
  std::vector<std::string> classes;
  std::string method = "seeded-kmeans";
  std::string ground = "regionwise";
  float shrink = 0.0F;
  std::string out = "lidarclust-fuse";
  int threads = 0;
  std::uint64_t max_memory = 0;
  bool quiet = false;
};

GroundMethod ParseGround(const std::string& name) {
  if (name == "regionwise") return GroundMethod::kRegionwise;
  if (name == "msac") return GroundMethod::kMsac;
  if (name == "ransac") return GroundMethod::kRansac;
  if (name == "none") return GroundMethod::kNone;
  throw std::invalid_argument("--ground: '" + name +
                              "' is unknown (known: regionwise, msac, ransac, none)");
}

std::vector<fusion::Detection> Detections(const FuseOptions& o, const cv::Mat& image,
                                          double& detector_ms) {
  if (!o.oracle.empty()) return fusion::ReadKittiLabelDetections(o.oracle);
  if (!o.detections.empty()) return fusion::ReadDetectionsFile(o.detections);
  fusion::DetectorParams p;
  p.model_path = o.detector;
  p.layout = fusion::ParseDetectorLayout(o.layout);
  p.score_threshold = o.score;
  p.nms_iou_threshold = o.nms;
  if (!o.classes.empty()) p.keep_classes = o.classes;
  fusion::OnnxDetector detector(p);
  const auto start = std::chrono::steady_clock::now();
  std::vector<fusion::Detection> d = detector.Detect(image);
  detector_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return d;
}

/// The camera of `path`: lidarclust's camera YAML (.yaml / .yml; its image size must be the
/// image's) or a KITTI object calib (image_2: P2, R0_rect, Tr_velo_to_cam).
fusion::CameraModel ReadCamera(const std::string& path, io::ImageSize image_size) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    fusion::CameraModel camera = fusion::CameraFromYaml(io::ReadCameraYaml(path));
    if (camera.image_size.width != image_size.width ||
        camera.image_size.height != image_size.height) {
      throw std::runtime_error(fmt::format("{}: image_size {}x{} is not the image's {}x{}", path,
                                           camera.image_size.width, camera.image_size.height,
                                           image_size.width, image_size.height));
    }
    return camera;
  }
  return fusion::CameraFromKittiObject(io::ReadKittiObjectCalib(path), image_size);
}

/// `<frame>_overlay.png`: the image with every object's points in its colour, its 3D box and its
/// detection box labelled with class and score.
std::filesystem::path WriteOverlay(const std::string& dir, const std::string& frame,
                                   const cv::Mat& image, const fusion::CameraModel& camera,
                                   const PointCloud& cloud, const fusion::FusionResult& result) {
  std::vector<ClusterInfo> clusters;
  std::vector<viz::ImageBox> boxes;
  for (const auto& object : result.objects) {
    const Rgb color = ClusterColor(static_cast<std::int32_t>(object.index));
    if (object.cluster.num_points > 0) clusters.push_back(object.cluster);
    boxes.push_back(
        {object.detection.box, color,
         fmt::format("{} {:.2f}", object.detection.class_name, object.detection.score)});
  }
  viz::OverlayStyle style;
  style.color_by = viz::OverlayColorBy::kCluster;
  auto path = std::filesystem::path(dir) / (frame + "_overlay.png");
  viz::WritePng(path, viz::RenderCameraOverlay(image, camera, cloud, result.labels, clusters, {},
                                               boxes, style));
  return path;
}

void PrintObjects(const std::string& frame, std::size_t points, const fusion::FusionResult& r,
                  double detector_ms) {
  fmt::print("{}: {} points, {} detections\n\n", frame, points, r.objects.size());
  fmt::print("{:>3} {:<12} {:>5} {:>6} {:>10} {:>22} {:>17}\n", "id", "class", "score", "points",
             "distance_m", "centroid_m (x y z)", "size_m (l w h)");
  for (const auto& o : r.objects) {
    const auto& c = o.cluster;
    if (c.num_points == 0) {
      fmt::print("{:>3} {:<12} {:>5.2f} {:>6} {:>10} {:>22} {:>17}\n", o.index,
                 o.detection.class_name, o.detection.score, 0, "-", "-", "-");
      continue;
    }
    fmt::print(
        "{:>3} {:<12} {:>5.2f} {:>6} {:>10.2f} {:>7.2f} {:>7.2f} {:>6.2f} {:>5.2f} {:>5.2f} "
        "{:>5.2f}\n",
        o.index, o.detection.class_name, o.detection.score, c.num_points, c.distance_m,
        c.centroid_m.x(), c.centroid_m.y(), c.centroid_m.z(), c.obb.size_m.x(), c.obb.size_m.y(),
        c.obb.size_m.z());
  }
  fmt::print("\nstages (ms):");
  if (detector_ms > 0.0) fmt::print(" detector {:.1f}", detector_ms);
  for (const auto& s : r.stages) fmt::print(" {} {:.2f}", s.name, s.ms);
  fmt::print("\n");
}

int Fuse(const FuseOptions& o) {
  const int sources = !o.detector.empty() + !o.detections.empty() + !o.oracle.empty();
  if (sources != 1) {
    throw std::invalid_argument("fuse: give exactly one of --detector, --detections, --oracle");
  }
  const parallel::ThreadLimit threads(o.threads);
  if (o.threads > 0) cv::setNumThreads(o.threads);
  CheckMemoryLimit({o.scan}, MaxPipelineBytesPerPoint(), 1, o.max_memory);
  const io::LoadedCloud loaded = io::ReadCloud(o.scan);
  const cv::Mat image = cv::imread(o.image, cv::IMREAD_COLOR);
  if (image.empty()) throw std::runtime_error(o.image + ": cannot read the image");
  const fusion::CameraModel camera = ReadCamera(o.calib, {image.cols, image.rows});
  double detector_ms = 0.0;
  const std::vector<fusion::Detection> detections = Detections(o, image, detector_ms);
  fusion::FusionParams params;
  params.method = fusion::ParseFusionMethod(o.method);
  params.ground = ParseGround(o.ground);
  params.frustum.shrink_x = params.frustum.shrink_y = o.shrink;
  const fusion::FusionResult result = fusion::RunFusion(loaded.cloud, detections, camera, params);
  const std::string frame = std::filesystem::path(o.scan).stem().string();
  auto written = fusion::WriteFusionOutputs(o.out, frame, loaded, result, camera.T_cam_lidar);
  try {
    written.push_back(WriteOverlay(o.out, frame, image, camera, loaded.cloud, result));
  } catch (...) {
    std::error_code ignored;
    for (const auto& path : written) std::filesystem::remove(path, ignored);
    throw;
  }
  if (!o.quiet) {
    PrintObjects(frame, loaded.cloud.size(), result, detector_ms);
    fmt::print("wrote {} files to {}/\n", written.size(), o.out);
  }
  return 0;
}

}  // namespace

Command AddFuseCommand(CLI::App& app) {
  auto o = std::make_shared<FuseOptions>();
  CLI::App* fuse = app.add_subcommand("fuse", "One 3D cluster per 2D detection of a camera image");
  fuse->add_option("scan", o->scan, "Scan file (.bin, .pcd, .ply)")->required();
  fuse->add_option("image", o->image, "Camera image (image_2 .png)")->required();
  fuse->add_option("calib", o->calib,
                   "KITTI object calib .txt (P2, R0_rect, Tr_velo_to_cam) or camera .yaml "
                   "(as `lidarclust calibrate` writes; distortion applied)")
      ->required();
  auto* det = fuse->add_option("--detector", o->detector, "ONNX detector model (YOLOX, YOLOv5)");
  auto* file = fuse->add_option("--detections", o->detections,
                                "Detections file: .json, .csv (see detection_files.hpp) or "
                                "label_2 .txt");
  auto* oracle =
      fuse->add_option("--oracle", o->oracle, "label_2 file: its 2D boxes as detections");
  det->excludes(file)->excludes(oracle);
  file->excludes(oracle);
  fuse->add_option("--layout", o->layout, "Detector output layout: yolox or yolov5")
      ->default_val(o->layout);
  fuse->add_option("--score", o->score, "Detector score threshold")->default_val(o->score);
  fuse->add_option("--nms", o->nms, "Detector NMS IoU threshold")->default_val(o->nms);
  fuse->add_option("--classes", o->classes,
                   "Detector classes to keep (default: person bicycle car motorbike motorcycle "
                   "bus truck)");
  fuse->add_option("--method", o->method,
                   "seeded-kmeans, dbscan, euclidean, kmeans-random or kmeans++")
      ->default_val(o->method);
  fuse->add_option("--ground", o->ground, "Ground model: regionwise, msac, ransac, none")
      ->default_val(o->ground);
  fuse->add_option("--shrink", o->shrink, "Share of each box side removed before the frustum")
      ->default_val(o->shrink);
  fuse->add_option("-o,--out", o->out, "Output folder")->default_val(o->out);
  fuse->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  AddThreadsOption(*fuse, o->threads);
  AddMaxMemoryOption(*fuse, o->max_memory);
  fuse->footer(
      "Examples:\n"
      "  D=../shared/data/kitti_object\n"
      "  lidarclust fuse $D/velodyne/000008.bin $D/image_2/000008.png $D/calib/000008.txt \\\n"
      "      --detector ../shared/data/models/yolox_nano/yolox_nano.onnx --out fused\n"
      "  lidarclust fuse ... --oracle $D/label_2/000008.txt      # label_2 boxes as detections\n"
      "  lidarclust fuse ... --detections boxes.json             # any detector's output\n"
      "  lidarclust fuse scan.pcd frame.png camera.yaml --detections boxes.csv  # own camera\n"
      "Detections files: JSON {\"detections\": [{\"box\": [left, top, right, bottom],\n"
      "  \"class\": \"car\", \"score\": 0.9, \"class_id\": 2}]} (pixels; score and class_id\n"
      "  optional), or CSV with a header naming left,top,right,bottom,class[,score,class_id].\n"
      "Outputs in --out: objects.json, <frame>.txt (KITTI label_2 of the 3D objects),\n"
      "<frame>.pred (int32 per input point: -2 ground, -1 none, i = object i of objects.json),\n"
      "<frame>_overlay.png (the image with each object's points, 3D box and detection box).");
  return {fuse, [o] { return Fuse(*o); }};
}

}  // namespace lidarclust::cli
