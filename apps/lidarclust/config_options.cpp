#include "config_options.hpp"

#include <fmt/format.h>

#include <map>
#include <stdexcept>

#include "lidarclust/io/config_file.hpp"

namespace lidarclust::cli {
namespace {

const std::map<std::string, GroundMethod>& GroundNames() {
  static const std::map<std::string, GroundMethod> names = {
      {"none", GroundMethod::kNone},
      {"ransac", GroundMethod::kRansac},
      {"msac", GroundMethod::kMsac},
      {"regionwise", GroundMethod::kRegionwise},
      {"range-image", GroundMethod::kRangeImage}};
  return names;
}

const std::map<std::string, ClusterMethod>& ClusterNames() {
  static const std::map<std::string, ClusterMethod> names = {
      {"kmeans", ClusterMethod::kKMeans},
      {"euclidean", ClusterMethod::kEuclidean},
      {"dbscan", ClusterMethod::kDbscan},
      {"range-image", ClusterMethod::kRangeImage}};
  return names;
}

template <typename Map>
std::vector<std::string> Keys(const Map& map) {
  std::vector<std::string> keys;
  keys.reserve(map.size());
  for (const auto& [key, value] : map) keys.push_back(key);
  return keys;
}

}  // namespace

void AddConfigOptions(CLI::App& command, ConfigOptions& options) {
  command.add_option("--preset", options.preset, "Settings to start from")
      ->check(CLI::IsMember(PresetNames()))
      ->default_val(options.preset);
  command.add_option("--config", options.config_file, "YAML or JSON file of settings")
      ->check(CLI::ExistingFile);
  command.add_option("--set", options.overrides,
                     "Override one setting, e.g. --set kmeans.num_clusters=50 "
                     "(see `lidarclust config` for every key)");
  command.add_option("--ground", options.ground, "Ground model")
      ->check(CLI::IsMember(Keys(GroundNames())));
  command.add_option("--cluster", options.cluster, "Clustering method")
      ->check(CLI::IsMember(Keys(ClusterNames())));
  command.add_option("-k,--clusters", options.num_clusters, "K-means number of clusters");
  command.add_option("--seed", options.seed, "Random seed (RANSAC, K-means, samples)");
  command.add_option("--min-z", options.min_z_m, "Height crop: keep points above this z (m)");
  command.add_option("--voxel", options.voxel_m, "Voxel grid leaf size (m); enables the grid");
  command.add_option("--tolerance", options.tolerance_m, "Euclidean tolerance / DBSCAN eps (m)");
  command.add_flag("--no-indices", options.no_indices, "Skip the internal validation indices");
  command.add_option("--silhouette-sample", options.silhouette_sample,
                     "Silhouette on a seeded sample of N points (0: exact over all)");
}

PipelineConfig BuildConfig(const ConfigOptions& options) {
  PipelineConfig config = PresetConfig(options.preset);
  if (!options.config_file.empty()) {
    config = ApplyConfigJson(config, io::ReadConfigFile(options.config_file));
  }
  for (const auto& assignment : options.overrides) {
    config = ApplyConfigOverride(config, assignment);
  }
  if (options.ground) config.ground = GroundNames().at(*options.ground);
  if (options.cluster) config.cluster = ClusterNames().at(*options.cluster);
  if (options.num_clusters) config.kmeans.num_clusters = *options.num_clusters;
  if (options.seed) {
    config.kmeans.seed = *options.seed;
    config.plane.seed = *options.seed;
    config.validation.seed = *options.seed;
  }
  if (options.min_z_m) config.roi.min_z_m = *options.min_z_m;
  if (options.voxel_m) {
    config.voxel_enabled = true;
    config.voxel.leaf_size_m = *options.voxel_m;
  }
  if (options.tolerance_m) {
    config.euclidean.tolerance_m = *options.tolerance_m;
    config.dbscan.eps_m = *options.tolerance_m;
  }
  if (options.no_indices) config.indices_enabled = false;
  if (options.silhouette_sample)
    config.validation.silhouette_sample_size = *options.silhouette_sample;
  config.Validate();
  return config;
}

void AddThreadsOption(CLI::App& command, int& threads) {
  command.add_option("--threads", threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->default_val(0);
}

}  // namespace lidarclust::cli
