// Seeding of SeededKMeans: the nearest dense, unclaimed depth mode of each box's central region.
#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "lidarclust/fusion/seeded_kmeans.hpp"
#include "lidarclust/fusion/seeded_kmeans_detail.hpp"

namespace lidarclust::fusion {
namespace {

bool InBox(const Eigen::Vector2f& px, const Eigen::Vector4f& box) {
  return px.x() >= box[0] && px.x() <= box[2] && px.y() >= box[1] && px.y() <= box[3];
}

/// A seed mode taken by a detection: later (farther) boxes may not take the same points.
struct Claim {
  std::size_t detection;
  float depth_min_m, depth_max_m;
};

/// One depth mode: a run of depth-sorted points with no gap above mode_gap_m.
struct Mode {
  std::size_t begin, end;  // into the sorted point list
  float coverage = 0.0F;
  float claimed = 0.0F;  // largest share of its points inside one claim
};

}  // namespace

namespace detail {

std::vector<std::vector<std::uint32_t>> BoxMembers(const Frustums& f) {
  std::vector<std::vector<std::uint32_t>> members(f.boxes.size());
  for (std::size_t b = 0; b < f.boxes.size(); ++b) members[b].reserve(f.box_points[b]);
  for (std::size_t j = 0; j + 1 < f.box_offsets.size(); ++j) {
    for (std::uint32_t e = f.box_offsets[j]; e < f.box_offsets[j + 1]; ++e) {
      members[f.box_ids[e]].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return members;
}

float Median(std::vector<float>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

void CheckInputs(const PointCloud& cloud, const Frustums& f,
                 const std::vector<Detection>& detections, const SeededKMeansParams& params) {
  params.Validate();
  const std::size_t n = f.points.size();
  if (f.boxes.size() != detections.size() || f.box_points.size() != detections.size()) {
    throw std::invalid_argument("SeededKMeans: the frustums hold " +
                                std::to_string(f.boxes.size()) + " boxes for " +
                                std::to_string(detections.size()) + " detections");
  }
  if (f.pixel.size() != n || f.depth_m.size() != n || f.box_offsets.size() != n + 1) {
    throw std::invalid_argument("SeededKMeans: the frustum arrays differ in length");
  }
  for (const auto i : f.points) {
    if (i >= cloud.size())
      throw std::invalid_argument("SeededKMeans: a frustum point is outside the cloud");
  }
}

}  // namespace detail

std::vector<DetectionSeed> SeedDetections(const PointCloud& cloud, const Frustums& f,
                                          const std::vector<Detection>& detections,
                                          const SeededKMeansParams& params) {
  detail::CheckInputs(cloud, f, detections, params);
  const std::size_t k_count = detections.size();
  std::vector<DetectionSeed> seeds(k_count);
  for (std::size_t k = 0; k < k_count; ++k)
    seeds[k].scale_m = params.ScaleOf(detections[k].class_name);
  // Nearer objects first: in a road scene the lower a box's bottom edge, the nearer the object
  // (the ground rises towards the horizon), and a nearer object occludes a farther one.
  std::vector<std::size_t> order(k_count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return detections[a].box[3] > detections[b].box[3];
  });
  const auto members = detail::BoxMembers(f);
  std::vector<Claim> claims;
  std::vector<std::uint32_t> pts;
  std::vector<Mode> modes;
  std::vector<float> axis;
  for (const std::size_t k : order) {
    const Eigen::Vector4f& box = f.boxes[k];
    const Eigen::Vector4f central = ShrinkBox(box, params.central_margin, params.central_margin);
    pts.clear();
    for (const auto j : members[k]) {
      if (InBox(f.pixel[j], central)) pts.push_back(j);
    }
    if (pts.size() < params.min_mode_points) pts = members[k];
    if (pts.empty()) continue;
    std::stable_sort(pts.begin(), pts.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return f.depth_m[a] < f.depth_m[b]; });
    modes.clear();
    for (std::size_t s = 0; s < pts.size();) {
      std::size_t e = s + 1;
      while (e < pts.size() && f.depth_m[pts[e]] - f.depth_m[pts[e - 1]] <= params.mode_gap_m) ++e;
      modes.push_back({s, e});
      s = e;
    }
    const float central_w = std::max(1.0F, central[2] - central[0]);
    const float central_h = std::max(1.0F, central[3] - central[1]);
    std::size_t largest_unclaimed = 0, largest = 0;
    for (Mode& m : modes) {
      Eigen::Vector2f lo = f.pixel[pts[m.begin]], hi = lo;
      for (std::size_t q = m.begin; q < m.end; ++q) {
        lo = lo.cwiseMin(f.pixel[pts[q]]);
        hi = hi.cwiseMax(f.pixel[pts[q]]);
      }
      m.coverage = std::min(1.0F, (hi.x() - lo.x()) / central_w) *
                   std::min(1.0F, (hi.y() - lo.y()) / central_h);
      const std::size_t count = m.end - m.begin;
      for (const Claim& c : claims) {
        std::size_t inside = 0;
        for (std::size_t q = m.begin; q < m.end; ++q) {
          const std::uint32_t j = pts[q];
          inside += InBox(f.pixel[j], f.boxes[c.detection]) &&
                    f.depth_m[j] >= c.depth_min_m - params.claim_margin_m &&
                    f.depth_m[j] <= c.depth_max_m + params.claim_margin_m;
        }
        m.claimed = std::max(m.claimed, static_cast<float>(inside) / static_cast<float>(count));
      }
      largest = std::max(largest, count);
      if (m.claimed < 0.5F) largest_unclaimed = std::max(largest_unclaimed, count);
    }
    const float reference = static_cast<float>(largest_unclaimed > 0 ? largest_unclaimed : largest);
    const float min_count =
        std::max(static_cast<float>(params.min_mode_points), params.min_mode_share * reference);
    const Mode* pick = nullptr;
    for (const bool need_coverage : {true, false}) {
      for (const Mode& m : modes) {
        if (static_cast<float>(m.end - m.begin) >= min_count && m.claimed < 0.5F &&
            (!need_coverage || m.coverage >= params.min_mode_coverage)) {
          pick = &m;
          break;
        }
      }
      if (pick != nullptr) break;
    }
    if (pick == nullptr) continue;  // nothing left but what nearer detections took
    DetectionSeed& seed = seeds[k];
    seed.seeded = true;
    for (int a = 0; a < 3; ++a) {
      axis.clear();
      for (std::size_t q = pick->begin; q < pick->end; ++q) {
        axis.push_back(cloud.points[f.points[pts[q]]][a]);
      }
      seed.center_m[a] = detail::Median(axis);
    }
    seed.depth_min_m = f.depth_m[pts[pick->begin]];
    seed.depth_max_m = std::min(f.depth_m[pts[pick->end - 1]],
                                seed.depth_min_m + params.gate_back_scales * seed.scale_m);
    claims.push_back({k, seed.depth_min_m, seed.depth_max_m});
  }
  return seeds;
}

}  // namespace lidarclust::fusion
