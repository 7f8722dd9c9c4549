// `lidarclust calibrate`: camera intrinsics from chessboard images, and targetless refinement of
// the LiDAR -> camera extrinsic on KITTI-layout frames. Both write lidarclust's camera YAML.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "config_options.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/fusion/extrinsic_refinement.hpp"
#include "lidarclust/fusion/intrinsic_calibration.hpp"
#include "lidarclust/io/camera_yaml.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/io/kitti_object.hpp"

namespace lidarclust::cli {
namespace {

namespace fs = std::filesystem;

struct IntrinsicsOptions {
  std::vector<std::string> images;
  std::string board = "9x6";
  double square_m = 0.025;
  std::string out = "camera.yaml";
  bool estimate_k3 = false;
  bool no_tangential = false;
  int min_views = 3;
};

struct ExtrinsicOptions {
  std::string data;
  std::string frames;
  std::string init;
  std::string out = "camera.yaml";
  int camera = 2;
  int threads = 0;
};

/// "9x6" -> (9, 6).
std::pair<int, int> ParseBoard(const std::string& text) {
  const auto x = text.find_first_of("xX");
  try {
    std::size_t used_cols = 0, used_rows = 0;
    const int cols = std::stoi(text.substr(0, x), &used_cols);
    const int rows = std::stoi(text.substr(x + 1), &used_rows);
    if (x != std::string::npos && used_cols == x && used_rows == text.size() - x - 1) {
      return {cols, rows};
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("--board: expected COLSxROWS inner corners, e.g. 9x6, got '" + text +
                              "'");
}

/// "0-3,8,000010" -> {0, 1, 2, 3, 8, 10}.
std::vector<int> ParseFrames(const std::string& text) {
  std::vector<int> ids;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const std::size_t dash = item.find('-');
    try {
      const int first = std::stoi(item.substr(0, dash));
      const int last = dash == std::string::npos ? first : std::stoi(item.substr(dash + 1));
      if (first < 0 || last < first) throw std::invalid_argument(item);
      for (int id = first; id <= last; ++id) ids.push_back(id);
    } catch (const std::exception&) {
      throw std::invalid_argument("--frames: expected ids or ranges like 0-19,25, got '" + item +
                                  "'");
    }
    at = comma + 1;
  }
  if (ids.empty()) throw std::invalid_argument("--frames: no frame given");
  return ids;
}

int RunIntrinsics(const IntrinsicsOptions& options) {
  fusion::IntrinsicCalibrationParams params;
  std::tie(params.board_cols, params.board_rows) = ParseBoard(options.board);
  params.square_m = options.square_m;
  params.estimate_k3 = options.estimate_k3;
  params.estimate_tangential = !options.no_tangential;
  params.min_views = options.min_views;
  params.Validate();
  std::vector<cv::Mat> images;
  for (const auto& path : options.images) {
    cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw std::runtime_error(path + ": cannot read as an image");
    images.push_back(std::move(image));
  }
  const auto start = std::chrono::steady_clock::now();
  const fusion::IntrinsicCalibration result = fusion::CalibrateIntrinsics(images, params);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t k = 0; k < result.used_images.size(); ++k) {
    fmt::print("  {}  board found, view RMS {:.3f} px\n", options.images[result.used_images[k]],
               result.view_rms_px[k]);
  }
  for (const std::size_t i : result.rejected_images) {
    fmt::print("  {}  no {} board found, skipped\n", options.images[i], options.board);
  }
  const auto& K = result.camera.K;
  const auto& d = result.camera.distortion;
  fmt::print("{} of {} images used, {:.2f} s\n", result.used_images.size(), images.size(), seconds);
  fmt::print("fx {:.3f} fy {:.3f} cx {:.3f} cy {:.3f} px (std {:.3f} {:.3f} {:.3f} {:.3f})\n",
             K(0, 0), K(1, 1), K(0, 2), K(1, 2), result.intrinsics_std_px[0],
             result.intrinsics_std_px[1], result.intrinsics_std_px[2], result.intrinsics_std_px[3]);
  fmt::print("distortion k1 {:.6f} k2 {:.6f} p1 {:.6f} p2 {:.6f} k3 {:.6f}\n", d(0), d(1), d(2),
             d(3), d(4));
  fmt::print("RMS reprojection error {:.4f} px\n", result.rms_px);
  io::CameraYaml yaml = fusion::CameraToYaml(result.camera);
  yaml.T_cam_lidar.reset();  // intrinsics only: no extrinsic is known
  yaml.reprojection_rms_px = result.rms_px;
  io::WriteCameraYaml(options.out, yaml);
  fmt::print("wrote {}\n", options.out);
  return 0;
}

fusion::ExtrinsicFrame LoadFrame(const fs::path& data, int id, int camera,
                                 const std::optional<fusion::CameraModel>& init) {
  const std::string name = fmt::format("{:06d}", id);
  const fs::path image_path = data / fmt::format("image_{}", camera) / (name + ".png");
  fusion::ExtrinsicFrame frame;
  frame.cloud = io::ReadKittiBin(data / "velodyne" / (name + ".bin")).cloud;
  frame.image = cv::imread(image_path.string(), cv::IMREAD_GRAYSCALE);
  if (frame.image.empty()) throw std::runtime_error(image_path.string() + ": cannot read");
  if (init) {
    frame.camera = *init;
  } else {
    frame.camera =
        fusion::CameraFromKittiObject(io::ReadKittiObjectCalib(data / "calib" / (name + ".txt")),
                                      {frame.image.cols, frame.image.rows}, camera);
  }
  return frame;
}

int RunExtrinsic(const ExtrinsicOptions& options) {
  const parallel::ThreadLimit threads(options.threads);
  std::optional<fusion::CameraModel> init;
  if (!options.init.empty()) init = fusion::CameraFromYaml(io::ReadCameraYaml(options.init));
  const std::vector<int> ids = ParseFrames(options.frames);
  std::vector<fusion::ExtrinsicFrame> frames;
  frames.reserve(ids.size());
  for (const int id : ids) frames.push_back(LoadFrame(options.data, id, options.camera, init));
  const auto start = std::chrono::steady_clock::now();
  const fusion::ExtrinsicRefinement result = fusion::RefineExtrinsic(frames);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Eigen::AngleAxisd rotation(Eigen::Matrix3d(result.T_correction.topLeftCorner<3, 3>()));
  const Eigen::Vector3d axis_deg = rotation.axis() * rotation.angle() * 180.0 / M_PI;
  const Eigen::Vector3d t_cm = 100.0 * result.T_correction.topRightCorner<3, 1>();
  fmt::print("{} frames, {} LiDAR edge points, {} score evaluations, {:.2f} s\n", frames.size(),
             result.edge_points, result.evaluations, seconds);
  fmt::print("alignment score before {:.5f}  after {:.5f}\n", result.score_before,
             result.score_after);
  fmt::print(
      "correction (camera frame): rotation {:.3f} deg [{:.3f} {:.3f} {:.3f}], "
      "translation {:.2f} cm [{:.2f} {:.2f} {:.2f}]\n",
      rotation.angle() * 180.0 / M_PI, axis_deg.x(), axis_deg.y(), axis_deg.z(), t_cm.norm(),
      t_cm.x(), t_cm.y(), t_cm.z());
  fusion::CameraModel refined = frames.front().camera;
  refined.T_cam_lidar = result.T_correction * refined.T_cam_lidar;
  io::WriteCameraYaml(options.out, fusion::CameraToYaml(refined));
  fmt::print("wrote {} (the camera of frame {:06d} with the refined T_cam_lidar)\n", options.out,
             ids.front());
  return 0;
}

}  // namespace

Command AddCalibrateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("calibrate", "Camera intrinsics and LiDAR-camera extrinsic");
  cmd->require_subcommand(1);
  cmd->footer(
      "Examples:\n"
      "  lidarclust calibrate intrinsics shots/*.png --board 9x6 --square 0.025 --out cam.yaml\n"
      "  lidarclust calibrate extrinsic --data ../shared/data/kitti_object --frames 0-19 --out "
      "cam.yaml\n"
      "Run `lidarclust calibrate <intrinsics|extrinsic> --help` for their options.");
  auto intrinsics_options = std::make_shared<IntrinsicsOptions>();
  CLI::App* intrinsics = cmd->add_subcommand(
      "intrinsics", "Zhang's calibration from chessboard images (OpenCV); writes camera YAML");
  intrinsics->footer(
      "Examples:\n"
      "  lidarclust calibrate intrinsics shots/*.png --board 9x6 --square 0.025 --out cam.yaml\n"
      "--board counts inner corners (a board of 10 x 7 squares is 9x6).");
  auto& io = *intrinsics_options;
  intrinsics->add_option("images", io.images, "Chessboard images of one camera")
      ->required()
      ->check(CLI::ExistingFile);
  intrinsics->add_option("--board", io.board, "Inner corners COLSxROWS")->default_val(io.board);
  intrinsics->add_option("--square", io.square_m, "Square side, metres")->default_val(io.square_m);
  intrinsics->add_option("-o,--out", io.out, "Camera YAML to write")->default_val(io.out);
  intrinsics->add_flag("--estimate-k3", io.estimate_k3, "Estimate k3 too (else fixed at 0)");
  intrinsics->add_flag("--no-tangential", io.no_tangential, "Fix p1 = p2 = 0");
  intrinsics->add_option("--min-views", io.min_views, "Fewest images with a found board")
      ->default_val(io.min_views);

  auto extrinsic_options = std::make_shared<ExtrinsicOptions>();
  CLI::App* extrinsic = cmd->add_subcommand(
      "extrinsic", "Refine T_cam_lidar by aligning LiDAR depth edges with image edges");
  extrinsic->footer(
      "Examples:\n"
      "  lidarclust calibrate extrinsic --data ../shared/data/kitti_object --frames 0-19 --out "
      "cam.yaml\n"
      "  lidarclust calibrate extrinsic --data DIR --frames 1,2,3 --init guess.yaml --out "
      "cam.yaml\n"
      "DIR has the KITTI object layout: velodyne/NNNNNN.bin, image_2/NNNNNN.png and, without\n"
      "--init, calib/NNNNNN.txt (each frame then starts from its own calibration).");
  auto& eo = *extrinsic_options;
  extrinsic->add_option("--data", eo.data, "KITTI-layout folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  extrinsic->add_option("--frames", eo.frames, "Frame ids: 0-19 or 1,5,8")->required();
  extrinsic->add_option("--init", eo.init, "Initial camera YAML (else the KITTI calib files)")
      ->check(CLI::ExistingFile);
  extrinsic->add_option("--camera", eo.camera, "KITTI camera (image_N)")
      ->default_val(eo.camera)
      ->check(CLI::Range(0, 3));
  extrinsic->add_option("-o,--out", eo.out, "Camera YAML to write")->default_val(eo.out);
  AddThreadsOption(*extrinsic, eo.threads);
  return {cmd, [intrinsics, extrinsic, intrinsics_options, extrinsic_options] {
            if (intrinsics->parsed()) return RunIntrinsics(*intrinsics_options);
            if (extrinsic->parsed()) return RunExtrinsic(*extrinsic_options);
            return 1;
          }};
}

}  // namespace lidarclust::cli
