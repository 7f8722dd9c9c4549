#include "lidarclust/core/ground_range_image_angles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lidarclust/core/range_image_math.hpp"

namespace lidarclust::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Savitsky-Golay smoothing weights (quadratic fit) for half-widths 0..m: w[h][|i|], i = -h..h,
// w = 3 (3h^2 + 3h - 1 - 5 i^2) / ((4h^2 - 1)(2h + 3)) (Savitzky & Golay 1964, table I).
std::vector<std::vector<float>> SavitskyGolayWeights(int m) {
  std::vector<std::vector<float>> weights(static_cast<std::size_t>(m) + 1);
  weights[0] = {1.0F};
  for (int h = 1; h <= m; ++h) {
    const double norm = (4.0 * h * h - 1.0) * (2.0 * h + 3.0);
    for (int i = 0; i <= h; ++i) {
      weights[static_cast<std::size_t>(h)].push_back(
          static_cast<float>(3.0 * (3.0 * h * h + 3.0 * h - 1.0 - 5.0 * i * i) / norm));
    }
  }
  return weights;
}

// Inclination of the line between two points against the horizontal, degrees in [0, 90],
// after forgiving height noise on gentle segments: near the sensor consecutive rings are only
// centimetres apart on the road, and ring-to-ring height errors of a centimetre or two would
// make it look steep. The noise forgiven is at most noise_slope times the horizontal distance,
// so a wall (no horizontal distance between its rings) stays steep however near it is.
float InclinationDeg(const Point3f& a, const Point3f& b, float z_noise_m, float noise_slope) {
  const float dx = b.x() - a.x();
  const float dy = b.y() - a.y();
  const float dh = std::sqrt(dx * dx + dy * dy);
  const float forgiven = std::min(z_noise_m, noise_slope * dh);
  const float dz = std::max(std::abs(b.z() - a.z()) - forgiven, 0.0F);
  return FastAtan2(dz, dh) / kRadPerDeg;
}

}  // namespace

// One pass over the image row by row, from the lowest ring up (a column walk would stride by a
// whole row per step and thrash the cache). Each column keeps its last window of pixels; a
// pixel's smoothed value is final once half a window of pixels has arrived above it.
Angles AngleImage(const PointCloud& cloud, const RangeImage& image,
                  const RangeImageGroundParams& params) {
  const int rows = image.rows;
  const int cols = image.cols;
  const int half = params.smoothing_window / 2;
  int window = 1;  // a power of two holding 2 half + 1 pixels, so that slots wrap by a mask
  while (window < 2 * half + 1) window *= 2;
  const auto weights = SavitskyGolayWeights(half);
  const float ground_z = image.sensor_origin_m.z() - params.sensor_height_m;
  const float noise_slope = std::tan(params.max_noise_slope_deg * kRadPerDeg);
  auto point_of = [&](std::int32_t pixel) -> const Point3f& {
    return cloud.points[image.pixel_point[static_cast<std::size_t>(pixel)]];
  };
  Angles out;
  out.smoothed.assign(static_cast<std::size_t>(image.PixelCount()), kNaN);
  out.up.assign(out.smoothed.size(), kNaN);
  out.lowest.assign(static_cast<std::size_t>(cols), -1);
  // Per column: pixels seen so far and the last window of them (pixel, raw inclination).
  std::vector<int> seen(static_cast<std::size_t>(cols), 0);
  std::vector<std::int32_t> slot_pixel(
      static_cast<std::size_t>(cols) * static_cast<std::size_t>(window), -1);
  std::vector<float> slot_raw(slot_pixel.size(), 0.0F);
  const int mask = window - 1;
  auto slot = [&](int c, int k) {
    return static_cast<std::size_t>(c) * static_cast<std::size_t>(window) +
           static_cast<std::size_t>(k & mask);
  };
  // Smooths the k-th pixel of column c, given n pixels of the column so far (k + half < n, or
  // n final).
  auto finalize = [&](int c, int k, int n) {
    const int h = std::min({half, k, n - 1 - k});
    const float* ring = &slot_raw[static_cast<std::size_t>(c) * static_cast<std::size_t>(window)];
    float sum = 0.0F;
    if (h == 2) {  // the paper's window of 5, unrolled
      sum = (17.0F * ring[k & mask] + 12.0F * (ring[(k - 1) & mask] + ring[(k + 1) & mask]) -
             3.0F * (ring[(k - 2) & mask] + ring[(k + 2) & mask])) /
            35.0F;
    } else {
      const auto& w = weights[static_cast<std::size_t>(h)];
      sum = w[0] * ring[k & mask];
      for (int i = 1; i <= h; ++i) {
        sum += w[static_cast<std::size_t>(i)] * (ring[(k - i) & mask] + ring[(k + i) & mask]);
      }
    }
    out.smoothed[static_cast<std::size_t>(slot_pixel[slot(c, k)])] = sum;
  };
  for (int r = rows - 1; r >= 0; --r) {
    for (int c = 0; c < cols; ++c) {
      const std::int32_t pixel = r * cols + c;
      if (!image.Occupied(pixel)) continue;
      const int k = seen[static_cast<std::size_t>(c)]++;
      float raw = 0.0F;
      if (k == 0) {  // The lowest: a lone point is flat when near the ground, else steep.
        out.lowest[static_cast<std::size_t>(c)] = pixel;
        raw = point_of(pixel).z() < ground_z + params.max_seed_height_m ? 0.0F : 90.0F;
      } else {
        const std::int32_t previous = slot_pixel[slot(c, k - 1)];
        raw = InclinationDeg(point_of(previous), point_of(pixel), params.z_noise_m, noise_slope);
        out.up[static_cast<std::size_t>(previous)] = raw;
        if (k == 1) {  // the lowest takes the inclination above it
          slot_raw[slot(c, 0)] = raw;
          if (half == 0) out.smoothed[static_cast<std::size_t>(previous)] = raw;
        }
      }
      slot_pixel[slot(c, k)] = pixel;
      slot_raw[slot(c, k)] = raw;
      if (k >= half) finalize(c, k - half, k + 1);
    }
  }
  for (int c = 0; c < cols; ++c) {  // the top half window of every column
    const int n = seen[static_cast<std::size_t>(c)];
    for (int k = std::max(0, n - half); k < n; ++k) finalize(c, k, n);
    if (n > 0)
      out.up[static_cast<std::size_t>(slot_pixel[slot(c, n - 1)])] = slot_raw[slot(c, n - 1)];
  }
  return out;
}

}  // namespace lidarclust::detail
