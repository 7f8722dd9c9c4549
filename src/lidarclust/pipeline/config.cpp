#include "lidarclust/pipeline/config.hpp"

#include <stdexcept>

#include "lidarclust/pipeline/config_json.hpp"

namespace lidarclust {

// Every setting's JSON key, once per struct (the field names of the structs).
template <typename V>
void Visit(V& v, RoiParams& p) {
  v("box_min_m", p.box_min_m);
  v("box_max_m", p.box_max_m);
  v("min_range_m", p.min_range_m);
  v("max_range_m", p.max_range_m);
  v("min_z_m", p.min_z_m);
}
template <typename V>
void Visit(V& v, VoxelGridParams& p) {
  v("leaf_size_m", p.leaf_size_m);
}
template <typename V>
void Visit(V& v, PlaneFitParams& p) {
  v("distance_threshold_m", p.distance_threshold_m);
  v("max_iterations", p.max_iterations);
  v("max_tilt_deg", p.max_tilt_deg);
  v("probability", p.probability);
  v("refit", p.refit);
  v("seed", p.seed);
  v("max_score_points", p.max_score_points);
}
template <typename V>
void Visit(V& v, RegionGroundParams& p) {
  v("sensor_height_m", p.sensor_height_m);
  v("min_range_m", p.min_range_m);
  v("max_range_m", p.max_range_m);
  v("zone_start_m", p.zone_start_m);
  v("zone_rings", p.zone_rings);
  v("zone_sectors", p.zone_sectors);
  v("min_bin_points", p.min_bin_points);
  v("seed_lowest_points", p.seed_lowest_points);
  v("seed_margin_m", p.seed_margin_m);
  v("noise_below_ground_m", p.noise_below_ground_m);
  v("fit_iterations", p.fit_iterations);
  v("plane_distance_m", p.plane_distance_m);
  v("max_slope_deg", p.max_slope_deg);
  v("max_flatness_m2", p.max_flatness_m2);
  v("min_planarity", p.min_planarity);
  v("max_rise_m", p.max_rise_m);
  v("max_grade", p.max_grade);
  v("max_step_m", p.max_step_m);
  v("borrow_neighbour_ground", p.borrow_neighbour_ground);
}
template <typename V>
void Visit(V& v, RangeImageParams& p) {
  v("sensor", p.sensor);
  v("ring_source", p.ring_source);
  v("sensor_origin_m", p.sensor_origin_m);
  v("ring_break_jump_deg", p.ring_break_jump_deg);
  v("min_ring_share", p.min_ring_share);
}
template <typename V>
void Visit(V& v, RangeImageGroundParams& p) {
  v("image", p.image);
  v("sensor_height_m", p.sensor_height_m);
  v("smoothing_window", p.smoothing_window);
  v("max_seed_angle_deg", p.max_seed_angle_deg);
  v("max_seed_height_m", p.max_seed_height_m);
  v("max_angle_step_deg", p.max_angle_step_deg);
  v("max_ground_angle_deg", p.max_ground_angle_deg);
  v("max_range_jump_ratio", p.max_range_jump_ratio);
  v("max_gap_pixels", p.max_gap_pixels);
  v("shared_pixel_max_dz_m", p.shared_pixel_max_dz_m);
}
template <typename V>
void Visit(V& v, KMeansParams& p) {
  v("num_clusters", p.num_clusters);
  v("init", p.init);
  v("n_init", p.n_init);
  v("max_iterations", p.max_iterations);
  v("tolerance", p.tolerance);
  v("seed", p.seed);
}
template <typename V>
void Visit(V& v, EuclideanParams& p) {
  v("tolerance_m", p.tolerance_m);
  v("min_points", p.min_points);
  v("max_points", p.max_points);
  v("tolerance_growth_per_m", p.tolerance_growth_per_m);
}
template <typename V>
void Visit(V& v, DbscanParams& p) {
  v("eps_m", p.eps_m);
  v("min_points", p.min_points);
}
template <typename V>
void Visit(V& v, RangeImageClusteringParams& p) {
  v("image", p.image);
  v("min_beta_deg", p.min_beta_deg);
  v("max_gap_pixels", p.max_gap_pixels);
  v("min_cluster_points", p.min_cluster_points);
  v("max_cluster_points", p.max_cluster_points);
}
template <typename V>
void Visit(V& v, ClusterOutlierParams& p) {
  v("spread_multiple", p.spread_multiple);
  v("min_cluster_points", p.min_cluster_points);
}
template <typename V>
void Visit(V& v, GroundRemnantParams& p) {
  v("radius_m", p.radius_m);
  v("raised_radius_m", p.raised_radius_m);
  v("raised_height_m", p.raised_height_m);
  v("raised_min_range_m", p.raised_min_range_m);
}
template <typename V>
void Visit(V& v, FragmentAdoptionParams& p) {
  v("radius_m", p.radius_m);
  v("radius_growth_per_m", p.radius_growth_per_m);
}
template <typename V>
void Visit(V& v, DensityFilterParams& p) {
  v("drop_percentile", p.drop_percentile);
}
template <typename V>
void Visit(V& v, ValidationParams& p) {
  v("silhouette", p.silhouette);
  v("silhouette_sample_size", p.silhouette_sample_size);
  v("seed", p.seed);
  v("dunn", p.dunn);
}
template <typename V>
void Visit(V& v, PipelineConfig& c) {
  v("roi", c.roi);
  v("voxel_enabled", c.voxel_enabled);
  v("voxel", c.voxel);
  v("ground", c.ground);
  v("plane", c.plane);
  v("regionwise", c.regionwise);
  v("range_image_ground", c.range_image_ground);
  v("cluster", c.cluster);
  v("standardize", c.standardize);
  v("kmeans", c.kmeans);
  v("euclidean", c.euclidean);
  v("dbscan", c.dbscan);
  v("range_image_clusters", c.range_image_clusters);
  v("remnants_enabled", c.remnants_enabled);
  v("remnants", c.remnants);
  v("fragments_enabled", c.fragments_enabled);
  v("fragments", c.fragments);
  v("outliers_enabled", c.outliers_enabled);
  v("outliers", c.outliers);
  v("density_enabled", c.density_enabled);
  v("density", c.density);
  v("indices_enabled", c.indices_enabled);
  v("indices_standardized", c.indices_standardized);
  v("validation", c.validation);
}

inline detail::EnumNames<GroundMethod> Names(detail::EnumTag<GroundMethod> /*tag*/) {
  return {{GroundMethod::kNone, "none"},
          {GroundMethod::kRansac, "ransac"},
          {GroundMethod::kMsac, "msac"},
          {GroundMethod::kRegionwise, "regionwise"},
          {GroundMethod::kRangeImage, "range-image"}};
}
inline detail::EnumNames<ClusterMethod> Names(detail::EnumTag<ClusterMethod> /*tag*/) {
  return {{ClusterMethod::kKMeans, "kmeans"},
          {ClusterMethod::kEuclidean, "euclidean"},
          {ClusterMethod::kDbscan, "dbscan"},
          {ClusterMethod::kRangeImage, "range-image"}};
}
inline detail::EnumNames<KMeansInit> Names(detail::EnumTag<KMeansInit> /*tag*/) {
  return {{KMeansInit::kKMeansPlusPlus, "k-means++"}, {KMeansInit::kRandom, "random"}};
}
inline detail::EnumNames<RingSource> Names(detail::EnumTag<RingSource> /*tag*/) {
  return {{RingSource::kAuto, "auto"},
          {RingSource::kPointOrder, "point-order"},
          {RingSource::kElevation, "elevation"}};
}

void PipelineConfig::Validate() const {
  roi.Validate();
  if (voxel_enabled) voxel.Validate();
  switch (ground) {
    case GroundMethod::kRansac:
    case GroundMethod::kMsac:
      plane.Validate();
      break;
    case GroundMethod::kRegionwise:
      regionwise.Validate();
      break;
    case GroundMethod::kRangeImage:
      range_image_ground.Validate();
      break;
    case GroundMethod::kNone:
      break;
  }
  switch (cluster) {
    case ClusterMethod::kKMeans:
      kmeans.Validate();
      break;
    case ClusterMethod::kEuclidean:
      euclidean.Validate();
      break;
    case ClusterMethod::kDbscan:
      dbscan.Validate();
      break;
    case ClusterMethod::kRangeImage:
      range_image_clusters.Validate();
      break;
  }
  if (remnants_enabled) remnants.Validate();
  if (fragments_enabled) fragments.Validate();
  if (outliers_enabled) outliers.Validate();
  if (density_enabled) density.Validate();
}

std::vector<std::string> PresetNames() { return {"default", "study"}; }

PipelineConfig PresetConfig(std::string_view name) {
  PipelineConfig config;
  if (name == "study") {
    // The KITTI K-means study: height crop above z = -1.2 m, plane ground removal, standardised
    // x, y, z, K-means with 200 clusters (fixed seed), outliers and the sparsest 1 % dropped.
    config.roi.min_z_m = -1.2F;
    config.ground = GroundMethod::kMsac;
    config.cluster = ClusterMethod::kKMeans;
    config.standardize = true;
    config.kmeans.num_clusters = 200;
    config.outliers_enabled = true;
    config.density_enabled = true;
    return config;
  }
  if (name == "default") {
    // The combination that measured best (issue 4; tuned on KITTI object frames 0-9, checked on
    // frames 10-19, SemanticKITTI 00 frames 0-1 and Argoverse): region-wise ground with a
    // 0.15 m plane band, Euclidean clusters whose tolerance grows with range, no height crop,
    // no outlier or density filter (both cut real objects), silhouette on a fixed sample; the
    // ground points within 0.2 m of a cluster (tyres, sills in the ground band) given back to it,
    // and within 0.35 m those 0.12 m or more above the lowest ground around them and 10 m or more
    // away (a far car's lowest ring, 0.2-0.3 m below its last clustered one); the fragments
    // below the minimum cluster size (a roof ring cut off by the windows) given to the nearest
    // cluster within 1.5 times the clustering tolerance. Both tuned on KITTI 0-9 and
    // SemanticKITTI 000000, checked on the other frames.
    config.ground = GroundMethod::kRegionwise;
    config.regionwise.plane_distance_m = 0.15F;
    config.cluster = ClusterMethod::kEuclidean;
    config.standardize = false;
    config.euclidean.tolerance_m = 0.3F;
    config.euclidean.tolerance_growth_per_m = 0.015F;
    config.remnants_enabled = true;
    config.remnants.radius_m = 0.2F;
    config.remnants.raised_radius_m = 0.35F;
    config.remnants.raised_height_m = 0.12F;
    config.remnants.raised_min_range_m = 10.0F;
    config.fragments_enabled = true;
    config.fragments.radius_m = 0.45F;
    config.fragments.radius_growth_per_m = 0.0225F;
    config.outliers_enabled = false;
    config.density_enabled = false;
    config.validation.silhouette_sample_size = 10000;
    return config;
  }
  throw std::invalid_argument("unknown preset '" + std::string(name) + "'");
}

nlohmann::json ConfigToJson(const PipelineConfig& config) {
  nlohmann::json j;
  detail::JsonWriter writer(j);
  Visit(writer, const_cast<PipelineConfig&>(config));
  return j;
}

PipelineConfig ApplyConfigJson(const PipelineConfig& base, const nlohmann::json& j) {
  PipelineConfig config = base;
  detail::JsonReader reader(j, "");
  Visit(reader, config);
  reader.CheckAllKeysKnown();
  return config;
}

PipelineConfig ApplyConfigOverride(const PipelineConfig& base, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument("--set expects key=value, got '" + std::string(assignment) + "'");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;  // a bare word: a string
  nlohmann::json patch = value;
  const std::string& rest = key;
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = rest.find('.', start);
    parts.push_back(rest.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) patch = nlohmann::json{{*it, patch}};
  return ApplyConfigJson(base, patch);
}

}  // namespace lidarclust
