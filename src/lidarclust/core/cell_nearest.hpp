#pragma once
/// The nearest-point scans of the searches that give points to the nearest cluster (ground
/// remnants, fragment adoption): one cell of a CellGrid, or a buffer of a few cells' points.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/core/voxel_hash.hpp"

namespace lidarclust::detail {

/// Updates (best_sq, best) with the points of cell `c` closer to `p` than sqrt(radius_sq):
/// nearest first, a tie to the smaller cloud index. best is a cloud index.
inline void ScanCellForNearest(const CellGrid& grid, std::uint32_t c, const Point3f& p,
                               float radius_sq, float& best_sq, std::uint32_t& best) {
  for (std::uint32_t j = grid.cell_begin[c]; j < grid.cell_begin[c + 1]; ++j) {
    const float ex = grid.x[j] - p.x();
    const float ey = grid.y[j] - p.y();
    const float ez = grid.z[j] - p.z();
    const float d_sq = ex * ex + ey * ey + ez * ez;
    const std::uint32_t q = grid.cloud_index[j];
    if (d_sq < radius_sq && (d_sq < best_sq || (d_sq == best_sq && q < best))) {
      best_sq = d_sq;
      best = q;
    }
  }
}

// GCC turns a short copy loop into a memcpy call per array (about five points per call here:
// slower than the loop, measured); this keeps the loop. (Clang has no such option.)
#if defined(__GNUC__) && !defined(__clang__)
#define LIDARCLUST_COPY_AS_LOOP [[gnu::optimize("no-tree-loop-distribute-patterns")]]
#else
#define LIDARCLUST_COPY_AS_LOOP
#endif

/// The points of a few cells of a CellGrid side by side, for the nearest of them to each of many
/// query points near those cells: the distances to every buffered point in one loop the
/// compiler vectorises (the same float arithmetic as ScanCellForNearest), instead of a cell by
/// cell search per query.
class NearestBuffer {
 public:
  /// No point closer than the radius.
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  /// A buffer for up to `capacity` points (its storage allocated once, left uninitialised).
  explicit NearestBuffer(std::size_t capacity)
      : x_(std::make_unique_for_overwrite<float[]>(capacity + kLanes)),
        y_(std::make_unique_for_overwrite<float[]>(capacity + kLanes)),
        z_(std::make_unique_for_overwrite<float[]>(capacity + kLanes)),
        index_(std::make_unique_for_overwrite<std::uint32_t[]>(capacity + kLanes)),
        d_sq_bits_(std::make_unique_for_overwrite<std::int32_t[]>(capacity + kLanes)) {}

  /// Empties the buffer.
  void Clear() { size_ = 0; }

  /// Appends the sorted points begin .. end - 1 of `grid` (at most the capacity in all).
  LIDARCLUST_COPY_AS_LOOP void Append(const CellGrid& grid, std::uint32_t begin,
                                      std::uint32_t end) {
    for (std::uint32_t j = begin; j < end; ++j, ++size_) {
      x_[size_] = grid.x[j];
      y_[size_] = grid.y[j];
      z_[size_] = grid.z[j];
      index_[size_] = grid.cloud_index[j];
    }
  }

  /// The cloud index of the buffered point nearest to `p` and closer than sqrt(radius_sq) (a
  /// tie to the smaller cloud index), or kNone. The buffered points and `p` are finite, so
  /// every squared distance is a float >= +0 (or +inf), ordered like its bits as an integer.
  [[nodiscard]] std::uint32_t Nearest(const Point3f& p, float radius_sq) {
    // Padded to whole vectors with points at infinity (their distance +inf, never within the
    // radius), so that no scalar remainder loop runs.
    const std::size_t n = (size_ + kLanes - 1) / kLanes * kLanes;
    for (std::size_t t = 0; t + 1 < kLanes; ++t) {  // kLanes - 1 slots, whatever the size
      x_[size_ + t] = std::numeric_limits<float>::infinity();
      y_[size_ + t] = 0.0F;
      z_[size_ + t] = 0.0F;
      index_[size_ + t] = kNone;
    }
    const float px = p.x();
    const float py = p.y();
    const float pz = p.z();
    std::int32_t least = std::bit_cast<std::int32_t>(std::numeric_limits<float>::infinity());
    for (std::size_t j = 0; j < n; ++j) {
      const float ex = x_[j] - px;
      const float ey = y_[j] - py;
      const float ez = z_[j] - pz;
      const float d_sq = ex * ex + ey * ey + ez * ez;
      const auto bits = std::bit_cast<std::int32_t>(d_sq);
      d_sq_bits_[j] = bits;
      least = bits < least ? bits : least;
    }
    if (!(std::bit_cast<float>(least) < radius_sq)) return kNone;
    // The smallest index among the nearest (written without a branch, so that it vectorises).
    std::uint32_t best = kNone;
    for (std::size_t j = 0; j < n; ++j) {
      const std::uint32_t other = d_sq_bits_[j] == least ? 0U : kNone;
      const std::uint32_t tied = index_[j] | other;
      best = tied < best ? tied : best;
    }
    return best;
  }

 private:
  static constexpr std::size_t kLanes = 4;  // floats per SSE vector

  std::unique_ptr<float[]> x_;
  std::unique_ptr<float[]> y_;
  std::unique_ptr<float[]> z_;
  std::unique_ptr<std::uint32_t[]> index_;
  std::unique_ptr<std::int32_t[]> d_sq_bits_;  // scratch: the squared distances of the last query
  std::size_t size_ = 0;
};

}  // namespace lidarclust::detail
