#pragma once
/// A cloud's points sorted into the bins of a concentric zone grid, for the per-bin fits.

#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "lidarclust/core/ground_regionwise_grid.hpp"
#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust::detail {

/// std::allocator, except that value-initialisation (resize) leaves the elements uninitialised:
/// the arrays below are written whole on every fill, and zeroing megabytes of them first, as
/// std::vector's resize does, costs a pass of its own. (std::allocator_traits rebinds it by
/// its template argument: C++20's std::allocator has no rebind member to hide.)
template <typename T>
struct UninitializedAllocator : std::allocator<T> {
  UninitializedAllocator() = default;
  template <typename U>
  explicit UninitializedAllocator(const UninitializedAllocator<U>& /*other*/) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// A std::vector whose resize does not zero the new elements.
template <typename T>
using UninitializedVector = std::vector<T, UninitializedAllocator<T>>;

/// A subset of a cloud sorted by bin (a counting sort, so points keep their subset order inside
/// a bin), as parallel float arrays that the per-bin plane fits read contiguously.
struct BinnedPoints {
  /// Coordinates, metres, in bin order.
  UninitializedVector<float> x, y, z;
  /// For each sorted point, its position in the subset.
  UninitializedVector<std::uint32_t> position;
  /// Points of bin b are [begin[b], begin[b + 1]); BinCount() + 1 entries.
  std::vector<std::uint32_t> begin;

  /// Sorts the subset's points into the grid's bins, leaving out points outside the grid or
  /// with a non-finite coordinate (std::invalid_argument for a subset index outside the
  /// cloud). The arrays keep their storage, so refilling scan after scan allocates nothing once
  /// the largest scan has been seen (fresh pages cost more than the sort itself).
  void Fill(const ConcentricZoneGrid& grid, const PointCloud& cloud, const Indices& subset);

 private:
  UninitializedVector<std::uint32_t> bin_of_;
  // The subset's coordinates in subset order (read once from the cloud).
  UninitializedVector<float> gathered_x_, gathered_y_, gathered_z_;
};

/// The subset's points sorted into the grid's bins (BinnedPoints::Fill into new storage).
[[nodiscard]] BinnedPoints BinPoints(const ConcentricZoneGrid& grid, const PointCloud& cloud,
                                     const Indices& subset);

}  // namespace lidarclust::detail
