#pragma once
/// SSE2 loads of a Point3f's coordinates, for the vectorised loops over clusters' points.

#include <emmintrin.h>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust::detail {

/// (x, y, 0, 0) of a point, from its first 8 bytes by an unaligned load. (A Point3f is three
/// 4-byte floats: _mm_load_sd through a double pointer would be a misaligned double access,
/// which UBSan reports.)
[[nodiscard]] inline __m128 LoadXy(const Point3f& p) {
  return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p.data())));
}

}  // namespace lidarclust::detail
