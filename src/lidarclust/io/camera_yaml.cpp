#include "lidarclust/io/camera_yaml.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/LU>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/rotation.hpp"

namespace lidarclust::io {
namespace {

/// Reads one YAML document with line numbers for every error of this file.
class Reader {
 public:
  explicit Reader(std::filesystem::path path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const YAML::Node& node, std::string_view what) const {
    throw std::runtime_error(fmt::format("{}:{}: {}", path_.string(), node.Mark().line + 1, what));
  }

  [[nodiscard]] double Number(const YAML::Node& node, std::string_view key) const {
    if (!node.IsScalar()) Fail(node, fmt::format("{}: expected a number", key));
    const std::string& text = node.Scalar();
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (begin != end && *begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr != end) {
      Fail(node, fmt::format("{}: '{}' is not a number", key, text));
    }
    if (!std::isfinite(value)) Fail(node, fmt::format("{}: '{}' is not finite", key, text));
    return value;
  }

  /// A flat sequence of numbers of one of the allowed lengths.
  [[nodiscard]] std::vector<double> Numbers(const YAML::Node& node, std::string_view key,
                                            std::initializer_list<std::size_t> sizes) const {
    if (!node.IsSequence()) Fail(node, fmt::format("{}: expected a list of numbers", key));
    if (std::find(sizes.begin(), sizes.end(), node.size()) == sizes.end()) {
      Fail(node, fmt::format("{}: {} numbers, expected {}", key, node.size(), *sizes.begin()));
    }
    std::vector<double> values;
    for (const auto& item : node) values.push_back(Number(item, key));
    return values;
  }

  /// A matrix written as R rows of C numbers: [[a, b], [c, d]].
  template <int R, int C>
  [[nodiscard]] Eigen::Matrix<double, R, C> Matrix(const YAML::Node& node,
                                                   std::string_view key) const {
    if (!node.IsSequence() || node.size() != R) {
      Fail(node, fmt::format("{}: expected {} rows of {} numbers", key, R, C));
    }
    Eigen::Matrix<double, R, C> m;
    for (int r = 0; r < R; ++r) {
      const std::vector<double> row =
          Numbers(node[static_cast<std::size_t>(r)], key, {static_cast<std::size_t>(C)});
      for (int c = 0; c < C; ++c) m(r, c) = row[static_cast<std::size_t>(c)];
    }
    return m;
  }

  [[nodiscard]] const std::filesystem::path& Path() const { return path_; }

 private:
  std::filesystem::path path_;
};

void CheckCameraMatrix(const Reader& reader, const YAML::Node& node, const Eigen::Matrix3d& K) {
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    reader.Fail(node, "camera_matrix: must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]]");
  }
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) {
    reader.Fail(node, "camera_matrix: fx and fy must be positive");
  }
}

void CheckRigidTransform(const Reader& reader, const YAML::Node& node, const Eigen::Matrix4d& T) {
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    reader.Fail(node, "T_cam_lidar: the last row must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if (!IsRotation(R)) {
    reader.Fail(node, "T_cam_lidar: the top-left 3x3 block is not a rotation");
  }
}

std::string Row(const auto& row) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < row.size(); ++i) {
    text += fmt::format("{}{}", i == 0 ? "" : ", ", row(i));
  }
  return text + "]";
}

template <typename M>
std::string Rows(const M& m) {
  std::string text = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    text += (r == 0 ? "" : ", ") + Row(m.row(r));
  }
  return text + "]";
}

}  // namespace

CameraYaml ReadCameraYaml(const std::filesystem::path& path) {
  return ParseCameraYaml(ReadWholeFile(path), path);
}

CameraYaml ParseCameraYaml(std::string_view text, const std::filesystem::path& path) {
  const Reader reader(path);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(
        fmt::format("{}:{}: not valid YAML: {}", path.string(), e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) {
    throw std::runtime_error(path.string() + ": a camera file must be a mapping of keys");
  }
  CameraYaml camera;
  bool has_size = false;
  bool has_matrix = false;
  YAML::Node projection_node;
  std::set<std::string> seen;
  for (const auto& entry : root) {
    // A list or mapping as a key ("[1, 2]: 3") has no name (as<std::string> would throw a
    // yaml-cpp error that names neither the file nor the problem).
    if (!entry.first.IsScalar())
      reader.Fail(entry.first, "a key must be a name, not a list or map");
    const std::string key = entry.first.as<std::string>();
    if (!seen.insert(key).second) reader.Fail(entry.first, fmt::format("{} given twice", key));
    const YAML::Node& value = entry.second;
    if (key == "image_size") {
      const std::vector<double> v = reader.Numbers(value, key, {2});
      for (const double s : v) {
        if (s < 1.0 || s > 1e6 || s != std::floor(s)) {
          reader.Fail(value, "image_size: expected [width, height] as positive integers");
        }
      }
      camera.image_size = {static_cast<int>(v[0]), static_cast<int>(v[1])};
      has_size = true;
    } else if (key == "camera_matrix") {
      camera.camera_matrix = reader.Matrix<3, 3>(value, key);
      CheckCameraMatrix(reader, value, camera.camera_matrix);
      has_matrix = true;
    } else if (key == "distortion") {
      const std::vector<double> v = reader.Numbers(value, key, {5, 4});
      for (std::size_t i = 0; i < v.size(); ++i) camera.distortion(static_cast<int>(i)) = v[i];
    } else if (key == "T_cam_lidar") {
      camera.T_cam_lidar = reader.Matrix<4, 4>(value, key);
      CheckRigidTransform(reader, value, *camera.T_cam_lidar);
    } else if (key == "projection_matrix") {
      camera.projection_matrix = reader.Matrix<3, 4>(value, key);
      projection_node = value;
    } else if (key == "reprojection_rms_px") {
      camera.reprojection_rms_px = reader.Number(value, key);
      if (*camera.reprojection_rms_px < 0.0) reader.Fail(value, "reprojection_rms_px: negative");
    } else {
      reader.Fail(entry.first, fmt::format("unknown key '{}' (known: image_size, camera_matrix, "
                                           "distortion, T_cam_lidar, projection_matrix, "
                                           "reprojection_rms_px)",
                                           key));
    }
  }
  if (!has_size || !has_matrix) {
    throw std::runtime_error(fmt::format("{}: missing key '{}'", path.string(),
                                         has_size ? "camera_matrix" : "image_size"));
  }
  if (camera.projection_matrix) {
    // A rectified projection replaces K and distortion: the file must not contradict it.
    if (camera.projection_matrix->leftCols<3>() != camera.camera_matrix) {
      reader.Fail(projection_node,
                  "projection_matrix: its left 3x3 block differs from "
                  "camera_matrix");
    }
    if ((camera.distortion.array() != 0.0).any()) {
      reader.Fail(projection_node,
                  "projection_matrix (a rectified image) given with non-zero "
                  "distortion");
    }
  }
  return camera;
}

std::string CameraYamlText(const CameraYaml& camera) {
  std::string text = "# lidarclust camera model\n";
  text += fmt::format("image_size: [{}, {}]  # width, height, pixels\n", camera.image_size.width,
                      camera.image_size.height);
  text += "camera_matrix: " + Rows(camera.camera_matrix) + "\n";
  text += "distortion: " + Row(camera.distortion) + "  # k1 k2 p1 p2 k3\n";
  if (camera.T_cam_lidar) text += "T_cam_lidar: " + Rows(*camera.T_cam_lidar) + "\n";
  if (camera.projection_matrix) {
    text += "projection_matrix: " + Rows(*camera.projection_matrix) + "\n";
  }
  if (camera.reprojection_rms_px) {
    text += fmt::format("reprojection_rms_px: {}\n", *camera.reprojection_rms_px);
  }
  return text;
}

void WriteCameraYaml(const std::filesystem::path& path, const CameraYaml& camera) {
  WriteTextAtomically(path, CameraYamlText(camera));
}

}  // namespace lidarclust::io
