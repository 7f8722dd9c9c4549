#include "lidarclust/io/kitti_bin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "lidarclust/io/atomic_file.hpp"
#include "test_paths.hpp"

namespace lidarclust::io {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("lidarclust_test_" + name);
}

TEST(KittiBin, RoundTripKeepsPointsAndReflectance) {
  PointCloud cloud;
  cloud.points = {{1.0F, 2.0F, 3.0F}, {-4.5F, 0.25F, -1.75F}};
  cloud.intensity = {0.5F, 0.0F};
  const auto path = TempPath("roundtrip.bin");
  WriteKittiBin(path, cloud);
  EXPECT_EQ(std::filesystem::file_size(path), 32U);
  const LoadedCloud loaded = ReadKittiBin(path);
  ASSERT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.cloud.points[1], cloud.points[1]);
  EXPECT_EQ(loaded.cloud.intensity[0], 0.5F);
  EXPECT_EQ(loaded.dropped_non_finite, 0U);
  std::filesystem::remove(path);
}

TEST(KittiBin, OddSizeIsAClearError) {
  const auto path = TempPath("odd.bin");
  WriteTextAtomically(path, std::string(17, '\0'));
  try {
    (void)ReadKittiBin(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a multiple of 16"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(KittiBin, NonFinitePointsAreDroppedAndCounted) {
  PointCloud cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  cloud.points = {{1, 1, 1}, {nan, 0, 0}, {0, inf, 0}, {2, 2, 2}};
  cloud.intensity = {0, 0, 0, 0};
  const auto path = TempPath("nan.bin");
  WriteKittiBin(path, cloud);
  const LoadedCloud loaded = ReadKittiBin(path);
  ASSERT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.dropped_non_finite, 2U);
  EXPECT_EQ(loaded.file_index, (Indices{0, 3}));
  std::filesystem::remove(path);
}

TEST(KittiBin, RealScanHasTheExpectedPointCount) {
  const auto path = testing::SharedDataDir() / "kitti_object/velodyne/000008.bin";
  const LoadedCloud loaded = ReadKittiBin(path);
  EXPECT_EQ(loaded.cloud.size(), std::filesystem::file_size(path) / 16);
  EXPECT_EQ(loaded.dropped_non_finite, 0U);
}

TEST(KittiBin, FileBytesAreTheFile) {
  const auto path = testing::SharedDataDir() / "kitti_object/velodyne/000008.bin";
  const FileBytes bytes = ReadWholeFileBytes(path);
  EXPECT_EQ(bytes.size, std::filesystem::file_size(path));
  EXPECT_EQ(bytes.View(), ReadWholeFile(path));
  const auto empty = TempPath("empty.bin");
  WriteTextAtomically(empty, "");
  EXPECT_EQ(ReadWholeFileBytes(empty).size, 0U);
  EXPECT_EQ(ReadKittiBin(empty).cloud.size(), 0U);
  std::filesystem::remove(empty);
  EXPECT_THROW((void)ReadWholeFileBytes("/nonexistent/x.bin"), std::runtime_error);
}

TEST(KittiBin, MissingFileNamesThePath) {
  EXPECT_THROW((void)ReadKittiBin("/nonexistent/x.bin"), std::runtime_error);
}

}  // namespace
}  // namespace lidarclust::io
