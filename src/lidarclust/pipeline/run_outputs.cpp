#include "lidarclust/pipeline/run_outputs.hpp"

#include <fmt/format.h>

#include <cmath>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/io/pred.hpp"
#include "lidarclust/pipeline/palette.hpp"

namespace lidarclust {
namespace {

nlohmann::json Vec(const Point3f& p) { return {p.x(), p.y(), p.z()}; }

/// NaN and Inf are not JSON: they are written as null.
nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

Labels LabelsForFile(const io::LoadedCloud& loaded, const Labels& labels) {
  const std::size_t file_points = loaded.cloud.size() + loaded.dropped_non_finite;
  Labels out(file_points, kUnassigned);
  for (std::size_t i = 0; i < labels.size(); ++i) out[loaded.file_index[i]] = labels[i];
  return out;
}

std::string ClustersCsv(const PipelineResult& result) {
  std::string csv =
      "id,points,distance_m,centroid_x_m,centroid_y_m,centroid_z_m,"
      "aabb_min_x_m,aabb_min_y_m,aabb_min_z_m,aabb_max_x_m,aabb_max_y_m,aabb_max_z_m,"
      "obb_center_x_m,obb_center_y_m,obb_center_z_m,obb_length_m,obb_width_m,obb_height_m,"
      "obb_yaw_rad\n";
  for (const auto& c : result.clusters) {
    csv += fmt::format(
        "{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},"
        "{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f}\n",
        c.id, c.num_points, c.distance_m, c.centroid_m.x(), c.centroid_m.y(), c.centroid_m.z(),
        c.aabb.min_m.x(), c.aabb.min_m.y(), c.aabb.min_m.z(), c.aabb.max_m.x(), c.aabb.max_m.y(),
        c.aabb.max_m.z(), c.obb.center_m.x(), c.obb.center_m.y(), c.obb.center_m.z(),
        c.obb.size_m.x(), c.obb.size_m.y(), c.obb.size_m.z(), c.obb.yaw_rad);
  }
  return csv;
}

nlohmann::json ClusterJson(const ClusterInfo& c) {
  return {{"id", c.id},
          {"points", c.num_points},
          {"distance_m", c.distance_m},
          {"centroid_m", Vec(c.centroid_m)},
          {"aabb", {{"min_m", Vec(c.aabb.min_m)}, {"max_m", Vec(c.aabb.max_m)}}},
          {"obb",
           {{"center_m", Vec(c.obb.center_m)},
            {"size_m", Vec(c.obb.size_m)},
            {"yaw_rad", c.obb.yaw_rad}}}};
}

nlohmann::json ClustersJson(const PipelineResult& result) {
  nlohmann::json clusters = nlohmann::json::array();
  for (const auto& c : result.clusters) clusters.push_back(ClusterJson(c));
  return {{"clusters", clusters}};
}

nlohmann::json MetricsJson(const RunInput& input, const io::LoadedCloud& loaded,
                           const PipelineResult& result, const PipelineConfig& config) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : result.stages) {
    stages.push_back(
        {{"name", s.name}, {"ms", s.ms}, {"cpu_ms", s.cpu_ms}, {"points_out", s.points_out}});
  }
  std::size_t unassigned = 0;
  for (const auto label : result.labels) unassigned += label == kUnassigned ? 1 : 0;
  nlohmann::json j = {{"frame", input.frame},
                      {"input",
                       {{"path", input.path.string()},
                        {"points_in_file", loaded.cloud.size() + loaded.dropped_non_finite},
                        {"dropped_non_finite", loaded.dropped_non_finite}}},
                      {"stages", stages},
                      {"total_ms", TotalMs(result)},
                      {"points", {{"ground", result.ground_points}, {"unassigned", unassigned}}},
                      {"clusters", result.clusters.size()},
                      {"config", ConfigToJson(config)}};
  if (result.plane && result.plane->found) {
    const auto& p = result.plane->plane;
    j["ground_plane"] = {{"coefficients", {p[0], p[1], p[2], p[3]}},
                         {"inliers", result.plane->inliers.size()},
                         {"iterations", result.plane->iterations},
                         {"source", "plane fit"}};
  }
  if (result.regionwise) {
    const RegionGroundSummary& g = *result.regionwise;
    nlohmann::json model = {{"bins", g.bins},
                            {"fitted_bins", g.fitted_bins},
                            {"ground_bins", g.ground_bins},
                            {"road_plane_bins", g.road_plane_bins},
                            {"road_plane_range_m", RegionGroundSummary::kRoadPlaneRangeM}};
    if (g.road_plane_found) {
      const auto& p = g.road_plane;
      model["sensor_height_m"] = p[3];
      j["ground_plane"] = {{"coefficients", {p[0], p[1], p[2], p[3]}},
                           {"inliers", result.ground_points},
                           {"source", "regionwise road plane"}};
    }
    j["ground_model"] = {{"regionwise", model}};
  }
  if (result.kmeans_inertia) j["kmeans_inertia"] = *result.kmeans_inertia;
  if (result.indices) {
    const auto& v = *result.indices;
    j["indices"] = {{"space", config.indices_standardized ? "standardized" : "metres"},
                    {"calinski_harabasz", Number(v.calinski_harabasz)},
                    {"davies_bouldin", Number(v.davies_bouldin)},
                    {"silhouette", v.silhouette ? Number(*v.silhouette) : nlohmann::json(nullptr)},
                    {"dunn", v.dunn ? Number(*v.dunn) : nlohmann::json(nullptr)},
                    {"variety", Number(v.variety)}};
  } else {
    j["indices"] = {{"note", result.indices_note}};
  }
  return j;
}

std::vector<std::filesystem::path> WriteRunOutputs(const std::filesystem::path& dir,
                                                   const RunInput& input,
                                                   const io::LoadedCloud& loaded,
                                                   const PipelineResult& result,
                                                   const PipelineConfig& config) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  try {
    const auto pred = dir / (input.frame + ".pred");
    io::WritePred(pred, LabelsForFile(loaded, result.labels));
    written.push_back(pred);
    const auto csv = dir / "clusters.csv";
    io::WriteTextAtomically(csv, ClustersCsv(result));
    written.push_back(csv);
    const auto json = dir / "clusters.json";
    io::WriteTextAtomically(json, ClustersJson(result).dump(2) + "\n");
    written.push_back(json);
    const auto metrics = dir / "metrics.json";
    io::WriteTextAtomically(metrics, MetricsJson(input, loaded, result, config).dump(2) + "\n");
    written.push_back(metrics);
    const auto ply = dir / "clusters.ply";
    std::vector<io::Rgb8> colors;
    colors.reserve(result.labels.size());
    for (const auto label : result.labels) {
      const Rgb c = ClusterColor(label);
      colors.push_back({c[0], c[1], c[2]});
    }
    io::CloudWriteOptions options;
    options.labels = result.labels;
    options.colors = colors;
    io::WriteCloud(ply, loaded.cloud, options);
    written.push_back(ply);
    const auto pcd = dir / "clusters.pcd";  // the same, for PCL's pcl_viewer and Open3D
    io::WriteCloud(pcd, loaded.cloud, options);
    written.push_back(pcd);
  } catch (...) {
    std::error_code ignored;
    for (const auto& path : written) std::filesystem::remove(path, ignored);
    throw;
  }
  return written;
}

}  // namespace lidarclust
