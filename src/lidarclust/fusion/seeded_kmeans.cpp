#include "lidarclust/fusion/seeded_kmeans.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lidarclust/fusion/seeded_kmeans_detail.hpp"

namespace lidarclust::fusion {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("SeededKMeansParams.") + what);
}

bool Finite(float v) { return std::isfinite(v); }

bool EqualNoCase(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

/// Robust spread: 1.4826 x the median absolute deviation from `centre` (Gaussian-consistent).
float RobustDeviation(const std::vector<float>& values, float centre, std::vector<float>& scratch) {
  scratch.clear();
  for (const float v : values) scratch.push_back(std::abs(v - centre));
  return 1.4826F * detail::Median(scratch);
}

/// Unassigns the points of each cluster that lie far from its body in depth, then in space.
void RemoveOutliers(const PointCloud& cloud, const Frustums& f, const SeededKMeansParams& params,
                    const std::vector<DetectionSeed>& seeds, Labels& labels) {
  if (params.depth_outlier_mads <= 0.0F && params.space_outlier_mads <= 0.0F) return;
  std::vector<std::vector<std::uint32_t>> members(seeds.size());
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (labels[j] >= 0)
      members[static_cast<std::size_t>(labels[j])].push_back(static_cast<std::uint32_t>(j));
  }
  std::vector<float> values, sorted, scratch;
  constexpr std::size_t kMinPoints = 5;  // fewer points give no meaningful spread
  for (std::size_t k = 0; k < members.size(); ++k) {
    std::vector<std::uint32_t>& m = members[k];
    const float scale = seeds[k].scale_m;
    if (params.depth_outlier_mads > 0.0F && m.size() >= kMinPoints) {
      values.clear();
      for (const auto j : m) values.push_back(f.depth_m[j]);
      sorted = values;
      const float median = detail::Median(sorted);
      const float cut =
          std::max(params.depth_outlier_mads * RobustDeviation(values, median, scratch),
                   params.depth_outlier_floor_scales * scale);
      std::erase_if(m, [&](std::uint32_t j) {
        const bool out = std::abs(f.depth_m[j] - median) > cut;
        if (out) labels[j] = kUnassigned;
        return out;
      });
    }
    if (params.space_outlier_mads > 0.0F && m.size() >= kMinPoints) {
      Eigen::Vector3f centre;
      for (int a = 0; a < 3; ++a) {
        values.clear();
        for (const auto j : m) values.push_back(cloud.points[f.points[j]][a]);
        centre[a] = detail::Median(values);
      }
      values.clear();
      for (const auto j : m) values.push_back((cloud.points[f.points[j]] - centre).norm());
      sorted = values;
      const float median = detail::Median(sorted);
      const float cut =
          median + std::max(params.space_outlier_mads * RobustDeviation(values, median, scratch),
                            params.space_outlier_floor_scales * scale);
      for (std::size_t q = 0; q < m.size(); ++q) {
        if (values[q] > cut) labels[m[q]] = kUnassigned;
      }
    }
  }
}

}  // namespace

float SeededKMeansParams::ScaleOf(const std::string& class_name) const {
  for (const ClassScale& c : class_scales) {
    if (EqualNoCase(c.class_name, class_name)) return c.scale_m;
  }
  return default_scale_m;
}

void SeededKMeansParams::Validate() const {
  Require(central_margin >= 0.0F && central_margin < 0.5F, "central_margin must be in [0, 0.5)");
  Require(Finite(mode_gap_m) && mode_gap_m > 0.0F, "mode_gap_m must be > 0 (metres)");
  Require(min_mode_points >= 1, "min_mode_points must be >= 1");
  Require(min_mode_share >= 0.0F && min_mode_share <= 1.0F, "min_mode_share must be in [0, 1]");
  Require(min_mode_coverage >= 0.0F && min_mode_coverage <= 1.0F,
          "min_mode_coverage must be in [0, 1]");
  Require(Finite(claim_margin_m) && claim_margin_m >= 0.0F, "claim_margin_m must be >= 0 (m)");
  Require(Finite(gate_front_m) && gate_front_m >= 0.0F, "gate_front_m must be >= 0 (metres)");
  Require(Finite(gate_back_scales) && gate_back_scales > 0.0F, "gate_back_scales must be > 0");
  Require(Finite(background_scales) && background_scales > 0.0F, "background_scales must be > 0");
  Require(max_iterations >= 1, "max_iterations must be >= 1");
  Require(Finite(depth_outlier_mads) && depth_outlier_mads >= 0.0F,
          "depth_outlier_mads must be >= 0");
  Require(Finite(depth_outlier_floor_scales) && depth_outlier_floor_scales >= 0.0F,
          "depth_outlier_floor_scales must be >= 0");
  Require(Finite(space_outlier_mads) && space_outlier_mads >= 0.0F,
          "space_outlier_mads must be >= 0");
  Require(Finite(space_outlier_floor_scales) && space_outlier_floor_scales >= 0.0F,
          "space_outlier_floor_scales must be >= 0");
  for (const ClassScale& c : class_scales) {
    Require(Finite(c.scale_m) && c.scale_m > 0.0F, "class_scales[].scale_m must be > 0 (metres)");
  }
  Require(Finite(default_scale_m) && default_scale_m > 0.0F,
          "default_scale_m must be > 0 (metres)");
}

SeededKMeansResult SeededKMeans(const PointCloud& cloud, const Frustums& f,
                                const std::vector<Detection>& detections,
                                const SeededKMeansParams& params) {
  SeededKMeansResult r;
  r.seeds = SeedDetections(cloud, f, detections, params);
  const std::size_t n = f.points.size();
  const std::size_t k_count = detections.size();
  r.labels.assign(n, kUnassigned);
  std::vector<Eigen::Vector3d> centres(k_count);
  std::vector<float> gate_lo(k_count), gate_hi(k_count), inv_scale_sq(k_count);
  for (std::size_t k = 0; k < k_count; ++k) {
    const DetectionSeed& s = r.seeds[k];
    centres[k] = s.center_m.cast<double>();
    gate_lo[k] = s.depth_min_m - params.gate_front_m;
    gate_hi[k] = s.depth_min_m + params.gate_back_scales * s.scale_m;
    inv_scale_sq[k] = 1.0F / (s.scale_m * s.scale_m);
  }
  const float background = params.background_scales * params.background_scales;
  std::vector<Eigen::Vector3d> sums(k_count);
  std::vector<std::size_t> counts(k_count);
  std::vector<Eigen::Vector3f> c(k_count);
  for (r.iterations = 1; r.iterations <= params.max_iterations; ++r.iterations) {
    bool changed = false;
    for (std::size_t k = 0; k < k_count; ++k) c[k] = centres[k].cast<float>();
    for (std::size_t j = 0; j < n; ++j) {
      const Point3f& p = cloud.points[f.points[j]];
      const float depth = f.depth_m[j];
      std::int32_t best = kUnassigned;
      float best_d = std::numeric_limits<float>::infinity();
      for (std::uint32_t e = f.box_offsets[j]; e < f.box_offsets[j + 1]; ++e) {
        const std::uint32_t k = f.box_ids[e];
        if (!r.seeds[k].seeded || depth < gate_lo[k] || depth > gate_hi[k]) continue;
        const float d = (p - c[k]).squaredNorm() * inv_scale_sq[k];
        if (d < best_d) {
          best_d = d;
          best = static_cast<std::int32_t>(k);
        }
      }
      if (best_d > background) best = kUnassigned;  // the noise cluster
      if (best != r.labels[j]) {
        r.labels[j] = best;
        changed = true;
      }
    }
    if (!changed) break;
    std::fill(sums.begin(), sums.end(), Eigen::Vector3d::Zero());
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t j = 0; j < n; ++j) {
      if (r.labels[j] < 0) continue;
      const auto k = static_cast<std::size_t>(r.labels[j]);
      sums[k] += cloud.points[f.points[j]].cast<double>();
      ++counts[k];
    }
    for (std::size_t k = 0; k < k_count; ++k) {
      if (counts[k] > 0) centres[k] = sums[k] / static_cast<double>(counts[k]);
    }
  }
  r.iterations = std::min(r.iterations, params.max_iterations);
  RemoveOutliers(cloud, f, params, r.seeds, r.labels);
  r.centers_m.resize(k_count);
  for (std::size_t k = 0; k < k_count; ++k) r.centers_m[k] = centres[k].cast<float>();
  return r;
}

}  // namespace lidarclust::fusion
