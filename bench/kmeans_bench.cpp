// K-means and validation-index timings on a real KITTI crop, to put beside
// bench/references/sklearn_kmeans.py (same points, same crop, same standardisation).
//
//   build/bench/kmeans_bench [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
//   LIDARCLUST_BENCH_SCAN=/path/to/scan.bin build/bench/kmeans_bench   (another scan)
//
// Points: ../shared/data/kitti_object/velodyne/000008.bin, z > -1.2 m and x^2 + y^2 < 18^2 m^2
// (44,278 points), standardised with lidarclust::Standardizer. The argument of each benchmark
// is the TBB thread limit (0: all cores).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <vector>

#include "lidarclust/core/kmeans.hpp"
#include "lidarclust/core/kmeans_init.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/standardize.hpp"
#include "lidarclust/core/validation_indices.hpp"
#include "lidarclust/io/kitti_bin.hpp"

namespace {

using lidarclust::Point3f;

std::filesystem::path ScanPath() {
  if (const char* env = std::getenv("LIDARCLUST_BENCH_SCAN")) return env;
  return std::filesystem::path(LIDARCLUST_SHARED_DATA_DIR) / "kitti_object" / "velodyne" /
         "000008.bin";
}

const std::vector<Point3f>& Points() {
  static const std::vector<Point3f> points = [] {
    const auto loaded = lidarclust::io::ReadKittiBin(ScanPath());
    std::vector<Point3f> crop;
    for (const auto& p : loaded.cloud.points) {
      const double x = p.x(), y = p.y(), z = p.z();
      if (z > -1.2 && x * x + y * y < 18.0 * 18.0) crop.push_back(p);
    }
    return lidarclust::Standardizer::Fit(crop).Transform(crop);
  }();
  return points;
}

std::vector<Eigen::Vector3d> PointsDouble() {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : Points()) out.push_back(p.cast<double>());
  return out;
}

int Threads(const benchmark::State& state) {
  const auto limit = static_cast<int>(state.range(0));
  return limit == 0 ? lidarclust::parallel::DefaultThreads() : limit;
}

lidarclust::KMeansParams Params200(std::uint64_t seed = 0) {
  lidarclust::KMeansParams params;
  params.num_clusters = 200;
  params.seed = seed;
  return params;
}

// Full KMeans (greedy k-means++ then Lloyd), k = 200, n_init = 1: sklearn's
// KMeans(n_clusters=200, random_state=0, n_init=1).
void BM_KMeans200(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& points = Points();
  lidarclust::KMeansResult result;
  for (auto _ : state) {
    result = lidarclust::KMeans(points, Params200());
    benchmark::DoNotOptimize(result.inertia);
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["inertia"] = result.inertia;
  state.counters["iterations"] = result.iterations;
}
BENCHMARK(BM_KMeans200)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The greedy k-means++ initialisation alone (sklearn: kmeans_plusplus).
void BM_KMeansPlusPlus200(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto points = PointsDouble();
  for (auto _ : state) {
    std::mt19937_64 rng(0);
    benchmark::DoNotOptimize(lidarclust::detail::KMeansPlusPlusCenters(points, 200, rng));
  }
}
BENCHMARK(BM_KMeansPlusPlus200)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// Lloyd alone from the k-means++ centres of seed 0.
void BM_Lloyd200FromCenters(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& points = Points();
  std::mt19937_64 rng(0);
  const auto centers = lidarclust::detail::KMeansPlusPlusCenters(PointsDouble(), 200, rng);
  lidarclust::KMeansResult result;
  for (auto _ : state) {
    result = lidarclust::KMeansFromCenters(points, centers, Params200());
    benchmark::DoNotOptimize(result.inertia);
  }
  state.counters["inertia"] = result.inertia;
  state.counters["iterations"] = result.iterations;
}
BENCHMARK(BM_Lloyd200FromCenters)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// Quality beside sklearn's: the median inertia of seeds 0..9 (timed as ten runs).
void BM_KMeans200TenSeeds(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  std::vector<double> inertia(10);
  for (auto _ : state) {
    for (std::uint64_t seed = 0; seed < inertia.size(); ++seed) {
      inertia[seed] = lidarclust::KMeans(Points(), Params200(seed)).inertia;
    }
  }
  std::sort(inertia.begin(), inertia.end());
  state.counters["inertia_min"] = inertia.front();
  state.counters["inertia_median"] = 0.5 * (inertia[4] + inertia[5]);
  state.counters["inertia_max"] = inertia.back();
}
BENCHMARK(BM_KMeans200TenSeeds)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// The labels the index benchmarks score: KMeans k = 200, seed 0, on the same points.
const lidarclust::Labels& Labels200() {
  static const lidarclust::Labels labels = lidarclust::KMeans(Points(), Params200()).labels;
  return labels;
}

// Exact silhouette over all points (sklearn: silhouette_score(x, labels)).
void BM_SilhouetteExact(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& labels = Labels200();
  double value = 0.0;
  for (auto _ : state) value = lidarclust::Silhouette(Points(), labels);
  state.counters["silhouette"] = value;
}
BENCHMARK(BM_SilhouetteExact)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// Every index: CH, DB, exact silhouette, Dunn, Variety.
void BM_AllIndices(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& labels = Labels200();
  lidarclust::ValidationIndices value;
  for (auto _ : state) {
    value = lidarclust::ComputeValidationIndices(Points(), labels, lidarclust::ValidationParams{});
  }
  state.counters["calinski_harabasz"] = value.calinski_harabasz;
  state.counters["davies_bouldin"] = value.davies_bouldin;
  state.counters["dunn"] = value.dunn.value_or(0.0);
  state.counters["variety"] = value.variety;
}
BENCHMARK(BM_AllIndices)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// CH, DB, Dunn and Variety (no silhouette): sklearn's CH and DB take tens of ms here.
void BM_IndicesWithoutSilhouette(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& labels = Labels200();
  lidarclust::ValidationParams params;
  params.silhouette = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lidarclust::ComputeValidationIndices(Points(), labels, params));
  }
}
BENCHMARK(BM_IndicesWithoutSilhouette)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The silhouette on a 5,000-point sample (sklearn: silhouette_score(..., sample_size=5000)).
void BM_SilhouetteSample5000(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& labels = Labels200();
  double value = 0.0;
  for (auto _ : state) value = lidarclust::Silhouette(Points(), labels, 5000, 0);
  state.counters["silhouette"] = value;
}
BENCHMARK(BM_SilhouetteSample5000)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The Dunn index of two clusters (each half of the scan, split at the median x): the worst
// case for the diameter search, two large clusters.
void BM_DunnTwoHalves(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  std::vector<float> xs;
  for (const auto& p : Points()) xs.push_back(p.x());
  std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
  const float median = xs[xs.size() / 2];
  lidarclust::Labels labels;
  for (const auto& p : Points()) labels.push_back(p.x() < median ? 0 : 1);
  double value = 0.0;
  for (auto _ : state) value = lidarclust::DunnIndex(Points(), labels);
  state.counters["dunn"] = value;
}
BENCHMARK(BM_DunnTwoHalves)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The Dunn index alone (exact).
void BM_Dunn(benchmark::State& state) {
  const lidarclust::parallel::ThreadLimit limit(Threads(state));
  const auto& labels = Labels200();
  double value = 0.0;
  for (auto _ : state) value = lidarclust::DunnIndex(Points(), labels);
  state.counters["dunn"] = value;
}
BENCHMARK(BM_Dunn)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
