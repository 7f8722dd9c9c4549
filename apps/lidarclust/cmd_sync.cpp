// `lidarclust sync`: nearest-in-time matching of LiDAR frames to camera frames from their
// timestamp files (issue 5, section 2), written as a CSV of pairs with the unmatched frames.
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "lidarclust/fusion/time_matching.hpp"
#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/timestamps.hpp"

namespace lidarclust::cli {
namespace {

struct SyncOptions {
  std::string lidar, camera, out;
  double offset_ms = 0.0;
  double max_dt_ms = 20.0;
  bool many_to_one = false;
  bool quiet = false;
};

std::int64_t MsToNs(double ms, const char* option) {
  if (!std::isfinite(ms) || std::abs(ms) > 1e12) {
    throw std::invalid_argument(
        fmt::format("{}: {} is not a finite number of milliseconds", option, ms));
  }
  return std::llround(ms * 1e6);
}

const char* ReasonText(fusion::UnmatchedReason reason) {
  return reason == fusion::UnmatchedReason::kCameraTaken ? "camera_taken" : "no_camera_within_dt";
}

/// One row per LiDAR frame: its index, the camera index (empty when unmatched), dt and status.
std::string PairsCsv(const fusion::TimeMatching& m) {
  std::string csv = "lidar_index,camera_index,dt_ms,status,nearest_camera_index,nearest_dt_ms\n";
  std::size_t p = 0, u = 0;
  while (p < m.pairs.size() || u < m.unmatched.size()) {
    if (u == m.unmatched.size() ||
        (p < m.pairs.size() && m.pairs[p].lidar_index < m.unmatched[u].lidar_index)) {
      const auto& pair = m.pairs[p++];
      csv += fmt::format("{},{},{:.6f},matched,{},{:.6f}\n", pair.lidar_index, pair.camera_index,
                         pair.dt_ns * 1e-6, pair.camera_index, pair.dt_ns * 1e-6);
    } else {
      const auto& miss = m.unmatched[u++];
      csv += fmt::format("{},,,{},{},{:.6f}\n", miss.lidar_index, ReasonText(miss.reason),
                         miss.nearest_camera_index, miss.nearest_dt_ns * 1e-6);
    }
  }
  return csv;
}

int Sync(const SyncOptions& o) {
  fusion::TimeMatchParams params;
  params.camera_offset_ns = MsToNs(o.offset_ms, "--offset-ms");
  params.max_abs_dt_ns = MsToNs(o.max_dt_ms, "--max-dt-ms");
  params.one_to_one = !o.many_to_one;
  params.Validate();
  const auto lidar = io::ReadTimestamps(o.lidar);
  const auto camera = io::ReadTimestamps(o.camera);
  const fusion::TimeMatching matching = fusion::MatchFramesInTime(lidar, camera, params);
  if (!o.out.empty()) io::WriteTextAtomically(o.out, PairsCsv(matching));
  if (o.quiet) return 0;
  const fusion::TimeMatchStats stats = fusion::SummarizeTimeMatching(matching);
  fmt::print("{} LiDAR frames, {} camera frames: {} matched, {} unmatched\n", lidar.size(),
             camera.size(), matching.pairs.size(), matching.unmatched.size());
  if (stats.count > 0) {
    fmt::print(
        "dt ms (camera + offset - LiDAR): min {:.3f}  median {:.3f}  max {:.3f}  mean |dt| "
        "{:.3f}\n",
        stats.min_dt_ns * 1e-6, stats.median_dt_ns * 1e-6, stats.max_dt_ns * 1e-6,
        stats.mean_abs_dt_ns * 1e-6);
  }
  constexpr std::size_t kListed = 20;
  for (std::size_t k = 0; k < matching.unmatched.size() && k < kListed; ++k) {
    const auto& miss = matching.unmatched[k];
    fmt::print("  unmatched LiDAR frame {}: {} (nearest camera frame {}, dt {:.3f} ms)\n",
               miss.lidar_index, ReasonText(miss.reason), miss.nearest_camera_index,
               miss.nearest_dt_ns * 1e-6);
  }
  if (matching.unmatched.size() > kListed) {
    fmt::print("  ... and {} more (all in --out)\n", matching.unmatched.size() - kListed);
  }
  if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  return 0;
}

}  // namespace

Command AddSyncCommand(CLI::App& app) {
  auto o = std::make_shared<SyncOptions>();
  CLI::App* sync =
      app.add_subcommand("sync", "Match LiDAR frames to camera frames nearest in time");
  sync->add_option("lidar", o->lidar,
                   "LiDAR timestamps: KITTI timestamps.txt (date-times) or seconds per line")
      ->required();
  sync->add_option("camera", o->camera, "Camera timestamps, either format")->required();
  sync->add_option("--offset-ms", o->offset_ms,
                   "Added to every camera time before matching (clock offset), ms")
      ->default_val(o->offset_ms);
  sync->add_option("--max-dt-ms", o->max_dt_ms,
                   "Largest |dt| of a pair, ms; frames without a partner are reported")
      ->default_val(o->max_dt_ms);
  sync->add_flag("--many-to-one", o->many_to_one,
                 "Let several LiDAR frames share one camera frame (default: one to one)");
  sync->add_option("-o,--out", o->out,
                   "CSV: lidar_index,camera_index,dt_ms,status,nearest_camera_index,"
                   "nearest_dt_ms, one row per LiDAR frame");
  sync->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  sync->footer(
      "Examples:\n"
      "  T=../shared/data/other/kitti360_timestamps\n"
      "  lidarclust sync $T/velodyne_points/timestamps.txt $T/image_00/timestamps.txt -o "
      "pairs.csv\n"
      "  lidarclust sync lidar_times.txt cam_times.txt --offset-ms 2.5 --max-dt-ms 10\n"
      "Both files must be strictly increasing (an unsorted file is an error naming the line).");
  return {sync, [o] { return Sync(*o); }};
}

}  // namespace lidarclust::cli
