#include "lidarclust/core/ground_regionwise.hpp"

#include <algorithm>
#include <array>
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

/// Marks the points of bin b less than `limit` above `plane` (or below it), or, with
/// kTwoPlanes, above either plane, as ground (1) in `is_ground` (by subset position); returns
/// how many. The distances of a block go in one loop that vectorises (the plane's
/// coefficients in locals, the marks as 32-bit words, so no store can alias them), then a
/// plain loop scatters the marks.
template <bool kTwoPlanes>
std::size_t LabelBin(const detail::BinnedPoints& binned, std::uint32_t b,
                     const detail::BinPlane& plane, const detail::BinPlane& upper, float limit,
                     std::uint8_t* is_ground) {
  const float ax = plane.normal.x();
  const float ay = plane.normal.y();
  const float az = plane.normal.z();
  const float ad = plane.offset;
  const float bx = upper.normal.x();
  const float by = upper.normal.y();
  const float bz = upper.normal.z();
  const float bd = upper.offset;
  constexpr std::uint32_t kBlock = 256;
  std::array<std::uint32_t, kBlock> mark{};
  std::size_t count = 0;
  const std::uint32_t last = binned.begin[b + 1];
  for (std::uint32_t start = binned.begin[b]; start < last; start += kBlock) {
    const std::uint32_t m = std::min(kBlock, last - start);
    const float* x = binned.x.data() + start;
    const float* y = binned.y.data() + start;
    const float* z = binned.z.data() + start;
    std::uint32_t marked = 0;
    for (std::uint32_t j = 0; j < m; ++j) {
      // The same sums, in the same order, as BinPlane::Distance.
      std::uint32_t g = ax * x[j] + ay * y[j] + az * z[j] + ad < limit ? 1U : 0U;
      if constexpr (kTwoPlanes) g |= bx * x[j] + by * y[j] + bz * z[j] + bd < limit ? 1U : 0U;
      mark[j] = g;
      marked += g;
    }
    const std::uint32_t* position = binned.position.data() + start;
    for (std::uint32_t j = 0; j < m; ++j)
      is_ground[position[j]] = static_cast<std::uint8_t>(mark[j]);
    count += marked;
  }
  return count;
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
  std::size_t ground_count = 0;
  for (std::uint32_t b = 0; b < grid.BinCount(); ++b) {
    const bool own = decisions.verdicts[b] == detail::BinVerdict::kGround;
    if (!own && !decisions.borrowed_planes[b].valid) continue;
    const detail::BinPlane& plane = own ? decisions.planes[b] : decisions.borrowed_planes[b];
    const detail::BinPlane& upper = decisions.upper_planes[b];
    ground_count += own && upper.valid
                        ? LabelBin<true>(binned, b, plane, upper, limit, is_ground.data())
                        : LabelBin<false>(binned, b, plane, upper, limit, is_ground.data());
  }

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
