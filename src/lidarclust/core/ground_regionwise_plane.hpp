#pragma once
/// Region-wise ground plane fitting (R-GPF) of one bin, Patchwork (Lim et al., RA-L 2021,
/// sec. III-C): seeds from the lowest points, a plane by PCA, re-selection of the points near
/// the plane, iterated.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace lidarclust::detail {

/// A plane n . p + offset = 0 fitted by PCA, with the shape of the points it was fitted to.
struct BinPlane {
  /// Unit normal, pointing up (z >= 0).
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  /// Offset: the signed distance of p above the plane is normal . p + offset, metres.
  float offset = 0.0F;
  /// Mean of the fitted points, metres.
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  /// Eigenvalues of the fitted points' covariance, ascending, m^2 (the first is the flatness).
  Eigen::Vector3f eigenvalues = Eigen::Vector3f::Zero();
  /// Points the plane was fitted to.
  std::uint32_t fitted_points = 0;
  /// False when fewer than three points were left to fit.
  bool valid = false;

  /// Signed height of (x, y, z) above the plane, metres.
  [[nodiscard]] float Distance(float x, float y, float z) const {
    return normal.x() * x + normal.y() * y + normal.z() * z + offset;
  }
};

/// How one bin is fitted (the fields of RegionGroundParams that R-GPF reads).
struct BinFitSettings {
  /// Lowest points whose median is the seed height.
  std::uint32_t seed_lowest_points = 20;
  /// Seeds lie at most this far above the lowest points' mean, metres.
  float seed_margin_m = 0.125F;
  /// Points below this height are ignored for the seed height (reflection noise), metres.
  float seed_floor_z_m = -1e30F;
  /// Plane fits: one on the seeds, then refits on the points within plane_distance_m.
  std::uint32_t fit_iterations = 3;
  /// Points at most this far from the plane are refitted (and are ground), metres.
  float plane_distance_m = 0.125F;
  /// Below this ratio of the middle to the largest eigenvalue the points lie along a line (one
  /// laser ring), which leaves the plane's roll free: the plane through the line nearest to
  /// line_prior_normal is taken.
  float min_planarity = 0.01F;
  /// Orientation prior for points along a line: the neighbouring ground's normal (unit).
  Eigen::Vector3f line_prior_normal = Eigen::Vector3f::UnitZ();
};

/// Storage reused by the fits of one bin after another.
struct FitScratch {
  /// Heights of the candidate seeds.
  std::vector<float> heights;
  /// The 0 / 1 weight of every point in the current fit.
  std::vector<float> weights;
  /// Candidate points of a second plane.
  std::vector<float> x, y, z;
};

/// The median of the lowest values: of the values value(i), i < n, that accept(i, value) keeps
/// (never NaN), the (min(kept, lowest_points) / 2)-th smallest, counted from 0; NaN when none
/// is kept. The kept values go through `heights`.
///
/// Two passes instead of a selection over every kept value: the first, which vectorises, writes
/// the values (NaN for those not kept) and takes the smallest kept value of each of 16 lanes
/// (the points i with i % 16 = lane). When the order statistic wanted, k, is below 16, the k-th
/// smallest of the lane minima, T, bounds it: the k + 1 lanes whose minimum is at most T hold
/// k + 1 distinct kept values at most T. The second pass keeps the values at most T (every
/// value below the k-th smallest is among them), and std::nth_element selects among those few.
template <typename Value, typename Accept>
[[nodiscard]] float LowestMedian(std::size_t n, Value value, Accept accept,
                                 std::uint32_t lowest_points, std::vector<float>& heights) {
  constexpr std::size_t kMinLanes = 16;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  heights.resize(n);
  float* h = heights.data();
  std::array<float, kMinLanes> lane_min;
  lane_min.fill(kInf);
  std::size_t kept = 0;
  const auto take = [&](std::size_t lane, std::size_t i) {
    const float v = value(i);
    const bool keep = accept(i, v);
    const float t = keep ? v : kNaN;
    h[i] = t;
    lane_min[lane] = t < lane_min[lane] ? t : lane_min[lane];  // false for NaN
    kept += keep ? 1 : 0;
  };
  std::size_t i = 0;
  for (; i + kMinLanes <= n; i += kMinLanes) {
    for (std::size_t lane = 0; lane < kMinLanes; ++lane) take(lane, i + lane);
  }
  for (std::size_t lane = 0; i < n; ++i, ++lane) take(lane, i);
  if (kept == 0) return kNaN;
  const std::size_t k = std::min<std::size_t>(kept, lowest_points) / 2;
  float bound = kInf;
  if (k < kMinLanes) {
    std::nth_element(lane_min.begin(), lane_min.begin() + static_cast<std::ptrdiff_t>(k),
                     lane_min.end());
    bound = lane_min[k];
  }
  // In place: the j-th value kept lies at or after position j. A block of 16 values whose
  // smallest is above the bound (or that holds only NaNs) has none to keep: skipped.
  std::size_t low = 0;
  std::size_t j = 0;
  const auto compact = [&](std::size_t end) {
    for (; j < end; ++j) {
      const float v = h[j];
      h[low] = v;
      low += v <= bound ? 1 : 0;  // false for NaN
    }
  };
  for (; j + kMinLanes <= n;) {
    float smallest = kInf;
    for (std::size_t lane = 0; lane < kMinLanes; ++lane) {
      const float v = h[j + lane];
      smallest = v < smallest ? v : smallest;  // false for NaN
    }
    if (smallest <= bound) {
      compact(j + kMinLanes);
    } else {
      j += kMinLanes;
    }
  }
  compact(n);
  const auto middle = heights.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(heights.begin(), middle, heights.begin() + static_cast<std::ptrdiff_t>(low));
  return *middle;
}

/// The plane of one bin's points (x, y, z arrays of n points).
[[nodiscard]] BinPlane FitBinPlane(const float* x, const float* y, const float* z, std::size_t n,
                                   const BinFitSettings& settings, FitScratch& scratch);

/// A second plane over `lower`: R-GPF on the points more than plane_distance_m and less than
/// `max_height` plus plane_distance_m above `lower`, seeded by their height above it (a
/// sidewalk beyond a curb in the same bin). No line fallback: the caller judges planarity.
[[nodiscard]] BinPlane FitUpperPlane(const float* x, const float* y, const float* z, std::size_t n,
                                     const BinPlane& lower, float max_height,
                                     const BinFitSettings& settings, FitScratch& scratch);

}  // namespace lidarclust::detail
