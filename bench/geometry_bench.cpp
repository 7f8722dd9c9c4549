// Timings of the geometry stages (ROI, voxel grid, ground plane, nearest neighbours, density
// filter, cluster outliers, stable ids, summaries) on a real KITTI scan.
//
//   build/bench/geometry_bench [--benchmark_repetitions=9 --benchmark_report_aggregates_only]
//
// The scan is kitti_object/velodyne/000008.bin of ../shared/data (about 120k points), or the
// file named by LIDARCLUST_BENCH_SCAN. Stages after the ground plane run on the non-ground
// points; the cluster stages use a proxy labelling (one cluster per occupied 2 m voxel of the
// non-ground points), since clustering itself lives elsewhere. "/threads:N" runs cap TBB.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <nanoflann.hpp>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/core/nearest_neighbors.hpp"
#include "lidarclust/core/outlier_filter.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/core/plane_fit.hpp"
#include "lidarclust/core/radix_sort.hpp"
#include "lidarclust/core/roi.hpp"
#include "lidarclust/core/voxel_grid.hpp"
#include "lidarclust/io/kitti_bin.hpp"

namespace lidarclust {
namespace {

struct Scene {
  PointCloud cloud;
  Indices all;
  Indices non_ground;
  Labels proxy_labels;
};

const Scene& GetScene() {
  static const Scene scene = [] {
    const char* override_path = std::getenv("LIDARCLUST_BENCH_SCAN");
    const std::filesystem::path path = override_path != nullptr
                                           ? std::filesystem::path(override_path)
                                           : std::filesystem::path(LIDARCLUST_SHARED_DATA_DIR) /
                                                 "kitti_object" / "velodyne" / "000008.bin";
    Scene s;
    s.cloud = io::ReadKittiBin(path).cloud;
    s.all = AllIndices(s.cloud.size());
    const PlaneFitResult fit = FitGroundPlane(s.cloud, s.all, PlaneFitParams{});
    s.non_ground = GroundFromPlane(fit, s.all).non_ground;
    const VoxelGrid coarse = VoxelDownsample(s.cloud, s.non_ground, VoxelGridParams{2.0F});
    Labels voxel_ids(coarse.centroids.size());
    for (std::size_t v = 0; v < voxel_ids.size(); ++v) {
      voxel_ids[v] = static_cast<std::int32_t>(v);
    }
    s.proxy_labels = LabelsFromVoxels(coarse, voxel_ids, s.non_ground, s.cloud.size());
    return s;
  }();
  return scene;
}

// Caps the threads at the benchmark's argument (0: no cap).
struct ThreadCap {
  explicit ThreadCap(const benchmark::State& state)
      : limit(static_cast<int>(std::max<std::int64_t>(state.range(0), 0))) {}
  lidarclust::parallel::ThreadLimit limit;
};

void BM_CropToRoi(benchmark::State& state) {
  const Scene& s = GetScene();
  RoiParams params;
  params.box_min_m = {-50.0F, -25.0F, -3.0F};
  params.box_max_m = {50.0F, 25.0F, 3.0F};
  params.min_range_m = 2.5F;
  params.min_z_m = -1.2F;
  std::size_t kept = 0;
  for (auto _ : state) {
    const Indices out = CropToRoi(s.cloud, s.all, params);
    kept = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(s.all.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_CropToRoi)->Unit(benchmark::kMillisecond);

void BM_VoxelDownsample(benchmark::State& state) {
  const Scene& s = GetScene();
  const VoxelGridParams params{static_cast<float>(state.range(0)) / 100.0F};
  std::size_t voxels = 0;
  for (auto _ : state) {
    const VoxelGrid grid = VoxelDownsample(s.cloud, s.all, params);
    voxels = grid.centroids.size();
    benchmark::DoNotOptimize(grid.voxel_of.data());
  }
  state.counters["points"] = static_cast<double>(s.all.size());
  state.counters["voxels"] = static_cast<double>(voxels);
}
BENCHMARK(BM_VoxelDownsample)->ArgName("leaf_cm")->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

// Why the voxel grid has its own radix sort: the same keys sorted both ways.
std::vector<detail::KeyValue> VoxelKeys(float leaf, int& bits) {
  const Scene& s = GetScene();
  std::vector<detail::KeyValue> items(s.cloud.size());
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    const Point3f& p = s.cloud.points[i];
    auto cell = [&](float v, float lo) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / leaf)) -
                                        static_cast<std::int64_t>(std::floor(lo / leaf)));
    };
    items[i] = {(cell(p.x(), -128.0F) << 22) | (cell(p.y(), -128.0F) << 11) | cell(p.z(), -64.0F),
                static_cast<std::uint32_t>(i)};
  }
  bits = 33;
  return items;
}

void BM_KeySort_Radix(benchmark::State& state) {
  int bits = 0;
  const std::vector<detail::KeyValue> keys = VoxelKeys(0.1F, bits);
  for (auto _ : state) {
    std::vector<detail::KeyValue> items = keys;
    detail::RadixSortByKey(items, bits);
    benchmark::DoNotOptimize(items.data());
  }
}
BENCHMARK(BM_KeySort_Radix)->Unit(benchmark::kMillisecond);

void BM_KeySort_StdStableSort(benchmark::State& state) {
  int bits = 0;
  const std::vector<detail::KeyValue> keys = VoxelKeys(0.1F, bits);
  for (auto _ : state) {
    std::vector<detail::KeyValue> items = keys;
    std::stable_sort(items.begin(), items.end(),
                     [](const auto& a, const auto& b) { return a.key < b.key; });
    benchmark::DoNotOptimize(items.data());
  }
}
BENCHMARK(BM_KeySort_StdStableSort)->Unit(benchmark::kMillisecond);

void BM_FitGroundPlane(benchmark::State& state) {
  const ThreadCap cap(state);
  const Scene& s = GetScene();
  PlaneFitParams params;
  params.cost = state.range(1) == 0 ? PlaneCost::kRansac : PlaneCost::kMsac;
  PlaneFitResult fit;
  for (auto _ : state) {
    fit = FitGroundPlane(s.cloud, s.all, params);
    benchmark::DoNotOptimize(fit.inliers.data());
  }
  state.counters["iterations"] = fit.iterations;
  state.counters["inliers"] = static_cast<double>(fit.inliers.size());
  state.counters["height_m"] = -fit.plane[3] / fit.plane[2];
}
BENCHMARK(BM_FitGroundPlane)
    ->ArgNames({"threads", "msac"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_NearestNeighborDistances(benchmark::State& state) {
  const ThreadCap cap(state);
  const Scene& s = GetScene();
  const Indices& subset = state.range(1) == 0 ? s.all : s.non_ground;
  for (auto _ : state) {
    const std::vector<float> d = NearestNeighborDistances(s.cloud, subset);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["points"] = static_cast<double>(subset.size());
}
BENCHMARK(BM_NearestNeighborDistances)
    ->ArgNames({"threads", "non_ground"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// The baseline the all-nearest-neighbour search replaces: a nanoflann KD-tree (leaf size 16)
// over the subset, then one 2-nearest query per point, in parallel.
struct SubsetAdaptor {
  const PointCloud& cloud;
  const Indices& subset;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return subset.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return cloud.points[subset[i]][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};
using NanoflannTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, SubsetAdaptor>,
                                        SubsetAdaptor, 3, std::uint32_t>;

void BM_NanoflannNearest(benchmark::State& state) {
  const ThreadCap cap(state);
  const Scene& s = GetScene();
  const Indices& subset = state.range(1) == 0 ? s.all : s.non_ground;
  for (auto _ : state) {
    const SubsetAdaptor adaptor{s.cloud, subset};
    const NanoflannTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    std::vector<float> d(subset.size());
    lidarclust::parallel::ParallelFor(0, subset.size(), 1024, [&](std::size_t lo, std::size_t hi) {
      std::array<std::uint32_t, 2> found{};
      std::array<float, 2> squared{};
      for (std::size_t i = lo; i != hi; ++i) {
        const Point3f& p = s.cloud.points[subset[i]];
        tree.knnSearch(p.data(), 2, found.data(), squared.data());
        d[i] = std::sqrt(squared[1]);
      }
    });
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["points"] = static_cast<double>(subset.size());
}
BENCHMARK(BM_NanoflannNearest)
    ->ArgNames({"threads", "non_ground"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_DensityFilter(benchmark::State& state) {
  const ThreadCap cap(state);
  const Scene& s = GetScene();
  std::size_t kept = 0;
  for (auto _ : state) {
    const Indices out = DensityFilter(s.cloud, s.non_ground, DensityFilterParams{});
    kept = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(s.non_ground.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_DensityFilter)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_RemoveClusterOutliers(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) {
    const Labels out = RemoveClusterOutliers(s.cloud, s.proxy_labels, ClusterOutlierParams{});
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_RemoveClusterOutliers)->Unit(benchmark::kMillisecond);

void BM_RelabelStable(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) {
    const Labels out = RelabelStable(s.cloud, s.proxy_labels);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_RelabelStable)->Unit(benchmark::kMillisecond);

void BM_SummarizeClusters(benchmark::State& state) {
  const ThreadCap cap(state);
  const Scene& s = GetScene();
  std::size_t clusters = 0;
  for (auto _ : state) {
    const std::vector<ClusterInfo> infos = SummarizeClusters(s.cloud, s.proxy_labels);
    clusters = infos.size();
    benchmark::DoNotOptimize(infos.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters);
}
BENCHMARK(BM_SummarizeClusters)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lidarclust

BENCHMARK_MAIN();
