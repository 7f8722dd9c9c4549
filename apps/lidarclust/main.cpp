// lidarclust command line: parses arguments into the library's settings structs, runs the chosen
// subcommand, and turns every exception into one line on stderr and a non-zero exit code.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <vector>

#include "commands.hpp"

namespace {

int Main(int argc, char** argv) {
  using lidarclust::cli::Command;
  CLI::App app{"lidarclust: LiDAR ground removal, clustering, boxes and camera fusion"};
  app.set_version_flag("--version", LIDARCLUST_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  lidarclust run                                  # the built-in KITTI sample\n"
      "  lidarclust run scan.bin --out result --ground regionwise --cluster euclidean\n"
      "  lidarclust run --render --out result            # also the study's pictures (PNG)\n"
      "  lidarclust metrics result/clusters.ply result/000008.pred\n"
      "  lidarclust view result                          # result/viewer.html, 3D in a browser\n"
      "  lidarclust eval ../shared/data/kitti_object --frames 0-19 --method default\n"
      "  lidarclust batch ../shared/data/kitti_object --out runs/ko   # resumable, progress\n"
      "  lidarclust fuse scan.bin image.png calib.txt --detector yolox_nano.onnx\n"
      "  lidarclust sync lidar/timestamps.txt camera/timestamps.txt -o pairs.csv\n"
      "  lidarclust calibrate extrinsic --data ../shared/data/kitti_object --frames 0-19\n"
      "  lidarclust config --preset study               # every setting and its value\n"
      "Run `lidarclust <command> --help` for a command's options and examples.");
  std::vector<Command> commands = {
      lidarclust::cli::AddRunCommand(app),       lidarclust::cli::AddMetricsCommand(app),
      lidarclust::cli::AddConfigCommand(app),    lidarclust::cli::AddBatchCommand(app),
      lidarclust::cli::AddCalibrateCommand(app), lidarclust::cli::AddFuseCommand(app),
      lidarclust::cli::AddViewCommand(app),      lidarclust::cli::AddSyncCommand(app),
  };
  // Commands that run from their CLI11 callback, inside parse().
  lidarclust::cli::AddEvalCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    fmt::print(stderr, "lidarclust: error: {}\n", e.what());
    return 1;
  }
  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) return command.action();
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "lidarclust: error: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {  // from setting up the commands, or printing an error
    std::fprintf(stderr, "lidarclust: error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "lidarclust: error: unknown exception\n");
  }
  return 1;
}
