// The exact silhouette: every distance between the labelled points, in float (the precision of
// the points), summed in blocks of float partial sums flushed into double, four query points at
// a time against the contiguous points of each cluster. SIMD with SSE2 (any x86-64), AVX when
// the build enables it (LIDARCLUST_NATIVE), a scalar loop otherwise; each gives the same result
// for every thread count (sums per point are sequential), not bit-identical across the three.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/validation_indices_detail.hpp"

#if defined(__AVX__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lidarclust::detail {
namespace {

// Distances summed in float before each flush into double (bounds the float rounding).
constexpr std::size_t kBlock = 256;
// Query points handled together (they share the loads of the other points).
constexpr std::size_t kQueries = 4;

struct Coordinates {
  std::vector<float> x, y, z;
};

// sums[q] += sum over j in [begin, end) of |p_j - query_q|, for kQueries queries.
void AddDistanceSums(const Coordinates& c, std::size_t begin, std::size_t end,
                     const float (&qx)[kQueries], const float (&qy)[kQueries],
                     const float (&qz)[kQueries], double* sums) {
  for (std::size_t block = begin; block < end; block += kBlock) {
    const std::size_t block_end = std::min(end, block + kBlock);
    std::size_t j = block;
#if defined(__AVX__)
    __m256 acc[kQueries];
    __m256 vx[kQueries], vy[kQueries], vz[kQueries];
    for (std::size_t q = 0; q < kQueries; ++q) {
      acc[q] = _mm256_setzero_ps();
      vx[q] = _mm256_set1_ps(qx[q]);
      vy[q] = _mm256_set1_ps(qy[q]);
      vz[q] = _mm256_set1_ps(qz[q]);
    }
    for (; j + 8 <= block_end; j += 8) {
      const __m256 px = _mm256_loadu_ps(c.x.data() + j);
      const __m256 py = _mm256_loadu_ps(c.y.data() + j);
      const __m256 pz = _mm256_loadu_ps(c.z.data() + j);
      for (std::size_t q = 0; q < kQueries; ++q) {
        const __m256 dx = _mm256_sub_ps(px, vx[q]);
        const __m256 dy = _mm256_sub_ps(py, vy[q]);
        const __m256 dz = _mm256_sub_ps(pz, vz[q]);
        const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)),
                                        _mm256_mul_ps(dz, dz));
        acc[q] = _mm256_add_ps(acc[q], _mm256_sqrt_ps(d2));
      }
    }
    for (std::size_t q = 0; q < kQueries; ++q) {
      alignas(32) float lanes[8];
      _mm256_store_ps(lanes, acc[q]);
      double sum = 0.0;
      for (const float lane : lanes) sum += static_cast<double>(lane);
      sums[q] += sum;
    }
#elif defined(__SSE2__)
    __m128 acc[kQueries];
    __m128 vx[kQueries], vy[kQueries], vz[kQueries];
    for (std::size_t q = 0; q < kQueries; ++q) {
      acc[q] = _mm_setzero_ps();
      vx[q] = _mm_set1_ps(qx[q]);
      vy[q] = _mm_set1_ps(qy[q]);
      vz[q] = _mm_set1_ps(qz[q]);
    }
    for (; j + 4 <= block_end; j += 4) {
      const __m128 px = _mm_loadu_ps(c.x.data() + j);
      const __m128 py = _mm_loadu_ps(c.y.data() + j);
      const __m128 pz = _mm_loadu_ps(c.z.data() + j);
      for (std::size_t q = 0; q < kQueries; ++q) {
        const __m128 dx = _mm_sub_ps(px, vx[q]);
        const __m128 dy = _mm_sub_ps(py, vy[q]);
        const __m128 dz = _mm_sub_ps(pz, vz[q]);
        const __m128 d2 =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
        acc[q] = _mm_add_ps(acc[q], _mm_sqrt_ps(d2));
      }
    }
    for (std::size_t q = 0; q < kQueries; ++q) {
      alignas(16) float lanes[4];
      _mm_store_ps(lanes, acc[q]);
      sums[q] += (static_cast<double>(lanes[0]) + static_cast<double>(lanes[1])) +
                 (static_cast<double>(lanes[2]) + static_cast<double>(lanes[3]));
    }
#endif
    for (; j < block_end; ++j) {
      for (std::size_t q = 0; q < kQueries; ++q) {
        const float dx = c.x[j] - qx[q];
        const float dy = c.y[j] - qy[q];
        const float dz = c.z[j] - qz[q];
        sums[q] += static_cast<double>(std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
  }
}

}  // namespace

double SilhouetteOfGroups(const GroupedPoints& groups) {
  RequireTwoToNMinusOneClusters(groups, "the silhouette");
  const std::size_t n = groups.points.size();
  const std::size_t k = groups.NumClusters();
  Coordinates coords;
  coords.x.resize(n);
  coords.y.resize(n);
  coords.z.resize(n);
  std::vector<std::size_t> cluster_of(n);
  for (std::size_t c = 0; c < k; ++c) {
    for (std::size_t i = groups.start[c]; i < groups.start[c + 1]; ++i) cluster_of[i] = c;
  }
  for (std::size_t i = 0; i < n; ++i) {
    coords.x[i] = static_cast<float>(groups.points[i].x());
    coords.y[i] = static_cast<float>(groups.points[i].y());
    coords.z[i] = static_cast<float>(groups.points[i].z());
  }
  std::vector<double> silhouette(n, 0.0);
  const std::size_t num_quads = (n + kQueries - 1) / kQueries;
  parallel::ParallelFor(0, num_quads, 1, [&](std::size_t quads_begin, std::size_t quads_end) {
    std::vector<double> sums(k * kQueries);
    for (std::size_t quad = quads_begin; quad != quads_end; ++quad) {
      const std::size_t first = quad * kQueries;
      const std::size_t count = std::min(kQueries, n - first);
      float qx[kQueries], qy[kQueries], qz[kQueries];
      for (std::size_t q = 0; q < kQueries; ++q) {
        const std::size_t i = first + std::min(q, count - 1);  // a short last quad repeats
        qx[q] = coords.x[i];
        qy[q] = coords.y[i];
        qz[q] = coords.z[i];
      }
      std::fill(sums.begin(), sums.end(), 0.0);
      for (std::size_t c = 0; c < k; ++c) {
        AddDistanceSums(coords, groups.start[c], groups.start[c + 1], qx, qy, qz,
                        sums.data() + c * kQueries);
      }
      for (std::size_t q = 0; q < count; ++q) {
        const std::size_t i = first + q;
        const std::size_t own = cluster_of[i];
        const std::size_t own_size = groups.start[own + 1] - groups.start[own];
        if (own_size == 1) continue;  // s = 0 for a point alone in its cluster
        const double a = sums[own * kQueries + q] / static_cast<double>(own_size - 1);
        double b = std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < k; ++c) {
          if (c == own) continue;
          const auto size = static_cast<double>(groups.start[c + 1] - groups.start[c]);
          b = std::min(b, sums[c * kQueries + q] / size);
        }
        const double scale = std::max(a, b);
        silhouette[i] = scale > 0.0 ? (b - a) / scale : 0.0;
      }
    }
  });
  double total = 0.0;
  for (const double s : silhouette) total += s;
  return total / static_cast<double>(n);
}

}  // namespace lidarclust::detail
