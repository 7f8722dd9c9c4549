#pragma once
/// The nearest-point scans of the searches that give points to the nearest cluster (ground
/// remnants, fragment adoption): one cell of a CellGrid, or a buffer of a few cells' points.

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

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

/// The points of a few cells of a CellGrid side by side, for the nearest of them to each of many
/// query points near those cells: the distances to every buffered point in one loop the
/// compiler vectorises (the same float arithmetic as ScanCellForNearest), instead of a cell by
/// cell search per query.
class NearestBuffer {
 public:
  /// No point closer than the radius.
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  /// Empties the buffer (its storage is kept).
  void Clear() {
    x_.clear();
    y_.clear();
    z_.clear();
    index_.clear();
  }

  /// Appends the sorted points begin .. end - 1 of `grid`.
  void Append(const CellGrid& grid, std::uint32_t begin, std::uint32_t end) {
    x_.insert(x_.end(), grid.x.begin() + begin, grid.x.begin() + end);
    y_.insert(y_.end(), grid.y.begin() + begin, grid.y.begin() + end);
    z_.insert(z_.end(), grid.z.begin() + begin, grid.z.begin() + end);
    index_.insert(index_.end(), grid.cloud_index.begin() + begin, grid.cloud_index.begin() + end);
  }

  /// The cloud index of the buffered point nearest to `p` and closer than sqrt(radius_sq) (a
  /// tie to the smaller cloud index), or kNone. The buffered points and `p` are finite, so
  /// every squared distance is a float >= +0 (or +inf), ordered like its bits as an integer.
  [[nodiscard]] std::uint32_t Nearest(const Point3f& p, float radius_sq) {
    const std::size_t n = x_.size();
    if (d_sq_bits_.size() < n) d_sq_bits_.resize(n);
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
  std::vector<float> x_;
  std::vector<float> y_;
  std::vector<float> z_;
  Indices index_;
  std::vector<std::int32_t> d_sq_bits_;  // scratch: the squared distances of the last query
};

}  // namespace lidarclust::detail
