#include "lidarclust/core/ground_regionwise.hpp"

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lidarclust/core/ground_regionwise_binned.hpp"
#include "lidarclust/core/ground_regionwise_bins.hpp"
#include "lidarclust/core/ground_regionwise_grid.hpp"

namespace lidarclust {
namespace {

/// Per-thread storage reused from scan to scan: a full scan's sorted copy is megabytes, and
/// fresh pages cost more than the whole segmentation (they are released between scans).
struct Workspace {
  detail::BinnedPoints binned;
  std::vector<std::uint8_t> is_ground;
};

RegionGroundSummary Summarize(const detail::BinDecisions& decisions) {
  RegionGroundSummary summary;
  summary.bins = static_cast<std::uint32_t>(decisions.verdicts.size());
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_sum = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  constexpr float kRangeSq =
      RegionGroundSummary::kRoadPlaneRangeM * RegionGroundSummary::kRoadPlaneRangeM;
  for (std::size_t b = 0; b < decisions.verdicts.size(); ++b) {
    const detail::BinPlane& plane = decisions.planes[b];
    summary.fitted_bins += plane.valid ? 1 : 0;
    if (decisions.verdicts[b] != detail::BinVerdict::kGround) continue;
    ++summary.ground_bins;
    if (decisions.reference[b] == 0 || !plane.valid) continue;
    if (plane.mean.head<2>().squaredNorm() >= kRangeSq) continue;
    ++summary.road_plane_bins;
    const double w = plane.fitted_points;
    normal_sum += w * plane.normal.cast<double>();
    mean_sum += w * plane.mean.cast<double>();
    weight_sum += w;
  }
  if (weight_sum > 0.0 && normal_sum.norm() > 0.0) {
    const Eigen::Vector3d n = normal_sum.normalized();
    const double d = -n.dot(mean_sum / weight_sum);
    summary.road_plane_found = true;
    summary.road_plane = Eigen::Vector4d(n.x(), n.y(), n.z(), d).cast<float>();
  }
  return summary;
}

}  // namespace

GroundSegmentation SegmentGroundRegionwise(const PointCloud& cloud, const Indices& subset,
                                           const RegionGroundParams& params,
                                           RegionGroundSummary* summary) {
  params.Validate();
  const detail::ConcentricZoneGrid grid(params);
  thread_local Workspace workspace;
  detail::BinnedPoints& binned = workspace.binned;
  binned.Fill(grid, cloud, subset);
  const detail::BinDecisions decisions = detail::DecideBins(grid, binned, params);
  if (summary != nullptr) *summary = Summarize(decisions);

  // The points of ground bins near or below their plane are ground (points far below are
  // reflections, which must not reach clustering either); so are those of the other bins near
  // or below the plane they borrowed from a neighbour.
  std::vector<std::uint8_t>& is_ground = workspace.is_ground;
  is_ground.assign(subset.size(), 0);
  const float limit = params.plane_distance_m;
  for (std::uint32_t b = 0; b < grid.BinCount(); ++b) {
    const bool own = decisions.verdicts[b] == detail::BinVerdict::kGround;
    if (!own && !decisions.borrowed_planes[b].valid) continue;
    const detail::BinPlane& plane = own ? decisions.planes[b] : decisions.borrowed_planes[b];
    const detail::BinPlane& upper = decisions.upper_planes[b];
    if (own && upper.valid) {
      // Near or below either plane: one pass over the bin for both.
      for (std::uint32_t i = binned.begin[b]; i < binned.begin[b + 1]; ++i) {
        const bool lower_ground = plane.Distance(binned.x[i], binned.y[i], binned.z[i]) < limit;
        const bool upper_ground = upper.Distance(binned.x[i], binned.y[i], binned.z[i]) < limit;
        is_ground[binned.position[i]] = lower_ground || upper_ground ? 1 : 0;
      }
      continue;
    }
    for (std::uint32_t i = binned.begin[b]; i < binned.begin[b + 1]; ++i) {
      is_ground[binned.position[i]] =
          plane.Distance(binned.x[i], binned.y[i], binned.z[i]) < limit ? 1 : 0;
    }
  }

  std::size_t ground_count = 0;
  for (const auto g : is_ground) ground_count += g;
  // Branch-free partition: every index is written to both outputs, and only the cursor of its
  // side moves on (one spare slot at each end, dropped afterwards).
  GroundSegmentation out;
  out.ground.resize(ground_count + 1);
  out.non_ground.resize(subset.size() - ground_count + 1);
  std::uint32_t* ground = out.ground.data();
  std::uint32_t* other = out.non_ground.data();
  for (std::size_t k = 0; k < subset.size(); ++k) {
    const std::uint32_t index = subset[k];
    const std::size_t g = is_ground[k];
    *ground = index;
    *other = index;
    ground += g;
    other += 1 - g;
  }
  out.ground.pop_back();
  out.non_ground.pop_back();
  return out;
}

}  // namespace lidarclust
