#pragma once
// Each subcommand lives in its own cmd_<name>.cpp: it adds itself to the app and returns what
// to run when it was chosen. main() parses, runs the chosen one and turns exceptions into one
// line on stderr and a non-zero exit code.

#include <CLI/CLI.hpp>

#include <functional>

namespace lidarclust::cli {

/// A registered subcommand and its action (returns the process exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> action;
};

/// `lidarclust run`: the whole pipeline on one scan (the built-in sample by default).
Command AddRunCommand(CLI::App& app);
/// `lidarclust metrics`: internal validation indices of a labelled cloud.
Command AddMetricsCommand(CLI::App& app);
/// `lidarclust config`: prints the settings of a preset / config file with every key.
Command AddConfigCommand(CLI::App& app);
/// `lidarclust calibrate`: camera intrinsics (chessboards) and LiDAR-camera extrinsic refinement.
Command AddCalibrateCommand(CLI::App& app);
/// `lidarclust fuse`: one 3D cluster per 2D detection of a camera image (issue 5).
Command AddFuseCommand(CLI::App& app);
/// `lidarclust view`: one self-contained HTML file with an interactive 3D view of a scan.
Command AddViewCommand(CLI::App& app);
/// `lidarclust sync`: nearest-in-time matching of LiDAR and camera frames.
Command AddSyncCommand(CLI::App& app);
/// `lidarclust eval`: scores methods on a dataset with the protocol of ../shared/METRICS.md.
void AddEvalCommand(CLI::App& app);
/// `lidarclust batch`: the pipeline on every scan of a folder, resumable, in shards.
Command AddBatchCommand(CLI::App& app);

}  // namespace lidarclust::cli
