#include "lidarclust/core/ground_regionwise_binned.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace lidarclust::detail {

void BinnedPoints::Fill(const ConcentricZoneGrid& grid, const PointCloud& cloud,
                        const Indices& subset) {
  const std::size_t n = subset.size();
  const std::uint32_t bin_count = grid.BinCount();
  // The bin of every point first (the counting sort's key), block by block: the polar
  // coordinates of a block in one branch-free loop that vectorises, then the bins. The points
  // outside the grid go to a last, extra bin (bin_count), so that neither the count nor the
  // placement below branches on them; the arrays are cut before it at the end.
  bin_of_.resize(n);
  gathered_x_.resize(n);
  gathered_y_.resize(n);
  gathered_z_.resize(n);
  begin.assign(bin_count + 3, 0U);
  const std::size_t cloud_size = cloud.size();
  const Point3f* points = cloud.points.data();
  constexpr std::size_t kBlock = 256;
  std::array<float, kBlock> range_sq{};
  std::array<float, kBlock> azimuth{};
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t m = std::min(kBlock, n - start);
    float* bx = gathered_x_.data() + start;
    float* by = gathered_y_.data() + start;
    float* bz = gathered_z_.data() + start;
    for (std::size_t j = 0; j < m; ++j) {
      const std::uint32_t index = subset[start + j];
      if (index >= cloud_size) {
        throw std::invalid_argument("subset: index " + std::to_string(index) +
                                    " is outside the cloud of " + std::to_string(cloud_size) +
                                    " points");
      }
      const Point3f& p = points[index];
      bx[j] = p.x();
      by[j] = p.y();
      bz[j] = p.z();
    }
    for (std::size_t j = 0; j < m; ++j) {
      // z - z is 0 for a finite z and NaN otherwise, so a non-finite z gives a NaN range,
      // which no bin takes (a NaN must not reach a plane fit).
      range_sq[j] = bx[j] * bx[j] + by[j] * by[j] + (bz[j] - bz[j]);
      azimuth[j] = FastAzimuth(by[j], bx[j]);
    }
    std::uint32_t* bins = bin_of_.data() + start;
    for (std::size_t j = 0; j < m; ++j) {
      // kNoBin, the largest value, becomes the extra bin.
      const std::uint32_t bin = std::min(grid.BinOfPolar(range_sq[j], azimuth[j]), bin_count);
      bins[j] = bin;
      // Counted two slots ahead, so that the prefix sum leaves begin[b + 1] at the start of b.
      ++begin[bin + 2];
    }
  }
  for (std::uint32_t b = 2; b < bin_count + 3; ++b) begin[b] += begin[b - 1];
  const std::uint32_t binned = begin[bin_count + 1];  // the start of the extra bin
  x.resize(n);
  y.resize(n);
  z.resize(n);
  position.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t slot = begin[bin_of_[k] + 1]++;
    x[slot] = gathered_x_[k];
    y[slot] = gathered_y_[k];
    z[slot] = gathered_z_[k];
    position[slot] = static_cast<std::uint32_t>(k);
  }
  x.resize(binned);
  y.resize(binned);
  z.resize(binned);
  position.resize(binned);
  begin.resize(bin_count + 1);  // now begin[b] is the start of bin b, begin[bin_count] the end
}

BinnedPoints BinPoints(const ConcentricZoneGrid& grid, const PointCloud& cloud,
                       const Indices& subset) {
  BinnedPoints out;
  out.Fill(grid, cloud, subset);
  return out;
}

}  // namespace lidarclust::detail
