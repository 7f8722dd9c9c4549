#include "lidarclust/fusion/extrinsic_refinement_features.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <tuple>

#include <opencv2/imgproc.hpp>

namespace lidarclust::fusion {
namespace {

/// Index of pixel (row, col), both >= 0, of a row-major image `cols` pixels wide (in size_t, so
/// the product cannot overflow int).
[[nodiscard]] std::size_t PixelIndex(int row, int col, int cols) {
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
         static_cast<std::size_t>(col);
}

/// Walks a range image along rows (kAlongRing, columns wrap) or columns (kAcrossRings).
class RangeWalker {
 public:
  RangeWalker(const RangeImage& image, const LidarEdgeParams& params)
      : image_(image), params_(params) {}

  /// The first occupied pixel at most max_gap_pixels + 1 steps from (row, col) in direction
  /// `step` along `kind`, as (row, col); row -1 when there is none.
  [[nodiscard]] std::pair<int, int> Neighbour(int row, int col, int step, EdgeKind kind) const {
    for (int k = 1; k <= params_.max_gap_pixels + 1; ++k) {
      int r = row;
      int c = col;
      if (kind == EdgeKind::kAlongRing) {
        c = Wrap(col + step * k);
      } else {
        r = row + step * k;
        if (r < 0 || r >= image_.rows) return {-1, 0};
      }
      if (image_.Occupied(r * image_.cols + c)) return {r, c};
    }
    return {-1, 0};
  }

  /// True when the surface continues for smooth_neighbours pixels from (row, col) along `step`.
  [[nodiscard]] bool Smooth(int row, int col, int step, EdgeKind kind) const {
    float previous = Range(row, col);
    for (int k = 0; k < params_.smooth_neighbours; ++k) {
      std::tie(row, col) = Neighbour(row, col, step, kind);
      if (row < 0) return false;
      const float range = Range(row, col);
      if (std::abs(range - previous) > params_.smooth_tolerance * previous) return false;
      previous = range;
    }
    return true;
  }

  [[nodiscard]] float Range(int row, int col) const {
    return image_.pixel_range_m[PixelIndex(row, col, image_.cols)];
  }
  [[nodiscard]] int Wrap(int col) const {
    return ((col % image_.cols) + image_.cols) % image_.cols;
  }

 private:
  const RangeImage& image_;
  const LidarEdgeParams& params_;
};

/// Per pixel of the range image, for one kind: the side of the jump (+1 / -1, 0 for no edge)
/// and its size.
struct EdgeMap {
  std::vector<std::int8_t> side;
  std::vector<float> jump_m;
  std::vector<std::int32_t> far_pixel;  // the farther neighbour across the jump
};

EdgeMap FindJumps(const RangeImage& image, const RangeWalker& walk, const LidarEdgeParams& params,
                  EdgeKind kind) {
  const auto pixels = static_cast<std::size_t>(image.PixelCount());
  EdgeMap map{std::vector<std::int8_t>(pixels, 0), std::vector<float>(pixels, 0.0F),
              std::vector<std::int32_t>(pixels, -1)};
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const auto pixel = PixelIndex(row, col, image.cols);
      if (!image.Occupied(static_cast<int>(pixel))) continue;
      const float range = walk.Range(row, col);
      if (range > params.max_range_m) continue;
      for (const int step : {-1, 1}) {
        const auto [r, c] = walk.Neighbour(row, col, step, kind);
        if (r < 0) continue;
        const float jump = walk.Range(r, c) - range;
        if (jump >= params.min_jump_m && jump > map.jump_m[pixel] &&
            walk.Smooth(row, col, -step, kind)) {
          map.jump_m[pixel] = jump;
          map.side[pixel] = static_cast<std::int8_t>(step);
          map.far_pixel[pixel] = r * image.cols + c;
        }
      }
    }
  }
  return map;
}

/// True when another edge of the same side lies within support_pixels along the outline.
bool Supported(const RangeImage& image, const RangeWalker& walk, const EdgeMap& map,
               const LidarEdgeParams& params, EdgeKind kind, int row, int col) {
  if (params.support_pixels == 0) return true;
  const std::int8_t side = map.side[PixelIndex(row, col, image.cols)];
  const auto same = [&](int r, int c) {
    return map.side[PixelIndex(r, walk.Wrap(c), image.cols)] == side;
  };
  for (int d = -params.support_pixels; d <= params.support_pixels; ++d) {
    if (kind == EdgeKind::kAlongRing) {
      // A vertical outline continues in the adjacent rings, a column or two aside.
      if (row > 0 && same(row - 1, col + d)) return true;
      if (row + 1 < image.rows && same(row + 1, col + d)) return true;
    } else if (d != 0 && same(row, col + d)) {
      return true;  // a horizontal outline continues along the ring
    }
  }
  return false;
}

}  // namespace

void LidarEdgeParams::Validate() const {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("LidarEdgeParams." + what);
  };
  range_image.Validate();
  if (!std::isfinite(min_jump_m) || !(min_jump_m > 0.0F)) {
    fail(fmt::format("min_jump_m: {} must be finite and > 0", min_jump_m));
  }
  if (!std::isfinite(max_jump_m) || max_jump_m < min_jump_m) {
    fail(fmt::format("max_jump_m: {} must be finite and >= min_jump_m", max_jump_m));
  }
  if (max_gap_pixels < 0) fail(fmt::format("max_gap_pixels: {} must be >= 0", max_gap_pixels));
  if (!(max_range_m > 0.0F)) fail(fmt::format("max_range_m: {} must be > 0", max_range_m));
  if (smooth_neighbours < 0) {
    fail(fmt::format("smooth_neighbours: {} must be >= 0", smooth_neighbours));
  }
  if (!std::isfinite(smooth_tolerance) || !(smooth_tolerance > 0.0F)) {
    fail(fmt::format("smooth_tolerance: {} must be finite and > 0", smooth_tolerance));
  }
  if (support_pixels < 0) fail(fmt::format("support_pixels: {} must be >= 0", support_pixels));
}

LidarEdges FindLidarEdges(const PointCloud& cloud, const LidarEdgeParams& params) {
  params.Validate();
  const RangeImage image = BuildRangeImage(cloud, AllIndices(cloud.size()), params.range_image);
  const RangeWalker walk(image, params);
  std::vector<std::tuple<std::uint32_t, EdgeKind, float, Point3f>> edges;
  for (const EdgeKind kind : {EdgeKind::kAlongRing, EdgeKind::kAcrossRings}) {
    if (kind == EdgeKind::kAcrossRings && !params.across_rings) continue;
    const EdgeMap map = FindJumps(image, walk, params, kind);
    for (int row = 0; row < image.rows; ++row) {
      for (int col = 0; col < image.cols; ++col) {
        const auto pixel = PixelIndex(row, col, image.cols);
        if (map.side[pixel] == 0 || !Supported(image, walk, map, params, kind, row, col)) continue;
        const std::uint32_t near = image.pixel_point[pixel];
        const std::uint32_t far = image.pixel_point[static_cast<std::size_t>(map.far_pixel[pixel])];
        const Point3f near_dir = cloud.points[near] - image.sensor_origin_m;
        const Point3f far_dir = cloud.points[far] - image.sensor_origin_m;
        const Point3f halfway = near_dir.normalized() + far_dir.normalized();
        const Point3f outline = image.sensor_origin_m + halfway.normalized() * near_dir.norm();
        edges.emplace_back(near, kind, std::sqrt(std::min(map.jump_m[pixel], params.max_jump_m)),
                           outline);
      }
    }
  }
  std::sort(edges.begin(), edges.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a)) < std::tie(std::get<0>(b), std::get<1>(b));
  });
  LidarEdges out;
  for (const auto& [index, kind, weight, outline] : edges) {
    out.indices.push_back(index);
    out.kind.push_back(kind);
    out.weight.push_back(weight);
    out.outline_m.push_back(outline);
  }
  return out;
}

void ImageEdgeParams::Validate() const {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("ImageEdgeParams." + what);
  };
  if (!std::isfinite(blur_sigma_px) || blur_sigma_px < 0.0) {
    fail(fmt::format("blur_sigma_px: {} must be finite and >= 0", blur_sigma_px));
  }
  if (!std::isfinite(canny_low) || canny_low < 0.0) {
    fail(fmt::format("canny_low: {} must be finite and >= 0", canny_low));
  }
  if (!std::isfinite(canny_high) || canny_high < canny_low) {
    fail(fmt::format("canny_high: {} must be finite and >= canny_low", canny_high));
  }
  if (!std::isfinite(orientation_ratio) || orientation_ratio < 0.0 || orientation_ratio > 1.0) {
    fail(fmt::format("orientation_ratio: {} must be in [0, 1]", orientation_ratio));
  }
}

ImageEdgeDistances FindImageEdgeDistances(const cv::Mat& image, const ImageEdgeParams& params) {
  params.Validate();
  if (image.empty() || image.depth() != CV_8U) {
    throw std::invalid_argument("FindImageEdgeDistances: the image must be non-empty, 8-bit");
  }
  cv::Mat grey;
  if (image.channels() == 1) {
    grey = image.clone();
  } else {
    cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  if (params.blur_sigma_px > 0.0) {
    cv::GaussianBlur(grey, grey, cv::Size(0, 0), params.blur_sigma_px);
  }
  cv::Mat edges;
  cv::Canny(grey, edges, params.canny_low, params.canny_high, 3, /*L2gradient=*/true);
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3);
  // Distance transforms measure the distance to the nearest zero pixel: start from all ones.
  cv::Mat not_vertical(grey.size(), CV_8U, cv::Scalar(1));
  cv::Mat not_horizontal(grey.size(), CV_8U, cv::Scalar(1));
  const auto ratio = static_cast<float>(params.orientation_ratio);
  for (int r = 0; r < grey.rows; ++r) {
    const auto* e = edges.ptr<unsigned char>(r);
    const auto* x = gx.ptr<float>(r);
    const auto* y = gy.ptr<float>(r);
    auto* v = not_vertical.ptr<unsigned char>(r);
    auto* h = not_horizontal.ptr<unsigned char>(r);
    for (int c = 0; c < grey.cols; ++c) {
      if (e[c] == 0) continue;
      if (std::abs(x[c]) >= ratio * std::abs(y[c])) v[c] = 0;
      if (std::abs(y[c]) >= ratio * std::abs(x[c])) h[c] = 0;
    }
  }
  ImageEdgeDistances out;
  cv::distanceTransform(not_vertical, out.to_vertical_px, cv::DIST_L2, cv::DIST_MASK_PRECISE,
                        CV_32F);
  cv::distanceTransform(not_horizontal, out.to_horizontal_px, cv::DIST_L2, cv::DIST_MASK_PRECISE,
                        CV_32F);
  return out;
}

}  // namespace lidarclust::fusion
