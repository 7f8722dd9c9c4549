#include "report.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace lidarclust::cli {

void PrintRunReport(const RunInput& input, const io::LoadedCloud& loaded,
                    const PipelineResult& result, const PipelineConfig& config,
                    std::size_t table_rows) {
  fmt::print("scan {} : {} points", input.path.string(), loaded.cloud.size());
  if (loaded.dropped_non_finite > 0) {
    fmt::print(" ({} non-finite points dropped)", loaded.dropped_non_finite);
  }
  fmt::print("\n");
  for (const auto& stage : result.stages) {
    fmt::print("  {:<9} {:>8.2f} ms  -> {} {}\n", stage.name, stage.ms, stage.points_out,
               stage.name == "voxel"                                ? "voxels"
               : (stage.name == "boxes" || stage.name == "indices") ? "clusters"
                                                                    : "points");
  }
  fmt::print("  total     {:>8.2f} ms\n", TotalMs(result));
  if (result.plane && result.plane->found) {
    const auto& p = result.plane->plane;
    fmt::print(
        "ground plane {:+.3f} x {:+.3f} y {:+.3f} z {:+.3f} = 0 ({} points, height {:.2f} m)\n",
        p[0], p[1], p[2], p[3], result.ground_points, -p[3] / p[2]);
  } else if (result.regionwise && result.regionwise->road_plane_found) {
    const auto& g = *result.regionwise;
    const auto& p = g.road_plane;
    fmt::print(
        "ground: {} points in {} of {} bins; road plane {:+.3f} x {:+.3f} y {:+.3f} z {:+.3f} = 0 "
        "({} bins within {:.0f} m, sensor {:.2f} m above it)\n",
        result.ground_points, g.ground_bins, g.bins, p[0], p[1], p[2], p[3], g.road_plane_bins,
        RegionGroundSummary::kRoadPlaneRangeM, p[3]);
  } else {
    fmt::print("ground: {} points\n", result.ground_points);
  }
  fmt::print("\n{} clusters\n", result.clusters.size());
  fmt::print("{:>5} {:>7} {:>10}   {:>6} {:>6} {:>6}\n", "id", "points", "distance", "dx", "dy",
             "dz");
  const std::size_t rows =
      table_rows == 0 ? result.clusters.size() : std::min(table_rows, result.clusters.size());
  for (std::size_t i = 0; i < rows; ++i) {
    const auto& c = result.clusters[i];
    const Point3f size = c.aabb.max_m - c.aabb.min_m;
    fmt::print("{:>5} {:>7} {:>8.2f} m   {:>6.2f} {:>6.2f} {:>6.2f}\n", c.id, c.num_points,
               c.distance_m, size.x(), size.y(), size.z());
  }
  if (rows < result.clusters.size()) {
    fmt::print("  ... {} more clusters in clusters.csv (--table-rows 0 prints all)\n",
               result.clusters.size() - rows);
  }
  if (result.indices) {
    const auto& v = *result.indices;
    fmt::print("\nvalidation indices ({}):\n",
               config.indices_standardized ? "standardized" : "metres");
    fmt::print("  Calinski-Harabasz {:>12.3f}  (higher is better)\n", v.calinski_harabasz);
    fmt::print("  Davies-Bouldin    {:>12.4f}  (lower is better)\n", v.davies_bouldin);
    if (v.silhouette)
      fmt::print("  Silhouette        {:>12.4f}  (higher is better)\n", *v.silhouette);
    if (v.dunn) fmt::print("  Dunn              {:>12.5f}  (higher is better)\n", *v.dunn);
    fmt::print("  Variety index     {:>12.4f}  (mean intra-cluster variance, m^2)\n", v.variety);
  } else {
    fmt::print("\nvalidation indices: {}\n", result.indices_note);
  }
}

}  // namespace lidarclust::cli
