// Euclidean clustering and DBSCAN on real scans, 1 and 2 threads, and on 1 M / 10 M point
// stacks. The same point sets can be written as KITTI .bin files so that PCL and Open3D run on
// exactly these points (bench/references/pcl_euclidean/run_side_by_side.sh).
//
//   build/bench/clustering_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
//   build/bench/clustering_bench --write_inputs=DIR        (writes DIR/<dataset>.bin, exits)
//   build/bench/clustering_bench --inputs_dir=DIR ...      (reads DIR/<dataset>.bin instead)
//   build/bench/clustering_bench --write_labels=DIR        (writes DIR/<dataset>.lidarclust_
//       {euclidean,dbscan}.labels, int32 per point, default settings, for compare_labels.py)
//
// Datasets: the non-ground points (z > -1.4 m, sensor frame) of
//   kitti_000008, kitti_000015 (KITTI object full scans), semantickitti_000000;
//   stack_1M, stack_10M: SemanticKITTI 00 scans 000000-000005 placed in one frame with
//   poses.txt (T_w_velo = Tr^-1 * pose * Tr), this stack repeated on a 250 m grid of tiles, the
//   first 1 000 000 / 10 000 000 points.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lidarclust/core/dbscan.hpp"
#include "lidarclust/core/euclidean_clustering.hpp"
#include "lidarclust/core/parallel.hpp"
#include "lidarclust/io/kitti_bin.hpp"

namespace {

using lidarclust::PointCloud;
namespace fs = std::filesystem;

constexpr float kGroundBelowM = -1.4F;
constexpr double kTileSpacingM = 250.0;

const fs::path kData = LIDARCLUST_SHARED_DATA_DIR;
const fs::path kSemantic = kData / "semantickitti/00";

PointCloud NonGround(const PointCloud& cloud) {
  PointCloud out;
  for (const auto& p : cloud.points) {
    if (p.z() > kGroundBelowM) out.points.push_back(p);
  }
  return out;
}

PointCloud LoadNonGround(const fs::path& path) {
  return NonGround(lidarclust::io::ReadKittiBin(path).cloud);
}

// 12 numbers of a 3x4 row-major matrix as an isometry.
Eigen::Isometry3d ToIsometry(const std::array<double, 12>& m) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) t(r, c) = m[4 * r + c];
  }
  return Eigen::Isometry3d(t);
}

std::array<double, 12> ReadRow(std::istream& in, const std::string& what) {
  std::array<double, 12> m{};
  for (auto& v : m) {
    if (!(in >> v)) throw std::runtime_error(what + ": expected 12 numbers");
  }
  return m;
}

Eigen::Isometry3d ReadTrVeloToCam() {
  std::ifstream in(kSemantic / "calib.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Tr:", 0) == 0) {
      std::istringstream row(line.substr(3));
      return ToIsometry(ReadRow(row, (kSemantic / "calib.txt").string()));
    }
  }
  throw std::runtime_error((kSemantic / "calib.txt").string() + ": no Tr line");
}

// Non-ground points of SemanticKITTI 00 scans 0-5 in the frame of scan 0's velodyne, tiled.
PointCloud Stack(std::size_t points) {
  const Eigen::Isometry3d T_cam_velo = ReadTrVeloToCam();
  std::ifstream poses(kSemantic / "poses.txt");
  std::vector<Eigen::Vector3f> block;
  for (int scan = 0; scan < 6; ++scan) {
    const Eigen::Isometry3d T_w_velo =
        T_cam_velo.inverse() * ToIsometry(ReadRow(poses, "poses.txt")) * T_cam_velo;
    char name[32];
    std::snprintf(name, sizeof(name), "velodyne/%06d.bin", scan);
    for (const auto& p : LoadNonGround(kSemantic / name).points) {
      block.push_back((T_w_velo * p.cast<double>()).cast<float>());
    }
  }
  PointCloud out;
  out.points.reserve(points);
  for (int tile = 0; out.size() < points; ++tile) {
    const Eigen::Vector3f offset(static_cast<float>(kTileSpacingM * (tile % 8)),
                                 static_cast<float>(kTileSpacingM * (tile / 8)), 0.0F);
    for (const auto& p : block) {
      if (out.size() == points) break;
      out.points.emplace_back(p + offset);
    }
  }
  return out;
}

const std::vector<std::string> kDatasets = {"kitti_000008", "kitti_000015", "semantickitti_000000",
                                            "stack_1M", "stack_10M"};

PointCloud MakeDataset(const std::string& name) {
  if (name == "kitti_000008") return LoadNonGround(kData / "kitti_object/velodyne/000008.bin");
  if (name == "kitti_000015") return LoadNonGround(kData / "kitti_object/velodyne/000015.bin");
  if (name == "semantickitti_000000") return LoadNonGround(kSemantic / "velodyne/000000.bin");
  if (name == "stack_1M") return Stack(1000000);
  if (name == "stack_10M") return Stack(10000000);
  throw std::invalid_argument("unknown dataset " + name);
}

fs::path g_inputs_dir;  // read <dataset>.bin from here when set

// A KITTI .bin read in 1 MB pieces straight into the points (x, y, z only), so the peak memory
// of a run is the cloud's 12 bytes per point plus what clustering adds, not the three copies
// io::ReadKittiBin holds for a moment.
PointCloud ReadBinLean(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  if (fs::file_size(path) % 16 != 0) {
    throw std::runtime_error(path.string() + ": size is not a multiple of 16 bytes");
  }
  PointCloud cloud;
  cloud.points.reserve(fs::file_size(path) / 16);
  std::vector<float> chunk(65536 * 4);
  while (in) {
    in.read(reinterpret_cast<char*>(chunk.data()),
            static_cast<std::streamsize>(chunk.size() * sizeof(float)));
    const auto floats = static_cast<std::size_t>(in.gcount()) / sizeof(float);
    for (std::size_t i = 0; i + 4 <= floats; i += 4) {
      cloud.points.emplace_back(chunk[i], chunk[i + 1], chunk[i + 2]);
    }
  }
  return cloud;
}

// Datasets are made on first use, so a filtered run holds only the ones it needs.
const PointCloud& Dataset(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<PointCloud>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<PointCloud>(
        g_inputs_dir.empty() ? MakeDataset(name) : ReadBinLean(g_inputs_dir / (name + ".bin")));
  }
  return *slot;
}

template <class Run>
void RunClustering(benchmark::State& state, const std::string& name, const Run& run) {
  const PointCloud& cloud = Dataset(name);
  const lidarclust::Indices all = lidarclust::AllIndices(cloud.size());
  lidarclust::Labels labels;
  // The whole timing loop in one scope of that many threads (one TBB arena, as before).
  lidarclust::parallel::WithThreads(static_cast<int>(state.range(0)), [&] {
    for (auto _ : state) {
      labels = run(cloud, all);
      benchmark::DoNotOptimize(labels.data());
    }
  });
  std::int32_t clusters = 0;
  for (const auto l : labels) clusters = std::max(clusters, l + 1);
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["clusters"] = clusters;
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(cloud.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void WriteLabels(const fs::path& path, const lidarclust::Labels& labels) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(labels.data()),
            static_cast<std::streamsize>(labels.size() * sizeof(std::int32_t)));
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

void RegisterAll() {
  for (const auto& name : kDatasets) {
    const bool big = name.rfind("stack_", 0) == 0;
    // Loading alone: the baseline of the peak-memory figures.
    benchmark::RegisterBenchmark(("Load/" + name).c_str(),
                                 [name](benchmark::State& state) {
                                   for (auto _ : state)
                                     benchmark::DoNotOptimize(Dataset(name).points.data());
                                   state.counters["points"] =
                                       static_cast<double>(Dataset(name).size());
                                 })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    for (const char* method : {"Euclidean", "Dbscan"}) {
      auto* bench = benchmark::RegisterBenchmark(
          (std::string(method) + "/" + name).c_str(), [name, method](benchmark::State& state) {
            if (std::strcmp(method, "Euclidean") == 0) {
              RunClustering(state, name, [](const PointCloud& c, const lidarclust::Indices& s) {
                return lidarclust::EuclideanClusters(c, s, lidarclust::EuclideanParams{});
              });
            } else {
              RunClustering(state, name, [](const PointCloud& c, const lidarclust::Indices& s) {
                return lidarclust::Dbscan(c, s, lidarclust::DbscanParams{});
              });
            }
          });
      bench->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
      if (big) bench->Iterations(name == "stack_10M" ? 1 : 3);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  fs::path labels_dir;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--write_inputs=", 0) == 0) {
      const fs::path dir = arg.substr(std::strlen("--write_inputs="));
      fs::create_directories(dir);
      for (const auto& name : kDatasets) {
        lidarclust::io::WriteKittiBin(dir / (name + ".bin"), MakeDataset(name));
        std::printf("wrote %s\n", (dir / (name + ".bin")).c_str());
      }
      return 0;
    }
    if (arg.rfind("--inputs_dir=", 0) == 0) {
      g_inputs_dir = arg.substr(std::strlen("--inputs_dir="));
    } else if (arg.rfind("--write_labels=", 0) == 0) {
      labels_dir = arg.substr(std::strlen("--write_labels="));
    } else {
      args.push_back(argv[i]);
    }
  }
  if (!labels_dir.empty()) {
    fs::create_directories(labels_dir);
    for (const auto& name : kDatasets) {
      const PointCloud& cloud = Dataset(name);
      const auto all = lidarclust::AllIndices(cloud.size());
      WriteLabels(labels_dir / (name + ".lidarclust_euclidean.labels"),
                  lidarclust::EuclideanClusters(cloud, all, {}));
      WriteLabels(labels_dir / (name + ".lidarclust_dbscan.labels"),
                  lidarclust::Dbscan(cloud, all, {}));
      std::printf("wrote %s labels\n", name.c_str());
    }
    return 0;
  }
  // Let the 2-thread runs have 2 threads even where TBB sees a smaller default.
  const lidarclust::parallel::ThreadLimit allow(2);
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  RegisterAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
