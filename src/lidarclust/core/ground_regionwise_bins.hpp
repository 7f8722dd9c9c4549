#pragma once
/// The per-bin decisions of the region-wise ground model: a plane per bin and whether it is
/// ground, with the reason when it is not (exposed for tests and diagnostics).

#include <cstdint>
#include <vector>

#include "lidarclust/core/ground_regionwise_binned.hpp"
#include "lidarclust/core/ground_regionwise_grid.hpp"
#include "lidarclust/core/ground_regionwise_plane.hpp"

namespace lidarclust {
struct RegionGroundParams;
}

namespace lidarclust::detail {

/// Why a bin is or is not ground.
enum class BinVerdict : std::uint8_t {
  kGround,        ///< accepted: its points near or below the plane are ground
  kTooFewPoints,  ///< fewer than min_bin_points points
  kNoPlane,       ///< fewer than three seeds
  kTooSteep,      ///< normal more than max_slope_deg from vertical (walls)
  kTooRough,      ///< variance along the normal above max_flatness_m2 (bushes, clutter)
  kTooHigh,       ///< beyond the height allowance around -sensor_height_m
  kStep,          ///< a step above max_step_m from the ground nearer the sensor (roofs, walls)
};

/// The plane and verdict of every bin of a grid.
struct BinDecisions {
  /// The fitted plane per bin (invalid when none was fitted).
  std::vector<BinPlane> planes;
  /// The verdict per bin.
  std::vector<BinVerdict> verdicts;
  /// 1 where a ground bin is flat enough (max_reference_slope_deg) to judge bins farther out.
  std::vector<std::uint8_t> reference;
  /// The second, higher ground plane of a ground bin (a sidewalk beyond a curb); valid only
  /// where accepted.
  std::vector<BinPlane> upper_planes;
  /// The plane a bin that is not ground borrowed from a reference bin next to it
  /// (RegionGroundParams::borrow_neighbour_ground); valid only where borrowed.
  std::vector<BinPlane> borrowed_planes;
};

/// Fits every bin (R-GPF) and judges it, rings from the sensor outwards.
[[nodiscard]] BinDecisions DecideBins(const ConcentricZoneGrid& grid, const BinnedPoints& binned,
                                      const RegionGroundParams& params);

}  // namespace lidarclust::detail
