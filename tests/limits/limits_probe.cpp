// One size of the limits test in its own process, so that peak memory figures do not mix:
// `limits_probe N DIR` writes a synthetic cloud of about N points as DIR/limits_N.bin (streamed,
// never held in memory), reads it back and runs the voxel grid, the MSAC ground plane,
// Euclidean clustering and the per-cluster boxes on it, checking each result against the known
// answer of the scene. Prints one JSON object (point count, peak RSS after each stage, CPU
// milliseconds per stage, the checks) on stdout; exit code 0 when every check holds.
//
// The scene is a grid of 2 m x 2 m tiles. Each tile holds a 20 x 20 ground lattice at z = 0.05 m
// and one solid cube of 8 x 8 x 8 points (0.7 m wide, from z = 0.55 m), both at a 0.1 m pitch
// offset by 0.05 m so that no point lies on a 0.5 m voxel boundary. Known answers: one cluster
// of 512 points per tile with the cube's box, 16 ground voxels (25 points each) and 8 cube
// voxels (4 x 4 x 5 or 4 x 4 x 3 points) per tile at a 0.5 m leaf, and every ground point (and no
// cube point) within the plane's 0.2 m threshold.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/core/euclidean_clustering.hpp"
#include "lidarclust/core/plane_fit.hpp"
#include "lidarclust/core/voxel_grid.hpp"
#include "lidarclust/io/kitti_bin.hpp"

namespace {

constexpr int kGroundSide = 20;  // ground points per tile side
constexpr int kCubeSide = 8;     // cube points per side
constexpr std::size_t kPointsPerTile =
    kGroundSide * kGroundSide + kCubeSide * kCubeSide * kCubeSide;
constexpr double kTile = 2.0;     // metres
constexpr double kPitch = 0.1;    // metres
constexpr double kCubeLo = 0.65;  // cube's lowest x and y inside its tile, metres
constexpr double kCubeZ = 0.55;   // cube's lowest z, metres

/// Peak resident set size of this process so far, bytes (VmHWM).
long long PeakRssBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return -1;
}

double CpuMs() {
  std::timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct Grid {
  std::size_t tiles = 0;
  std::size_t side = 0;  // tiles per row
};

/// Streams the scene to `path` in KITTI .bin layout, 1 MiB at a time.
void WriteScene(const std::filesystem::path& path, const Grid& grid) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  std::vector<float> buffer;
  buffer.reserve(1 << 18);
  const auto emit = [&](double x, double y, double z) {
    buffer.insert(buffer.end(),
                  {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), 0.5F});
    if (buffer.size() >= (1 << 18)) {
      out.write(reinterpret_cast<const char*>(buffer.data()),
                static_cast<std::streamsize>(buffer.size() * sizeof(float)));
      buffer.clear();
    }
  };
  for (std::size_t t = 0; t < grid.tiles; ++t) {
    const double x0 = kTile * static_cast<double>(t % grid.side);
    const double y0 = kTile * static_cast<double>(t / grid.side);
    for (int i = 0; i < kGroundSide; ++i) {
      for (int j = 0; j < kGroundSide; ++j) {
        emit(x0 + 0.05 + kPitch * i, y0 + 0.05 + kPitch * j, 0.05);
      }
    }
    for (int i = 0; i < kCubeSide; ++i) {
      for (int j = 0; j < kCubeSide; ++j) {
        for (int k = 0; k < kCubeSide; ++k) {
          emit(x0 + kCubeLo + kPitch * i, y0 + kCubeLo + kPitch * j, kCubeZ + kPitch * k);
        }
      }
    }
  }
  out.write(reinterpret_cast<const char*>(buffer.data()),
            static_cast<std::streamsize>(buffer.size() * sizeof(float)));
  if (!out) throw std::runtime_error(path.string() + ": cannot write the synthetic scan");
}

bool Near(float a, double b) { return std::abs(static_cast<double>(a) - b) < 1e-3; }

/// Checks the boxes: one cluster of 512 points per tile, with the cube's box.
std::string CheckBoxes(const std::vector<lidarclust::ClusterInfo>& clusters, const Grid& grid) {
  if (clusters.size() != grid.tiles) {
    return std::to_string(clusters.size()) + " clusters for " + std::to_string(grid.tiles) +
           " tiles";
  }
  std::vector<bool> seen(grid.tiles, false);
  const double cube = kPitch * (kCubeSide - 1);
  for (const auto& c : clusters) {
    if (c.num_points != static_cast<std::size_t>(kCubeSide * kCubeSide * kCubeSide)) {
      return "cluster " + std::to_string(c.id) + " has " + std::to_string(c.num_points) + " points";
    }
    const auto tx = static_cast<std::size_t>(std::floor(c.centroid_m.x() / kTile));
    const auto ty = static_cast<std::size_t>(std::floor(c.centroid_m.y() / kTile));
    const std::size_t tile = ty * grid.side + tx;
    const double x0 = kTile * static_cast<double>(tx) + kCubeLo;
    const double y0 = kTile * static_cast<double>(ty) + kCubeLo;
    const bool box_ok = Near(c.aabb.min_m.x(), x0) && Near(c.aabb.min_m.y(), y0) &&
                        Near(c.aabb.min_m.z(), kCubeZ) && Near(c.aabb.max_m.x(), x0 + cube) &&
                        Near(c.aabb.max_m.y(), y0 + cube) && Near(c.aabb.max_m.z(), kCubeZ + cube);
    if (tile >= grid.tiles || seen[tile] || !box_ok) {
      return "cluster " + std::to_string(c.id) + " is not the cube of one tile";
    }
    seen[tile] = true;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: limits_probe POINTS DIR\n";
    return 2;
  }
  using namespace lidarclust;
  Grid grid;
  grid.tiles = std::max<std::size_t>(1, std::stoull(argv[1]) / kPointsPerTile);
  grid.side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(grid.tiles))));
  const std::filesystem::path bin =
      std::filesystem::path(argv[2]) / ("limits_" + std::string(argv[1]) + ".bin");
  std::vector<std::pair<std::string, double>> cpu_ms;
  std::vector<std::pair<std::string, long long>> peak;
  std::vector<std::string> failures;
  double t = CpuMs();
  const auto stage = [&](const std::string& name) {
    const double now = CpuMs();
    cpu_ms.emplace_back(name, now - t);
    peak.emplace_back(name, PeakRssBytes());
    t = now;
  };
  const auto check = [&](bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  };
  try {
    WriteScene(bin, grid);
    stage("write");
    const std::size_t n = grid.tiles * kPointsPerTile;
    PointCloud cloud = io::ReadKittiBin(bin).cloud;
    std::filesystem::remove(bin);
    check(cloud.size() == n, "loaded " + std::to_string(cloud.size()) + " points");
    stage("load");

    const Indices all = AllIndices(cloud.size());
    {
      const VoxelGrid voxels = VoxelDownsample(cloud, all, {.leaf_size_m = 0.5F});
      check(voxels.centroids.size() == 24 * grid.tiles,
            std::to_string(voxels.centroids.size()) + " voxels, expected 24 per tile");
      check(std::all_of(voxels.points_per_voxel.begin(), voxels.points_per_voxel.end(),
                        [](std::uint32_t c) { return c == 25 || c == 80 || c == 48; }),
            "a voxel holds neither 25 ground nor 80 or 48 cube points");
    }
    stage("voxel");

    PlaneFitParams plane;
    plane.seed = 7;
    GroundSegmentation ground = GroundFromPlane(FitGroundPlane(cloud, all, plane), all);
    const std::size_t cube_points = n - grid.tiles * kGroundSide * kGroundSide;
    check(ground.non_ground.size() == cube_points, std::to_string(ground.non_ground.size()) +
                                                       " non-ground points, expected " +
                                                       std::to_string(cube_points));
    ground.ground = Indices();
    ground.ground.shrink_to_fit();
    stage("ground");

    EuclideanParams euclidean;
    euclidean.tolerance_m = 0.5F;
    const Labels labels = EuclideanClusters(cloud, ground.non_ground, euclidean);
    stage("euclidean");

    const std::vector<ClusterInfo> clusters = SummarizeClusters(cloud, labels);
    const std::string boxes = CheckBoxes(clusters, grid);
    check(boxes.empty(), boxes);
    stage("boxes");

    std::cout << "{\"points\": " << n << ", \"tiles\": " << grid.tiles
              << ", \"clusters\": " << clusters.size() << ", \"peak_rss_bytes\": {";
    for (std::size_t i = 0; i < peak.size(); ++i) {
      std::cout << (i ? ", " : "") << '"' << peak[i].first << "\": " << peak[i].second;
    }
    std::cout << "}, \"cpu_ms\": {";
    for (std::size_t i = 0; i < cpu_ms.size(); ++i) {
      std::cout << (i ? ", " : "") << '"' << cpu_ms[i].first << "\": " << cpu_ms[i].second;
    }
    std::cout << "}, \"failures\": [";
    for (std::size_t i = 0; i < failures.size(); ++i) {
      std::cout << (i ? ", " : "") << '"' << failures[i] << '"';
    }
    std::cout << "]}\n";
  } catch (const std::exception& e) {
    std::filesystem::remove(bin);
    std::cerr << "limits_probe: " << e.what() << "\n";
    return 1;
  }
  return failures.empty() ? 0 : 1;
}
