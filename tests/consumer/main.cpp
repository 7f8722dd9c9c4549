// The installed-package consumer: loads a scan with the installed readers, runs the default
// pipeline on it and checks what it found (ground plane near the road, non-empty clusters).
// Usage: consumer SCAN. Exit status 0 when the checks hold, 1 otherwise.
#include <cmath>
#include <cstdio>
#include <exception>

#include "lidarclust/io/cloud_file.hpp"
#include "lidarclust/pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SCAN\n");
    return 1;
  }
  try {
    const lidarclust::io::LoadedCloud loaded = lidarclust::io::ReadCloud(argv[1]);
    const lidarclust::PipelineResult result =
        lidarclust::RunPipeline(loaded.cloud, lidarclust::PipelineConfig{});
    std::printf("%zu points, %zu ground, %zu clusters\n", loaded.cloud.points.size(),
                result.ground_points, result.clusters.size());
    if (result.labels.size() != loaded.cloud.points.size() || result.clusters.empty() ||
        result.ground_points == 0) {
      std::fprintf(stderr, "consumer: unexpected pipeline result on %s\n", argv[1]);
      return 1;
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "consumer: %s\n", error.what());
    return 1;
  }
}
