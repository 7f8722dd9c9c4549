// Determinism: every clustering method and both presets give byte-identical outputs (labels,
// clusters.csv, clusters.json, metrics.json without its timing fields, validation indices) on a
// real KITTI scan for 1, 2 and 8 TBB threads and when run again with the same seed.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/pipeline/config.hpp"
#include "lidarclust/pipeline/pipeline.hpp"
#include "lidarclust/pipeline/run_outputs.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

const std::filesystem::path& Scan() {
  static const std::filesystem::path path =
      testing::SampleDir() / "kitti" / "velodyne" / "000008.bin";
  return path;
}

/// Everything the pipeline writes for a scan, timing fields removed.
struct Outputs {
  Labels labels;
  std::string csv;
  std::string json;
  std::string metrics;
  bool operator==(const Outputs&) const = default;
};

/// Runs `fn` with exactly `threads` threads (a global limit and a scope of that size).
template <typename Fn>
auto WithThreads(int threads, Fn fn) {
  const parallel::ThreadLimit limit(threads);
  return parallel::WithThreads(threads, [&] {
    EXPECT_EQ(parallel::MaxThreads(), threads);
    return fn();
  });
}

Outputs RunOnce(const io::LoadedCloud& loaded, const PipelineConfig& config) {
  const PipelineResult result = RunPipeline(loaded.cloud, config);
  nlohmann::json metrics = MetricsJson({Scan(), "000008"}, loaded, result, config);
  for (auto& stage : metrics.at("stages")) {
    stage.erase("ms");
    stage.erase("cpu_ms");
  }
  metrics.erase("total_ms");
  return {result.labels, ClustersCsv(result), ClustersJson(result).dump(1), metrics.dump(1)};
}

struct Case {
  std::string name;
  PipelineConfig config;
};

std::vector<Case> Cases() {
  std::vector<Case> cases = {{"default", PresetConfig("default")},
                             {"study", PresetConfig("study")}};
  PipelineConfig base = PresetConfig("default");
  base.validation.silhouette_sample_size = 5000;
  base.outliers_enabled = true;
  base.density_enabled = true;

  PipelineConfig kmeans_pp = base;
  kmeans_pp.cluster = ClusterMethod::kKMeans;
  kmeans_pp.standardize = true;
  kmeans_pp.kmeans.num_clusters = 60;
  kmeans_pp.kmeans.init = KMeansInit::kKMeansPlusPlus;
  kmeans_pp.kmeans.n_init = 2;
  kmeans_pp.kmeans.seed = 11;
  cases.push_back({"kmeans++", kmeans_pp});
  PipelineConfig kmeans_random = kmeans_pp;
  kmeans_random.kmeans.init = KMeansInit::kRandom;
  cases.push_back({"kmeans-random", kmeans_random});

  PipelineConfig euclidean = base;
  euclidean.cluster = ClusterMethod::kEuclidean;
  euclidean.euclidean.tolerance_growth_per_m = 0.0F;
  euclidean.euclidean.tolerance_m = 0.5F;
  cases.push_back({"euclidean", euclidean});
  PipelineConfig euclidean_voxel = euclidean;
  euclidean_voxel.voxel_enabled = true;
  euclidean_voxel.voxel.leaf_size_m = 0.1F;
  euclidean_voxel.ground = GroundMethod::kMsac;
  cases.push_back({"voxel+msac+euclidean", euclidean_voxel});

  PipelineConfig dbscan = base;
  dbscan.cluster = ClusterMethod::kDbscan;
  dbscan.dbscan.eps_m = 0.5F;
  cases.push_back({"dbscan", dbscan});

  PipelineConfig range_image = base;
  range_image.ground = GroundMethod::kRangeImage;
  range_image.cluster = ClusterMethod::kRangeImage;
  cases.push_back({"range-image", range_image});
  PipelineConfig ransac = base;
  ransac.ground = GroundMethod::kRansac;
  cases.push_back({"ransac+euclidean", ransac});
  return cases;
}

TEST(Determinism, EveryMethodIdenticalForOneTwoAndEightThreadsAndAcrossRuns) {
  const io::LoadedCloud loaded = io::ReadKittiBin(Scan());
  ASSERT_GT(loaded.cloud.size(), 100000U);
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    c.config.Validate();
    const Outputs reference = WithThreads(1, [&] { return RunOnce(loaded, c.config); });
    // A method that found nothing would be trivially deterministic.
    std::size_t clustered = 0;
    for (const auto label : reference.labels) clustered += label >= 0 ? 1 : 0;
    EXPECT_GT(clustered, 1000U);
    EXPECT_NE(reference.metrics.find("\"calinski_harabasz\""), std::string::npos);
    for (const int threads : {2, 8, 1, 8}) {
      const Outputs again = WithThreads(threads, [&] { return RunOnce(loaded, c.config); });
      EXPECT_TRUE(again.labels == reference.labels) << threads << " threads";
      EXPECT_EQ(again.csv, reference.csv) << threads << " threads";
      EXPECT_EQ(again.json, reference.json) << threads << " threads";
      EXPECT_EQ(again.metrics, reference.metrics) << threads << " threads";
    }
  }
}

TEST(Determinism, ADifferentSeedChangesTheKMeansResult) {
  // The comparison above can fail: the seed reaches the outputs.
  const io::LoadedCloud loaded = io::ReadKittiBin(Scan());
  PipelineConfig config = PresetConfig("study");
  config.indices_enabled = false;
  const Outputs a = RunOnce(loaded, config);
  config.kmeans.seed += 1;
  const Outputs b = RunOnce(loaded, config);
  EXPECT_NE(a.labels, b.labels);
  EXPECT_NE(a.csv, b.csv);
}

}  // namespace
}  // namespace lidarclust
