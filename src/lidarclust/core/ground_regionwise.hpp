#pragma once
/// Region-wise ground model for real terrain (sloped roads, curbs, sidewalks), after Patchwork
/// (Lim et al., RA-L 2021) and Patchwork++ (Lee et al., IROS 2022): a concentric zone grid,
/// one PCA plane per bin fitted from its lowest points (R-GPF), accepted by uprightness,
/// flatness, height relative to the sensor and continuity with the accepted ground nearer the
/// sensor (no credit for a rise hidden behind an obstacle, so car roofs are never ground), and a
/// second plane per ground bin for a sidewalk beyond a curb. Single scan, no temporal state.

#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>

#include "lidarclust/core/ground.hpp"
#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust {

/// Settings of SegmentGroundRegionwise. Defaults: Velodyne HDL-64E on KITTI's car.
struct RegionGroundParams {
  /// Height of the sensor origin above the ground under the vehicle, metres (KITTI: 1.73).
  float sensor_height_m = 1.73F;
  /// Points nearer than this horizontal range are never ground (the ego vehicle), metres.
  float min_range_m = 2.7F;
  /// Points at or beyond this horizontal range are never ground (too sparse to fit), metres.
  float max_range_m = 80.0F;
  /// Inner range of zones 1, 2 and 3 (zone 0 starts at min_range_m), metres, increasing.
  std::array<float, 3> zone_start_m = {12.3625F, 22.025F, 41.35F};
  /// Rings per zone, nearest zone first (rings of a zone share its width).
  std::array<std::uint32_t, 4> zone_rings = {2, 4, 4, 4};
  /// Azimuth sectors per zone, nearest zone first (at most 262144 bins over all zones).
  std::array<std::uint32_t, 4> zone_sectors = {16, 32, 54, 32};
  /// Bins with fewer points get no plane of their own, points.
  std::uint32_t min_bin_points = 10;
  /// Lowest points whose median sets a bin's seed height, points.
  std::uint32_t seed_lowest_points = 20;
  /// Seeds are the points at most this far above the seed height, metres.
  float seed_margin_m = 0.125F;
  /// Points more than this far below the expected ground (-sensor_height_m) are reflection
  /// noise, ignored for seeds, metres.
  float noise_below_ground_m = 1.0F;
  /// Plane fits per bin: one on the seeds, then refits on the points near the last plane.
  std::uint32_t fit_iterations = 3;
  /// A point of an accepted bin at most this far above its plane (or below it) is ground, metres.
  float plane_distance_m = 0.125F;
  /// Steepest accepted plane, degrees from horizontal (uprightness).
  float max_slope_deg = 20.0F;
  /// Planes steeper than this (up to max_slope_deg: embankments, ramps) are ground when they
  /// meet flatter ground nearer the sensor, but are never the reference of bins farther out,
  /// degrees from horizontal.
  float max_reference_slope_deg = 10.0F;
  /// Largest accepted variance of the fitted points along the normal (flatness), m^2.
  float max_flatness_m2 = 0.003F;
  /// Rougher planes, up to this variance, are ground when level (max_reference_slope_deg) and
  /// within max_rough_step_m of the ground inwards, m^2.
  float max_rough_flatness_m2 = 0.01F;
  /// Largest step from the ground inwards of a rough plane, metres.
  float max_rough_step_m = 0.1F;
  /// Below this ratio of the middle to the largest eigenvalue the fitted points lie along a line
  /// (one laser ring), which leaves the plane's roll free: the plane through the line nearest
  /// to the orientation of the ground inwards is taken.
  float min_planarity = 0.01F;
  /// A plane may rise this far above the expected ground at the sensor, metres...
  float max_rise_m = 0.5F;
  /// ... plus this much per metre of range (the steepest road grade accepted, as a ratio).
  float max_grade = 0.1F;
  /// Largest height step between neighbouring ground bins (curbs pass, car roofs do not), m.
  float max_step_m = 0.4F;
  /// A second plane in a ground bin, at most this far above its first (a sidewalk beyond a curb
  /// inside the bin), is ground as well; 0 disables the second plane, metres.
  float max_curb_height_m = 0.2F;
  /// A bin that is not ground (a car or a bush takes most of it) borrows the plane of a flat
  /// reference bin next to it (inwards, outwards or either side in its ring) when that plane
  /// runs through the bin's own lowest points (their median within plane_distance_m of it):
  /// then its points near or below that plane are ground. Without it, the road around a car
  /// in the same bin stays in the cloud and joins the car's cluster.
  bool borrow_neighbour_ground = true;

  /// Settings for a sensor by name: "HDL-64E" (KITTI), "VLP-16", "VLP-32". Set sensor_height_m
  /// to the mounting height afterwards when it is not KITTI's. Throws std::invalid_argument
  /// listing the known names for any other name.
  [[nodiscard]] static RegionGroundParams ForSensor(std::string_view name);
  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// What the region-wise model found in one scan, for reports (metrics.json, `lidarclust run`).
struct RegionGroundSummary {
  /// Bins of the concentric zone grid.
  std::uint32_t bins = 0;
  /// Bins with a fitted plane.
  std::uint32_t fitted_bins = 0;
  /// Bins accepted as ground.
  std::uint32_t ground_bins = 0;
  /// Ground bins flat enough to be a reference whose mean lies within kRoadPlaneRangeM of the
  /// sensor (horizontally): the bins the road plane is made of.
  std::uint32_t road_plane_bins = 0;
  /// False when no bin qualified for the road plane.
  bool road_plane_found = false;
  /// The overall road plane near the sensor (n.x, n.y, n.z, d): |n| = 1, n.z > 0, n.p + d = 0,
  /// n the fitted-point-weighted mean of those bins' normals, through their weighted mean
  /// point. d is the sensor origin's height above that plane, metres.
  Eigen::Vector4f road_plane = Eigen::Vector4f::Zero();

  /// Horizontal range of the bins the road plane is made of, metres.
  static constexpr float kRoadPlaneRangeM = 20.0F;
};

/// Splits the subset (increasing indices into cloud) into ground and non-ground. Points with a
/// non-finite coordinate or outside [min_range_m, max_range_m) are non-ground; points under an
/// accepted plane (reflections) are ground, so that clustering never sees them. Deterministic;
/// keeps per-thread scratch storage for the largest subset seen (21 bytes a point) between
/// calls. Throws std::invalid_argument for invalid params or a subset index outside the cloud.
/// When `summary` is given, it is filled in as well.
[[nodiscard]] GroundSegmentation SegmentGroundRegionwise(const PointCloud& cloud,
                                                         const Indices& subset,
                                                         const RegionGroundParams& params,
                                                         RegionGroundSummary* summary = nullptr);

}  // namespace lidarclust
