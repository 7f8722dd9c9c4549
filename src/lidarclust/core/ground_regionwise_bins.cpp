#include "lidarclust/core/ground_regionwise_bins.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "lidarclust/core/ground_regionwise.hpp"

namespace lidarclust::detail {
namespace {

float CosDeg(float deg) { return std::cos(deg * std::numbers::pi_v<float> / 180.0F); }

/// How far a bin's ground may lie from the level under the sensor: max_rise_m plus the grade
/// over the bin's middle range, metres.
float HeightAllowance(const ZoneBin& bin, const RegionGroundParams& params) {
  const float range_m = 0.5F * (bin.range_begin_m + bin.range_end_m);
  return params.max_rise_m + params.max_grade * range_m;
}

/// Height of a plane at horizontal position (x, y), metres.
float PlaneZ(const BinPlane& plane, float x, float y) {
  return -(plane.normal.x() * x + plane.normal.y() * y + plane.offset) / plane.normal.z();
}

/// The verdict on a plane by its own shape and height (uprightness, flatness,
/// height relative to the sensor: Patchwork's ground likelihood estimation, sec. III-D).
BinVerdict ShapeVerdict(const BinPlane& plane, const ZoneBin& bin, const RegionGroundParams& params,
                        float min_normal_z) {
  if (!plane.valid) return BinVerdict::kNoPlane;
  if (plane.normal.z() < min_normal_z) return BinVerdict::kTooSteep;
  if (plane.eigenvalues.x() > params.max_flatness_m2) return BinVerdict::kTooRough;
  if (std::fabs(plane.mean.z() + params.sensor_height_m) > HeightAllowance(bin, params)) {
    return BinVerdict::kTooHigh;
  }
  return BinVerdict::kGround;
}

/// True when bin b holds points but no ground: an obstacle (or anything else) that hides the
/// ground behind it.
bool Obstructs(BinVerdict verdict) {
  return verdict != BinVerdict::kGround && verdict != BinVerdict::kTooFewPoints;
}

/// True when the plane of bin b continues the reference ground of the nearest ring inwards
/// that has any, looked up at three azimuths of the bin: its mean point (where the plane is
/// best supported) lies within max_step_m of the reference plane read on its own outer edge,
/// plus the grade over the distance between them. Across bins that hold points but no ground
/// (a car, a hedge) the grade gets no credit: what lies behind them, higher than a step, is
/// their top, not a road rising unseen. True as well when no ring inwards has reference
/// ground, unless `level_without_reference`: then the plane must meet the level of the
/// ground under the vehicle the same way.
bool MeetsInnerGround(const ConcentricZoneGrid& grid, const BinDecisions& decisions,
                      std::uint32_t b, const RegionGroundParams& params, float max_step_m,
                      bool level_without_reference) {
  const ZoneBin& bin = grid.Bin(b);
  const Eigen::Vector3f& mean = decisions.planes[b].mean;
  const float width = bin.azimuth_end_rad - bin.azimuth_begin_rad;
  const std::array<float, 3> azimuths = {FastAzimuth(mean.y(), mean.x()),
                                         bin.azimuth_begin_rad + 0.1F * width,
                                         bin.azimuth_begin_rad + 0.9F * width};
  const float own_depth_m = std::hypot(mean.x(), mean.y()) - bin.range_begin_m;
  std::array<bool, 3> blocked = {false, false, false};
  for (std::uint32_t ring = bin.global_ring; ring-- > 0;) {
    bool found = false;
    for (std::size_t k = 0; k < azimuths.size(); ++k) {
      const std::uint32_t inner = grid.BinAt(ring, azimuths[k]);
      if (decisions.reference[inner] == 0) {
        blocked[k] = blocked[k] || Obstructs(decisions.verdicts[inner]);
        continue;
      }
      found = true;
      const ZoneBin& inner_bin = grid.Bin(inner);
      const float edge_azimuth =
          std::clamp(azimuths[k], inner_bin.azimuth_begin_rad, inner_bin.azimuth_end_rad);
      const float ex = inner_bin.range_end_m * std::cos(edge_azimuth);
      const float ey = inner_bin.range_end_m * std::sin(edge_azimuth);
      const float step_m = std::fabs(mean.z() - PlaneZ(decisions.planes[inner], ex, ey));
      const float run_m = blocked[k] ? own_depth_m : std::hypot(mean.x() - ex, mean.y() - ey);
      if (step_m <= max_step_m + params.max_grade * run_m) return true;
    }
    if (found) return false;
  }
  if (!level_without_reference) return true;
  // No reference inwards: the ground under the vehicle (-sensor_height_m at min_range_m) is.
  const bool any_blocked = blocked[0] || blocked[1] || blocked[2];
  const float run_m =
      any_blocked ? own_depth_m : std::hypot(mean.x(), mean.y()) - params.min_range_m;
  return std::fabs(mean.z() + params.sensor_height_m) <=
         max_step_m + params.max_grade * std::max(run_m, 0.0F);
}

/// The normal of the nearest reference ground inwards at the bin's middle azimuth (vertical
/// when there is none): the orientation a single laser ring in bin b most likely has.
Eigen::Vector3f InnerReferenceNormal(const ConcentricZoneGrid& grid, const BinDecisions& decisions,
                                     std::uint32_t b) {
  const ZoneBin& bin = grid.Bin(b);
  const float azimuth = 0.5F * (bin.azimuth_begin_rad + bin.azimuth_end_rad);
  for (std::uint32_t ring = bin.global_ring; ring-- > 0;) {
    const std::uint32_t inner = grid.BinAt(ring, azimuth);
    if (decisions.reference[inner] != 0) return decisions.planes[inner].normal;
  }
  return Eigen::Vector3f::UnitZ();
}

/// Median height above `plane` of the lowest min(n, seed_lowest_points) points of a bin
/// (points more than noise_below_ground_m under it ignored as reflections); NaN when none is
/// left.
float LowestMedianAbove(const BinPlane& plane, const float* x, const float* y, const float* z,
                        std::size_t n, const RegionGroundParams& params, FitScratch& scratch) {
  const float floor = -params.noise_below_ground_m;
  const BinPlane local = plane;  // a copy no store can alias, so that the pass vectorises
  return LowestMedian(
      n, [&](std::size_t i) { return local.Distance(x[i], y[i], z[i]); },
      [&](std::size_t, float h) { return h >= floor; }, params.seed_lowest_points, scratch.heights);
}

/// For bin b, which is not ground: the plane of the flat reference bin next to it (the nearest
/// reference inwards within two rings, the ring outwards, the sectors either side) that runs
/// closest to the bin's own lowest points, if within plane_distance_m of them; else invalid.
BinPlane BorrowNeighbourPlane(const ConcentricZoneGrid& grid, const BinnedPoints& binned,
                              const BinDecisions& decisions, std::uint32_t b,
                              const RegionGroundParams& params, FitScratch& scratch) {
  const ZoneBin& bin = grid.Bin(b);
  const float width = bin.azimuth_end_rad - bin.azimuth_begin_rad;
  const float middle = bin.azimuth_begin_rad + 0.5F * width;
  std::array<std::uint32_t, 6> candidates{};
  std::size_t count = 0;
  const auto add = [&](std::uint32_t c) {
    if (c == b || decisions.reference[c] == 0) return;
    if (std::find(candidates.begin(), candidates.begin() + count, c) ==
        candidates.begin() + count) {
      candidates[count++] = c;
    }
  };
  for (std::uint32_t step = 1; step <= 2 && step <= bin.global_ring; ++step) {
    add(grid.BinAt(bin.global_ring - step, middle));
  }
  if (bin.global_ring + 1 < grid.RingCount()) add(grid.BinAt(bin.global_ring + 1, middle));
  const float before = bin.azimuth_begin_rad - 0.5F * width;
  const float after = bin.azimuth_end_rad + 0.5F * width;
  add(grid.BinAt(bin.global_ring, before < 0.0F ? before + kTwoPi : before));
  add(grid.BinAt(bin.global_ring, after >= kTwoPi ? after - kTwoPi : after));

  const std::uint32_t first = binned.begin[b];
  const std::uint32_t n = binned.begin[b + 1] - first;
  BinPlane best;
  float best_gap = params.plane_distance_m;
  for (std::size_t k = 0; k < count; ++k) {
    const BinPlane& plane = decisions.planes[candidates[k]];
    const float gap =
        std::fabs(LowestMedianAbove(plane, binned.x.data() + first, binned.y.data() + first,
                                    binned.z.data() + first, n, params, scratch));
    if (gap <= best_gap) {  // false for NaN
      best_gap = gap;
      best = plane;
    }
  }
  return best;
}

}  // namespace

BinDecisions DecideBins(const ConcentricZoneGrid& grid, const BinnedPoints& binned,
                        const RegionGroundParams& params) {
  const std::uint32_t bin_count = grid.BinCount();
  BinDecisions out;
  out.planes.resize(bin_count);
  out.verdicts.assign(bin_count, BinVerdict::kTooFewPoints);
  out.reference.assign(bin_count, 0);
  out.upper_planes.resize(bin_count);
  out.borrowed_planes.resize(bin_count);
  const float min_normal_z = CosDeg(params.max_slope_deg);
  const float min_reference_normal_z = CosDeg(params.max_reference_slope_deg);
  BinFitSettings fit;
  fit.seed_lowest_points = params.seed_lowest_points;
  fit.seed_margin_m = params.seed_margin_m;
  fit.fit_iterations = params.fit_iterations;
  fit.plane_distance_m = params.plane_distance_m;
  fit.min_planarity = params.min_planarity;
  FitScratch scratch;
  // Bins are numbered ring by ring outwards, so the rings inwards are decided first.
  for (std::uint32_t b = 0; b < bin_count; ++b) {
    const std::uint32_t first = binned.begin[b];
    const std::uint32_t n = binned.begin[b + 1] - first;
    if (n < params.min_bin_points) continue;
    const ZoneBin& bin = grid.Bin(b);
    fit.seed_floor_z_m =
        -params.sensor_height_m - params.noise_below_ground_m - HeightAllowance(bin, params);
    fit.line_prior_normal = InnerReferenceNormal(grid, out, b);
    out.planes[b] = FitBinPlane(binned.x.data() + first, binned.y.data() + first,
                                binned.z.data() + first, n, fit, scratch);
    BinVerdict verdict = ShapeVerdict(out.planes[b], bin, params, min_normal_z);
    if (verdict == BinVerdict::kGround &&
        !MeetsInnerGround(grid, out, b, params, params.max_step_m, false)) {
      verdict = BinVerdict::kStep;
    }
    // A rough plane (grass, a bin shared with the foot of an object) is ground only when it is
    // level and continues the reference ground inwards closely.
    const BinPlane& plane = out.planes[b];
    if (verdict == BinVerdict::kTooRough && plane.eigenvalues.x() <= params.max_rough_flatness_m2 &&
        plane.normal.z() >= min_reference_normal_z &&
        std::fabs(plane.mean.z() + params.sensor_height_m) <= HeightAllowance(bin, params) &&
        MeetsInnerGround(grid, out, b, params, params.max_rough_step_m, true)) {
      verdict = BinVerdict::kGround;
    }
    out.verdicts[b] = verdict;
    if (verdict != BinVerdict::kGround) continue;
    if (plane.normal.z() >= min_reference_normal_z &&
        plane.eigenvalues.x() <= params.max_flatness_m2) {
      out.reference[b] = 1;
    }
    if (params.max_curb_height_m > 0.0F) {
      BinPlane upper =
          FitUpperPlane(binned.x.data() + first, binned.y.data() + first, binned.z.data() + first,
                        n, out.planes[b], params.max_curb_height_m, fit, scratch);
      upper.valid = upper.valid && upper.fitted_points >= params.min_bin_points &&
                    upper.normal.z() >= min_reference_normal_z &&
                    upper.eigenvalues.x() <= params.max_flatness_m2 &&
                    upper.eigenvalues.y() >= params.min_planarity * upper.eigenvalues.z() &&
                    out.planes[b].Distance(upper.mean.x(), upper.mean.y(), upper.mean.z()) <=
                        params.max_curb_height_m;
      out.upper_planes[b] = upper;
    }
  }
  if (!params.borrow_neighbour_ground) return out;
  // Second pass, once every reference is known (so the ring outwards counts too); borrowed
  // planes are never lent on.
  for (std::uint32_t b = 0; b < bin_count; ++b) {
    if (out.verdicts[b] == BinVerdict::kGround || binned.begin[b + 1] == binned.begin[b]) continue;
    out.borrowed_planes[b] = BorrowNeighbourPlane(grid, binned, out, b, params, scratch);
  }
  return out;
}

}  // namespace lidarclust::detail
