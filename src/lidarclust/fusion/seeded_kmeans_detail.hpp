#pragma once
/// Helpers shared by the files of SeededKMeans (not part of the public interface).

#include <cstdint>
#include <vector>

#include "lidarclust/fusion/seeded_kmeans.hpp"

namespace lidarclust::fusion::detail {

/// Per box, the frustum points (positions in Frustums::points) it holds, increasing.
[[nodiscard]] std::vector<std::vector<std::uint32_t>> BoxMembers(const Frustums& frustums);

/// The upper median of the values (reorders them); values must not be empty.
[[nodiscard]] float Median(std::vector<float>& values);

/// Validates the params and that the frustums match the detections and the cloud.
void CheckInputs(const PointCloud& cloud, const Frustums& frustums,
                 const std::vector<Detection>& detections, const SeededKMeansParams& params);

}  // namespace lidarclust::fusion::detail
