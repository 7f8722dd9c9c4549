#pragma once
/// A cloud's points sorted into the bins of a concentric zone grid, for the per-bin fits.

#include <cstdint>
#include <vector>

#include "lidarclust/core/ground_regionwise_grid.hpp"
#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust::detail {

/// A subset of a cloud sorted by bin (a counting sort, so points keep their subset order inside
/// a bin), as parallel float arrays that the per-bin plane fits read contiguously.
struct BinnedPoints {
  /// Coordinates, metres, in bin order.
  std::vector<float> x, y, z;
  /// For each sorted point, its position in the subset.
  std::vector<std::uint32_t> position;
  /// Points of bin b are [begin[b], begin[b + 1]); BinCount() + 1 entries.
  std::vector<std::uint32_t> begin;

  /// Sorts the subset's points into the grid's bins, leaving out points outside the grid or
  /// with a non-finite coordinate (std::invalid_argument for a subset index outside the
  /// cloud). The arrays keep their storage, so refilling scan after scan allocates nothing once
  /// the largest scan has been seen (fresh pages cost more than the sort itself).
  void Fill(const ConcentricZoneGrid& grid, const PointCloud& cloud, const Indices& subset);

 private:
  std::vector<std::uint32_t> bin_of_;
  // The subset's coordinates in subset order (read once from the cloud).
  std::vector<float> gathered_x_, gathered_y_, gathered_z_;
};

/// The subset's points sorted into the grid's bins (BinnedPoints::Fill into new storage).
[[nodiscard]] BinnedPoints BinPoints(const ConcentricZoneGrid& grid, const PointCloud& cloud,
                                     const Indices& subset);

}  // namespace lidarclust::detail
