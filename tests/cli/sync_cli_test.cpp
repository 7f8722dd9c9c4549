// `lidarclust sync` end to end: constructed timestamp lists with a dropped and a late camera
// frame (every row known by hand), the real KITTI-360 clocks, and unsorted input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "lidarclust/io/atomic_file.hpp"
#include "run_cli.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;
using testing::RunLidarclust;

class SyncCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lidarclust_sync_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SyncCli, DroppedAndLateCameraFramesAreReportedNotPaired) {
  // LiDAR at 0, 0.1, 0.2, 0.3, 0.4 s; the camera dropped its 0.2 s frame and its 0.3 s frame
  // came 50 ms late; with a 2 ms offset its frames sit at 0.003, 0.104, 0.352, 0.402 s.
  io::WriteTextAtomically(dir_ / "lidar.txt", "0.0\n0.1\n0.2\n0.3\n0.4\n");
  io::WriteTextAtomically(dir_ / "camera.txt", "0.001\n0.102\n0.350\n0.400\n");
  const fs::path csv = dir_ / "pairs.csv";
  const auto r =
      RunLidarclust("sync " + (dir_ / "lidar.txt").string() + " " + (dir_ / "camera.txt").string() +
                    " --offset-ms 2 --max-dt-ms 20 -o " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("5 LiDAR frames, 4 camera frames: 3 matched, 2 unmatched"),
            std::string::npos)
      << r.out;
  // Frame 2 (0.2 s): nearest camera 0.104 s (-96 ms) is too far. Frame 3 (0.3 s): nearest
  // 0.352 s (+52 ms) too far as well.
  EXPECT_EQ(io::ReadWholeFile(csv),
            "lidar_index,camera_index,dt_ms,status,nearest_camera_index,nearest_dt_ms\n"
            "0,0,3.000000,matched,0,3.000000\n"
            "1,1,4.000000,matched,1,4.000000\n"
            "2,,,no_camera_within_dt,1,-96.000000\n"
            "3,,,no_camera_within_dt,2,52.000000\n"
            "4,3,2.000000,matched,3,2.000000\n");
}

TEST_F(SyncCli, RealKitti360ClocksPairEveryFrame) {
  const fs::path t = testing::SharedDataDir() / "other/kitti360_timestamps";
  const auto r = RunLidarclust("sync " + (t / "velodyne_points/timestamps.txt").string() + " " +
                               (t / "image_00/timestamps.txt").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // As tests/fixtures/calib/kitti360_time_matching.json records (numpy oracle).
  EXPECT_NE(r.out.find("1031 LiDAR frames, 1031 camera frames: 1031 matched, 0 unmatched"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("min -1.209  median -0.780  max 3.358"), std::string::npos) << r.out;
}

TEST_F(SyncCli, UnsortedTimestampsAreAnErrorNamingTheLineAndWriteNothing) {
  io::WriteTextAtomically(dir_ / "lidar.txt", "0.0\n0.1\n");
  io::WriteTextAtomically(dir_ / "camera.txt", "0.0\n0.2\n0.1\n");
  const fs::path csv = dir_ / "pairs.csv";
  const auto r = RunLidarclust("sync " + (dir_ / "lidar.txt").string() + " " +
                               (dir_ / "camera.txt").string() + " -o " + csv.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("camera.txt:3"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(csv));
  const auto bad = RunLidarclust("sync " + (dir_ / "lidar.txt").string() + " " +
                                 (dir_ / "lidar.txt").string() + " --max-dt-ms -1");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("max_abs_dt_ns"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace lidarclust
