#include "lidarclust/core/plane_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "lidarclust/core/input_checks.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust {
namespace {

// Hypotheses are generated and scored in fixed batches (independent of the thread count); the
// early-stopping test runs between batches.
constexpr int kBatch = 32;

struct Hypothesis {
  bool valid = false;
  Eigen::Vector4f plane = Eigen::Vector4f::Zero();
  double cost = std::numeric_limits<double>::infinity();
  std::size_t inliers = 0;
};

// Uniform integer in [0, bound), bound < 2^32, reproducible on every platform (unlike
// std::uniform_int_distribution, whose algorithm is implementation-defined).
std::size_t Uniform(std::mt19937_64& rng, std::size_t bound) {
  return static_cast<std::size_t>(((rng() >> 32) * static_cast<std::uint64_t>(bound)) >> 32);
}

// The scoring sample, structure of arrays for vectorised scoring.
struct ScoreSample {
  Eigen::ArrayXf x;
  Eigen::ArrayXf y;
  Eigen::ArrayXf z;
};

ScoreSample DrawScoreSample(const PointCloud& cloud, const Indices& subset, std::size_t max_points,
                            std::mt19937_64& rng) {
  const std::size_t n = subset.size();
  Indices positions(n);
  for (std::size_t i = 0; i < n; ++i) positions[i] = static_cast<std::uint32_t>(i);
  std::size_t m = n;
  if (max_points != 0 && max_points < n) {
    m = max_points;
    // Partial Fisher-Yates: positions[0..m) become a uniform random m-subset.
    for (std::size_t i = 0; i < m; ++i) std::swap(positions[i], positions[i + Uniform(rng, n - i)]);
    std::sort(positions.begin(), positions.begin() + static_cast<std::ptrdiff_t>(m));
  }
  ScoreSample sample{Eigen::ArrayXf(m), Eigen::ArrayXf(m), Eigen::ArrayXf(m)};
  for (std::size_t i = 0; i < m; ++i) {
    const Point3f& p = cloud.points[subset[positions[i]]];
    sample.x[static_cast<Eigen::Index>(i)] = p.x();
    sample.y[static_cast<Eigen::Index>(i)] = p.y();
    sample.z[static_cast<Eigen::Index>(i)] = p.z();
  }
  return sample;
}

// The oriented plane (n.z >= 0) through a point with a normal, if the normal meets the tilt
// limit; min_normal_z is cos(max_tilt) or -1 when the limit is disabled.
std::optional<Eigen::Vector4f> MakePlane(Eigen::Vector3d normal, const Eigen::Vector3d& point,
                                         double min_normal_z) {
  if (normal.z() < 0.0) normal = -normal;
  if (normal.z() < min_normal_z) return std::nullopt;
  return Eigen::Vector4d(normal.x(), normal.y(), normal.z(), -normal.dot(point)).cast<float>();
}

Hypothesis HypothesisFromSample(const ScoreSample& s, std::mt19937_64& rng, double min_normal_z) {
  const auto m = static_cast<std::size_t>(s.x.size());
  const auto i = static_cast<Eigen::Index>(Uniform(rng, m));
  auto j = i;
  while (j == i) j = static_cast<Eigen::Index>(Uniform(rng, m));
  auto k = i;
  while (k == i || k == j) k = static_cast<Eigen::Index>(Uniform(rng, m));
  const Eigen::Vector3d p0(s.x[i], s.y[i], s.z[i]);
  const Eigen::Vector3d e1 = Eigen::Vector3d(s.x[j], s.y[j], s.z[j]) - p0;
  const Eigen::Vector3d e2 = Eigen::Vector3d(s.x[k], s.y[k], s.z[k]) - p0;
  const Eigen::Vector3d normal = e1.cross(e2);
  Hypothesis h;
  // Collinear or repeated points: the normal is pure rounding noise.
  const double norm = normal.norm();
  if (!(norm > 1e-6 * e1.norm() * e2.norm())) return h;
  if (const auto plane = MakePlane(normal / norm, p0, min_normal_z)) {
    h.valid = true;
    h.plane = *plane;
  }
  return h;
}

// Two vectorised reductions (Eigen packets) over the scoring sample; measured with callgrind,
// this beats one fused pass with per-lane accumulators, which the compiler does not vectorise.
void Score(const ScoreSample& s, PlaneCost cost, float threshold, Hypothesis& h) {
  const float a = h.plane[0];
  const float b = h.plane[1];
  const float c = h.plane[2];
  const float d = h.plane[3];
  const auto distance = (a * s.x + b * s.y + c * s.z + d).abs();
  h.inliers = static_cast<std::size_t>((distance < threshold).count());
  if (cost == PlaneCost::kRansac) {
    h.cost = static_cast<double>(static_cast<std::size_t>(s.x.size()) - h.inliers);
  } else {
    h.cost = static_cast<double>(distance.square().min(threshold * threshold).sum());
  }
}

// Hypotheses needed to draw one all-inlier sample with the given probability (3 points).
double RequiredIterations(double inlier_ratio, double probability) {
  if (probability >= 1.0) return std::numeric_limits<double>::infinity();
  const double all_inlier = inlier_ratio * inlier_ratio * inlier_ratio;
  if (all_inlier >= 1.0) return 0.0;
  if (all_inlier <= 0.0) return std::numeric_limits<double>::infinity();
  return std::log1p(-probability) / std::log1p(-all_inlier);
}

// Inliers and cost of a plane over every point of the subset (cost in double: n up to 1e6+).
struct FullScore {
  Indices inliers;
  double cost = 0.0;
};

FullScore ScoreAll(const PointCloud& cloud, const Indices& subset, const Eigen::Vector4f& plane,
                   const PlaneFitParams& params) {
  FullScore out;
  out.inliers.resize(subset.size());
  const float t = params.distance_threshold_m;
  const double t2 = static_cast<double>(t) * t;
  std::size_t count = 0;
  for (const auto index : subset) {
    const Point3f& p = cloud.points[index];
    const float dist = std::abs(plane.head<3>().dot(p) + plane[3]);
    const bool inlier = dist < t;
    out.inliers[count] = index;  // kept only when it is an inlier (branch-free)
    count += inlier ? 1 : 0;
    out.cost += inlier ? static_cast<double>(dist) * dist : t2;
  }
  out.inliers.resize(count);
  if (params.cost == PlaneCost::kRansac) out.cost = static_cast<double>(subset.size() - count);
  return out;
}

// Least-squares plane of the points (the eigenvector of the smallest eigenvalue of their
// covariance), two passes in double for accuracy far from the origin.
std::optional<Eigen::Vector4f> RefitPlane(const PointCloud& cloud, const Indices& points,
                                          double min_normal_z) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto index : points) mean += cloud.points[index].cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto index : points) {
    const Eigen::Vector3d q = cloud.points[index].cast<double>() - mean;
    covariance.noalias() += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return std::nullopt;
  // Eigenvalues are sorted increasingly: column 0 is the normal.
  return MakePlane(solver.eigenvectors().col(0), mean, min_normal_z);
}

}  // namespace

void PlaneFitParams::Validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("PlaneFitParams." + what);
  };
  if (cost != PlaneCost::kRansac && cost != PlaneCost::kMsac) fail("cost is not a PlaneCost");
  if (!std::isfinite(distance_threshold_m) || distance_threshold_m <= 0.0F) {
    fail("distance_threshold_m must be finite and > 0 (metres)");
  }
  if (max_iterations < 1) fail("max_iterations must be >= 1");
  if (!(max_tilt_deg >= 0.0F && max_tilt_deg <= 90.0F)) {
    fail("max_tilt_deg must be in [0, 90] (degrees)");
  }
  if (!(probability > 0.0 && probability <= 1.0)) fail("probability must be in (0, 1]");
  if (max_score_points != 0 && max_score_points < 3) fail("max_score_points must be 0 or >= 3");
}

PlaneFitResult FitGroundPlane(const PointCloud& cloud, const Indices& subset,
                              const PlaneFitParams& params) {
  params.Validate();
  detail::CheckSubsetFinite(cloud, subset, "FitGroundPlane");
  PlaneFitResult result;
  if (subset.size() < 3) return result;

  std::mt19937_64 rng(params.seed);
  const ScoreSample sample = DrawScoreSample(cloud, subset, params.max_score_points, rng);
  const double min_normal_z =
      params.max_tilt_deg >= 90.0F
          ? -1.0
          : std::cos(static_cast<double>(params.max_tilt_deg) * std::numbers::pi / 180.0);

  Hypothesis best;
  double required = std::numeric_limits<double>::infinity();
  std::array<Hypothesis, kBatch> batch;
  while (result.iterations < params.max_iterations &&
         static_cast<double>(result.iterations) < required) {
    const int count = std::min(kBatch, params.max_iterations - result.iterations);
    // Samples are drawn sequentially from the one generator, then scored in parallel: each
    // hypothesis is scored by one task, so the scores do not depend on the thread count.
    for (int h = 0; h < count; ++h) batch[h] = HypothesisFromSample(sample, rng, min_normal_z);
    parallel::ParallelForEach(0, static_cast<std::size_t>(count), [&](std::size_t h) {
      if (batch[h].valid) Score(sample, params.cost, params.distance_threshold_m, batch[h]);
    });
    for (int h = 0; h < count; ++h) {
      if (batch[h].valid && batch[h].cost < best.cost) best = batch[h];
    }
    result.iterations += count;
    if (best.valid) {
      const double ratio = static_cast<double>(best.inliers) / static_cast<double>(sample.x.size());
      required = RequiredIterations(ratio, params.probability);
    }
  }
  if (!best.valid) return result;

  result.found = true;
  result.plane = best.plane;
  FullScore score = ScoreAll(cloud, subset, best.plane, params);
  if (params.refit) {
    if (const auto refitted = RefitPlane(cloud, score.inliers, min_normal_z)) {
      result.plane = *refitted;
      score = ScoreAll(cloud, subset, *refitted, params);
    }
  }
  result.inliers = std::move(score.inliers);
  result.cost = score.cost;
  return result;
}

GroundSegmentation GroundFromPlane(const PlaneFitResult& fit, const Indices& subset) {
  GroundSegmentation out;
  out.ground.reserve(fit.inliers.size());
  out.non_ground.reserve(subset.size() - std::min(subset.size(), fit.inliers.size()));
  std::size_t next = 0;
  for (const auto index : subset) {
    if (next < fit.inliers.size() && fit.inliers[next] == index) {
      out.ground.push_back(index);
      ++next;
    } else {
      out.non_ground.push_back(index);
    }
  }
  if (next != fit.inliers.size()) {
    throw std::invalid_argument("GroundFromPlane: fit.inliers is not a subsequence of subset");
  }
  return out;
}

}  // namespace lidarclust
