#include "lidarclust/fusion/extrinsic_refinement.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/fusion/projection.hpp"

namespace lidarclust::fusion {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

/// Bilinear sample of a CV_32F image at (u, v), pixel centres at integers, clamped at borders.
float Bilinear(const cv::Mat& image, double u, double v) {
  const double x = std::clamp(u, 0.0, static_cast<double>(image.cols - 1));
  const double y = std::clamp(v, 0.0, static_cast<double>(image.rows - 1));
  const int x0 = std::min(static_cast<int>(x), image.cols - 2 < 0 ? 0 : image.cols - 2);
  const int y0 = std::min(static_cast<int>(y), image.rows - 2 < 0 ? 0 : image.rows - 2);
  const int x1 = std::min(x0 + 1, image.cols - 1);
  const int y1 = std::min(y0 + 1, image.rows - 1);
  const auto a = static_cast<float>(x - x0);
  const auto b = static_cast<float>(y - y0);
  const float* r0 = image.ptr<float>(y0);
  const float* r1 = image.ptr<float>(y1);
  return (1.0F - b) * ((1.0F - a) * r0[x0] + a * r0[x1]) + b * ((1.0F - a) * r1[x0] + a * r1[x1]);
}

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// s(d) = exp(-d / sigma) minus its mean over a (2 half + 1)^2 window (half = 0: no mean).
cv::Mat ScoreMap(const cv::Mat& distance_px, double sigma_px, int half_window_px) {
  cv::Mat score;
  cv::exp(distance_px * (-1.0 / sigma_px), score);
  if (half_window_px > 0) {
    cv::Mat mean;
    const int side = 2 * half_window_px + 1;
    cv::boxFilter(score, mean, CV_32F, cv::Size(side, side), cv::Point(-1, -1), true,
                  cv::BORDER_REFLECT);
    score -= mean;
  }
  return score;
}

Eigen::Matrix4d TransformOf(const Vector6d& xi) {
  return RigidTransform(xi.head<3>(), xi.tail<3>());
}

/// The search over corrections xi = (rotation vector, radians; translation, metres).
struct Search {
  const ExtrinsicAlignment& alignment;
  const ExtrinsicRefinementParams& params;
  int evaluations = 0;

  double Evaluate(const Vector6d& xi, std::size_t level) {
    ++evaluations;
    return alignment.Score(TransformOf(xi), level);
  }

  [[nodiscard]] bool InBounds(const Vector6d& xi) const {
    return xi.head<3>().norm() <= params.max_rotation_deg * kRadPerDeg &&
           xi.tail<3>().norm() <= params.max_translation_m;
  }

  /// Every rotation vector of the grid at the first level, translation held at zero (rotation
  /// errors move every point, the score has local maxima a degree or so apart); the identity,
  /// then the first best in grid order, wins ties.
  Vector6d RotationGrid() {
    Vector6d best_xi = Vector6d::Zero();
    if (params.rotation_grid_deg <= 0.0) return best_xi;
    const int n = static_cast<int>(
        std::floor(params.rotation_grid_deg / params.rotation_grid_step_deg + 1e-9));
    const double step = params.rotation_grid_step_deg * kRadPerDeg;
    double best = Evaluate(best_xi, 0);
    for (int i = -n; i <= n; ++i) {
      for (int j = -n; j <= n; ++j) {
        for (int k = -n; k <= n; ++k) {
          Vector6d candidate = Vector6d::Zero();
          candidate.head<3>() = Eigen::Vector3d(i, j, k) * step;
          if (!InBounds(candidate)) continue;
          const double score = Evaluate(candidate, 0);
          if (score > best) {
            best = score;
            best_xi = candidate;
          }
        }
      }
    }
    return best_xi;
  }

  /// Compass search at one level (Kolda, Lewis & Torczon, SIAM Review 2003): try +- one step
  /// on each of the six axes, move to the best improvement, halve the steps when none improves.
  Vector6d Compass(Vector6d xi, std::size_t level) {
    const double scale = params.sigma_levels_px[level] / params.sigma_levels_px.front();
    double step_r = params.rotation_step_deg * kRadPerDeg * scale;
    double step_t = params.translation_step_m * scale;
    double best = Evaluate(xi, level);
    while (step_r >= params.min_rotation_step_deg * kRadPerDeg &&
           evaluations < params.max_evaluations) {
      Vector6d best_xi = xi;
      for (int axis = 0; axis < 6; ++axis) {
        for (const double sign : {-1.0, 1.0}) {
          Vector6d candidate = xi;
          candidate(axis) += sign * (axis < 3 ? step_r : step_t);
          if (!InBounds(candidate)) continue;
          const double score = Evaluate(candidate, level);
          if (score > best) {
            best = score;
            best_xi = candidate;
          }
        }
      }
      if (best_xi == xi) {
        step_r *= 0.5;
        step_t *= 0.5;
      } else {
        xi = best_xi;
      }
    }
    return xi;
  }
};

}  // namespace

Eigen::Matrix4d RigidTransform(const Eigen::Vector3d& rotation_vector_rad,
                               const Eigen::Vector3d& translation_m) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const double angle = rotation_vector_rad.norm();
  if (angle > 0.0) {
    T.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(angle, rotation_vector_rad / angle).toRotationMatrix();
  }
  T.topRightCorner<3, 1>() = translation_m;
  return T;
}

void ExtrinsicRefinementParams::Validate() const {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("ExtrinsicRefinementParams." + what);
  };
  lidar_edges.Validate();
  image_edges.Validate();
  if (sigma_levels_px.empty()) fail("sigma_levels_px: give at least one level");
  for (const double s : sigma_levels_px) {
    if (!std::isfinite(s) || !(s > 0.0)) {
      fail(fmt::format("sigma_levels_px: {} must be finite and > 0", s));
    }
  }
  const auto positive = [&](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0.0))
      fail(fmt::format("{}: {} must be finite and > 0", name, v));
  };
  positive(rotation_step_deg, "rotation_step_deg");
  positive(rotation_grid_step_deg, "rotation_grid_step_deg");
  if (!std::isfinite(rotation_grid_deg) || rotation_grid_deg < 0.0) {
    fail(fmt::format("rotation_grid_deg: {} must be finite and >= 0", rotation_grid_deg));
  }
  positive(translation_step_m, "translation_step_m");
  positive(min_rotation_step_deg, "min_rotation_step_deg");
  positive(max_rotation_deg, "max_rotation_deg");
  positive(max_translation_m, "max_translation_m");
  if (!std::isfinite(local_mean_sigmas) || local_mean_sigmas < 0.0) {
    fail(fmt::format("local_mean_sigmas: {} must be finite and >= 0", local_mean_sigmas));
  }
  if (max_evaluations < 1) fail(fmt::format("max_evaluations: {} must be >= 1", max_evaluations));
}

ExtrinsicAlignment::ExtrinsicAlignment(std::span<const ExtrinsicFrame> frames,
                                       const ExtrinsicRefinementParams& params) {
  params.Validate();
  if (frames.empty()) throw std::invalid_argument("ExtrinsicAlignment: no frame given");
  frames_.resize(frames.size());
  levels_ = params.sigma_levels_px.size();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const ExtrinsicFrame& in = frames[f];
    in.camera.Validate();
    if (in.image.cols != in.camera.image_size.width ||
        in.image.rows != in.camera.image_size.height) {
      throw std::invalid_argument(fmt::format(
          "ExtrinsicAlignment: frame {} has a {} x {} image, its camera is {} x {}", f,
          in.image.cols, in.image.rows, in.camera.image_size.width, in.camera.image_size.height));
    }
    Frame& out = frames_[f];
    out.projector.emplace(in.camera, projection_);
    if (!in.camera.HasDistortion()) {
      Eigen::Matrix<double, 3, 4> pinhole = Eigen::Matrix<double, 3, 4>::Zero();
      pinhole.leftCols<3>() = in.camera.K;
      out.pinhole = in.camera.P ? *in.camera.P : pinhole;
    }
    out.width = in.camera.image_size.width;
    out.height = in.camera.image_size.height;
    const ImageEdgeDistances distances = FindImageEdgeDistances(in.image, params.image_edges);
    for (const double sigma : params.sigma_levels_px) {
      const int half = static_cast<int>(std::ceil(params.local_mean_sigmas * sigma));
      out.score_maps.push_back({ScoreMap(distances.to_vertical_px, sigma, half),
                                ScoreMap(distances.to_horizontal_px, sigma, half)});
    }
    const LidarEdges edges = FindLidarEdges(in.cloud, params.lidar_edges);
    const IntrinsicProjector& projector = *out.projector;
    const Eigen::Matrix3d R = in.camera.T_cam_lidar.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = in.camera.T_cam_lidar.topRightCorner<3, 1>();
    for (std::size_t k = 0; k < edges.indices.size(); ++k) {
      const Eigen::Vector3d c = R * edges.outline_m[k].cast<double>() + t;
      const auto projected = projector.Project(c);
      if (!projected || !projector.InImage(projected->pixel)) continue;
      out.points_cam.push_back(c.cast<float>());
      out.weight.push_back(edges.weight[k]);
      out.kind.push_back(edges.kind[k]);
      total_weight_ += edges.weight[k];
    }
  }
}

std::size_t ExtrinsicAlignment::EdgePoints() const {
  std::size_t n = 0;
  for (const Frame& frame : frames_) n += frame.points_cam.size();
  return n;
}

double ExtrinsicAlignment::Score(const Eigen::Matrix4d& T_correction, std::size_t level) const {
  if (level >= levels_) {
    throw std::out_of_range(
        fmt::format("ExtrinsicAlignment::Score: level {} of {}", level, levels_));
  }
  if (total_weight_ <= 0.0) return 0.0;
  const Eigen::Matrix3d R = T_correction.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T_correction.topRightCorner<3, 1>();
  std::vector<double> partial(frames_.size(), 0.0);
  // One task per frame, summed in frame order afterwards: the same result for any thread count.
  parallel::ParallelForEach(0, frames_.size(), [&](std::size_t f) {
    const Frame& frame = frames_[f];
    const IntrinsicProjector& projector = *frame.projector;
    double sum = 0.0;
    if (frame.pinhole) {
      // Without distortion the correction and the projection fold into one 3x4 matrix.
      const Eigen::Matrix3d P3 = frame.pinhole->leftCols<3>();
      const Eigen::Matrix3f M = (P3 * R).cast<float>();
      const Eigen::Vector3f m = (P3 * t + frame.pinhole->col(3)).cast<float>();
      const auto min_depth = static_cast<float>(projection_.min_depth_m);
      const auto max_u = static_cast<float>(frame.width) - 0.5F;
      const auto max_v = static_cast<float>(frame.height) - 0.5F;
      for (std::size_t k = 0; k < frame.points_cam.size(); ++k) {
        const Eigen::Vector3f h = M * frame.points_cam[k] + m;
        if (!(h.z() >= min_depth)) continue;
        const float u = h.x() / h.z();
        const float v = h.y() / h.z();
        if (!(u >= -0.5F && u < max_u && v >= -0.5F && v < max_v)) continue;
        const cv::Mat& map = frame.score_maps[level][static_cast<std::size_t>(frame.kind[k])];
        sum += frame.weight[k] * Bilinear(map, u, v);
      }
      partial[f] = sum;
      return;
    }
    for (std::size_t k = 0; k < frame.points_cam.size(); ++k) {
      const Eigen::Vector3d c = R * frame.points_cam[k].cast<double>() + t;
      const auto projected = projector.Project(c);
      if (!projected || !projector.InImage(projected->pixel)) continue;
      const cv::Mat& map = frame.score_maps[level][static_cast<std::size_t>(frame.kind[k])];
      sum += frame.weight[k] * Bilinear(map, projected->pixel.x(), projected->pixel.y());
    }
    partial[f] = sum;
  });
  double total = 0.0;
  for (const double p : partial) total += p;
  return total / total_weight_;
}

ExtrinsicRefinement RefineExtrinsic(std::span<const ExtrinsicFrame> frames,
                                    const ExtrinsicRefinementParams& params) {
  const ExtrinsicAlignment alignment(frames, params);
  ExtrinsicRefinement result;
  result.edge_points = alignment.EdgePoints();
  if (result.edge_points == 0) {
    throw std::runtime_error("RefineExtrinsic: no LiDAR edge point projects into any image");
  }
  const std::size_t finest = alignment.Levels() - 1;
  Search search{alignment, params};
  result.score_before = search.Evaluate(Vector6d::Zero(), finest);
  Vector6d xi = search.RotationGrid();
  for (std::size_t level = 0; level < alignment.Levels(); ++level) xi = search.Compass(xi, level);
  result.T_correction = TransformOf(xi);
  result.score_after = search.Evaluate(xi, finest);
  result.evaluations = search.evaluations;
  return result;
}

}  // namespace lidarclust::fusion
