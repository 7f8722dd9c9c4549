#pragma once
/// The files `lidarclust run` writes for one scan: `<frame>.pred`, `clusters.csv`,
/// `clusters.json`, `metrics.json`, `clusters.ply` and `clusters.pcd` (points with colour and
/// label), each written whole or not at all.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lidarclust/io/loaded_cloud.hpp"
#include "lidarclust/pipeline/pipeline.hpp"

namespace lidarclust {

/// Where the scan came from, for the reports.
struct RunInput {
  /// The scan file.
  std::filesystem::path path;
  /// Frame name: the file's stem (e.g. "000008").
  std::string frame;
};

/// The labels of every point of the file (dropped non-finite points are kUnassigned).
[[nodiscard]] Labels LabelsForFile(const io::LoadedCloud& loaded, const Labels& labels);

/// The cluster table as CSV: id, points, distance, centroid, axis-aligned and oriented boxes.
[[nodiscard]] std::string ClustersCsv(const PipelineResult& result);
/// One cluster as JSON: id, points, distance_m, centroid_m, aabb {min_m, max_m} and obb
/// {center_m, size_m, yaw_rad} (metres, radians).
[[nodiscard]] nlohmann::json ClusterJson(const ClusterInfo& cluster);
/// The cluster table as JSON (metres, radians).
[[nodiscard]] nlohmann::json ClustersJson(const PipelineResult& result);
/// Indices, point counts after each stage, milliseconds per stage and the config used.
[[nodiscard]] nlohmann::json MetricsJson(const RunInput& input, const io::LoadedCloud& loaded,
                                         const PipelineResult& result,
                                         const PipelineConfig& config);

/// Writes all outputs into `dir` (created if missing) and returns the paths written. If any
/// write fails, the files this call already wrote are removed and the error propagates.
std::vector<std::filesystem::path> WriteRunOutputs(const std::filesystem::path& dir,
                                                   const RunInput& input,
                                                   const io::LoadedCloud& loaded,
                                                   const PipelineResult& result,
                                                   const PipelineConfig& config);

}  // namespace lidarclust
