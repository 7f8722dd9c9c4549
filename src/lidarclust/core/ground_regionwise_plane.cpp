#include "lidarclust/core/ground_regionwise_plane.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace lidarclust::detail {
namespace {

/// First and second moments of selected points, taken about a reference point so that the
/// covariance keeps its precision far from the sensor.
struct Moments {
  double count = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
};

/// Independent float partial sums, one per lane: the compiler vectorises the lane loop without
/// reordering any sum (the result does not depend on the instruction set), and each lane adds
/// at most n / kLanes terms.
constexpr std::size_t kLanes = 8;

/// Moments of the points selected by `keep(i)` (a 0 / 1 weight), about (rx, ry, rz).
template <typename Keep>
Moments SelectedMoments(const float* x, const float* y, const float* z, std::size_t n, float rx,
                        float ry, float rz, Keep keep) {
  float acc[10][kLanes] = {};
  const auto add = [&](std::size_t lane, std::size_t i) {
    const float w = keep(i);
    const float dx = x[i] - rx;
    const float dy = y[i] - ry;
    const float dz = z[i] - rz;
    const float wx = w * dx;
    const float wy = w * dy;
    const float wz = w * dz;
    acc[0][lane] += w;
    acc[1][lane] += wx;
    acc[2][lane] += wy;
    acc[3][lane] += wz;
    acc[4][lane] += wx * dx;
    acc[5][lane] += wx * dy;
    acc[6][lane] += wx * dz;
    acc[7][lane] += wy * dy;
    acc[8][lane] += wy * dz;
    acc[9][lane] += wz * dz;
  };
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    // A block of kLanes points none of which is kept adds only zeros (+0 or -0, and no sum is
    // ever -0: it starts at +0, and x + (-x) is +0), which change no sum: skipped.
    std::uint32_t kept = 0;  // the weights' bits or-ed (+0 has none), which vectorises
    for (std::size_t lane = 0; lane < kLanes; ++lane) {
      kept |= std::bit_cast<std::uint32_t>(static_cast<float>(keep(i + lane)));
    }
    if (kept == 0) continue;
    for (std::size_t lane = 0; lane < kLanes; ++lane) add(lane, i + lane);
  }
  for (std::size_t lane = 0; i < n; ++i, ++lane) add(lane, i);
  double sums[10] = {};
  for (std::size_t k = 0; k < 10; ++k) {
    for (std::size_t lane = 0; lane < kLanes; ++lane) sums[k] += acc[k][lane];
  }
  return {sums[0], sums[1], sums[2], sums[3], sums[4], sums[5], sums[6], sums[7], sums[8], sums[9]};
}

BinPlane PlaneOfMoments(const Moments& m, const Eigen::Vector3d& reference, double min_planarity,
                        const Eigen::Vector3d& line_prior) {
  BinPlane plane;
  plane.fitted_points = static_cast<std::uint32_t>(m.count);
  if (m.count < 3.0) return plane;
  const double inv = 1.0 / m.count;
  const Eigen::Vector3d mean(m.sx * inv, m.sy * inv, m.sz * inv);
  Eigen::Matrix3d cov;
  cov(0, 0) = m.sxx * inv - mean.x() * mean.x();
  cov(0, 1) = m.sxy * inv - mean.x() * mean.y();
  cov(0, 2) = m.sxz * inv - mean.x() * mean.z();
  cov(1, 1) = m.syy * inv - mean.y() * mean.y();
  cov(1, 2) = m.syz * inv - mean.y() * mean.z();
  cov(2, 2) = m.szz * inv - mean.z() * mean.z();
  cov(1, 0) = cov(0, 1);
  cov(2, 0) = cov(0, 2);
  cov(2, 1) = cov(1, 2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d& lambda = solver.eigenvalues();  // ascending
  Eigen::Vector3d normal = solver.eigenvectors().col(0);
  if (lambda(1) < min_planarity * lambda(2)) {
    // Points along a line: the plane through it nearest to the prior orientation has the
    // prior normal minus its component along the line.
    const Eigen::Vector3d axis = solver.eigenvectors().col(2);
    const Eigen::Vector3d rolled = line_prior - line_prior.dot(axis) * axis;
    if (rolled.norm() > 1e-6) normal = rolled.normalized();
  }
  if (normal.z() < 0.0) normal = -normal;
  const Eigen::Vector3d mean_abs = mean + reference;
  plane.normal = normal.cast<float>();
  plane.offset = static_cast<float>(-normal.dot(mean_abs));
  plane.mean = mean_abs.cast<float>();
  // The first eigenvalue is the variance along the normal taken (the flatness).
  plane.eigenvalues =
      Eigen::Vector3d(normal.dot(cov * normal), lambda(1), lambda(2)).cwiseMax(0.0).cast<float>();
  plane.valid = true;
  return plane;
}

/// R-GPF on the points where `eligible(i)`, seeded by `height(i)`: the seed height is the
/// median of the lowest heights at or above `floor`, the seeds lie below it plus the seed
/// margin, and each refit takes the eligible points within plane_distance_m of the last plane
/// on either side (so that a reflection far below the ground cannot tilt it). A refit that
/// selects the same points as the fit before it would give the same plane again, and so would
/// every refit after it: the fit stops there.
template <typename Height, typename Eligible>
BinPlane FitLayer(const float* x, const float* y, const float* z, std::size_t n, Height height,
                  Eligible eligible, float floor, const BinFitSettings& settings,
                  double min_planarity, FitScratch& scratch) {
  const Eigen::Vector3d line_prior = settings.line_prior_normal.cast<double>();
  if (n == 0) return {};
  // Seed height: the median of the lowest points (Patchwork's "lowest point representative"
  // takes their mean, which two reflections far below the ground can pull under every real
  // ground point).
  const float seed_height = LowestMedian(
      n, [&](std::size_t i) { return height(i); },
      [&](std::size_t i, float h) { return eligible(i) && h >= floor; },
      settings.seed_lowest_points, scratch.heights);
  if (std::isnan(seed_height)) return {};
  const float seed_top = seed_height + settings.seed_margin_m;

  std::vector<float>& weight = scratch.weights;
  weight.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float h = height(i);
    weight[i] = eligible(i) && h >= floor && h < seed_top ? 1.0F : 0.0F;
  }
  const Eigen::Vector3d reference(x[0], y[0], z[0]);
  const auto moments = [&] {
    return SelectedMoments(x, y, z, n, x[0], y[0], z[0], [&](std::size_t i) { return weight[i]; });
  };
  BinPlane plane = PlaneOfMoments(moments(), reference, min_planarity, line_prior);
  for (std::uint32_t it = 1; it < settings.fit_iterations && plane.valid; ++it) {
    // The weights of the points within plane_distance_m of the last plane, and whether any
    // changed (an integer or, so that the loop vectorises).
    const BinPlane& last = plane;
    std::uint32_t changed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float d = last.Distance(x[i], y[i], z[i]);
      const float w = eligible(i) && std::fabs(d) < settings.plane_distance_m ? 1.0F : 0.0F;
      changed |= w != weight[i] ? 1U : 0U;
      weight[i] = w;
    }
    if (changed == 0) break;
    plane = PlaneOfMoments(moments(), reference, min_planarity, line_prior);
  }
  return plane;
}

}  // namespace

BinPlane FitBinPlane(const float* x, const float* y, const float* z, std::size_t n,
                     const BinFitSettings& settings, FitScratch& scratch) {
  return FitLayer(
      x, y, z, n, [&](std::size_t i) { return z[i]; }, [](std::size_t) { return true; },
      settings.seed_floor_z_m, settings, settings.min_planarity, scratch);
}

BinPlane FitUpperPlane(const float* x, const float* y, const float* z, std::size_t n,
                       const BinPlane& lower, float max_height, const BinFitSettings& settings,
                       FitScratch& scratch) {
  // The candidates first, compacted: most points above the first plane are far above it. Their
  // marks in one loop that vectorises (the plane's coefficients in locals), then a copy of the
  // few marked points.
  const float min_height = settings.plane_distance_m;
  const float max_candidate = max_height + settings.plane_distance_m;
  const float ax = lower.normal.x();
  const float ay = lower.normal.y();
  const float az = lower.normal.z();
  const float ad = lower.offset;
  std::vector<float>& mark = scratch.weights;
  mark.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // The same sums, in the same order, as BinPlane::Distance.
    const float d = ax * x[i] + ay * y[i] + az * z[i] + ad;
    mark[i] = d >= min_height && d < max_candidate ? 1.0F : 0.0F;
  }
  scratch.x.clear();
  scratch.y.clear();
  scratch.z.clear();
  const auto copy = [&](std::size_t i) {
    if (mark[i] == 0.0F) return;
    scratch.x.push_back(x[i]);
    scratch.y.push_back(y[i]);
    scratch.z.push_back(z[i]);
  };
  constexpr std::size_t kBlock = 8;  // blocks with no mark (the marks are 0 or 1) skipped
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    std::uint32_t marked = 0;  // the marks' bits or-ed (+0 has none), which vectorises
    for (std::size_t k = 0; k < kBlock; ++k) marked |= std::bit_cast<std::uint32_t>(mark[i + k]);
    if (marked == 0) continue;
    for (std::size_t k = 0; k < kBlock; ++k) copy(i + k);
  }
  for (; i < n; ++i) copy(i);
  const std::size_t kept = scratch.x.size();
  if (kept < 3) return {};
  const float* cx = scratch.x.data();
  const float* cy = scratch.y.data();
  const float* cz = scratch.z.data();
  const BinPlane local = lower;  // a copy no store can alias, so that the passes vectorise
  return FitLayer(
      cx, cy, cz, kept, [&](std::size_t i) { return local.Distance(cx[i], cy[i], cz[i]); },
      [](std::size_t) { return true; }, min_height, settings, 0.0, scratch);
}

}  // namespace lidarclust::detail
