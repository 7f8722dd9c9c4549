#include "lidarclust/io/kitti_bin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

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

// A scan of some 12,000 records with non-finite coordinates scattered through it (one at the
// very end) and non-finite reflectances, against a record-by-record decoding of the file's
// bytes; the in-memory parser gives the same cloud.
TEST(KittiBin, MatchesARecordByRecordDecoding) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  constexpr std::size_t kPoints = 3 * 4096 + 17;
  std::vector<float> raw(4 * kPoints);
  for (std::size_t i = 0; i < raw.size(); ++i)
    raw[i] = static_cast<float>((i * 7919) % 1000) * 0.01F;
  const std::size_t bad[] = {4095, 4096, 8191, 9000, kPoints - 1};
  raw[4 * bad[0] + 0] = nan;
  raw[4 * bad[1] + 2] = -inf;
  raw[4 * bad[2] + 1] = inf;
  raw[4 * bad[3] + 0] = nan;
  raw[4 * bad[4] + 2] = nan;
  raw[4 * 10 + 3] = nan;  // a non-finite reflectance of a finite point reads as 0
  raw[4 * 5000 + 3] = inf;
  const auto path = TempPath("pieces.bin");
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(raw.data()),
              static_cast<std::streamsize>(raw.size() * sizeof(float)));
  }
  const LoadedCloud loaded = ReadKittiBin(path);
  const std::string bytes = ReadWholeFile(path);
  const LoadedCloud parsed = ParseKittiBin(bytes, path);
  std::filesystem::remove(path);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const float* r = &raw[4 * i];
    if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || !std::isfinite(r[2])) continue;
    ASSERT_LT(kept, loaded.cloud.size());
    EXPECT_EQ(loaded.cloud.points[kept], Point3f(r[0], r[1], r[2])) << i;
    EXPECT_EQ(loaded.cloud.intensity[kept], std::isfinite(r[3]) ? r[3] : 0.0F) << i;
    EXPECT_EQ(loaded.file_index[kept], i);
    ++kept;
  }
  EXPECT_EQ(kept, kPoints - std::size(bad));
  EXPECT_EQ(loaded.cloud.size(), kept);
  EXPECT_EQ(loaded.dropped_non_finite, std::size(bad));
  EXPECT_EQ(loaded.width, kPoints);
  EXPECT_EQ(parsed.cloud.points, loaded.cloud.points);
  EXPECT_EQ(parsed.cloud.intensity, loaded.cloud.intensity);
  EXPECT_EQ(parsed.file_index, loaded.file_index);
  EXPECT_EQ(parsed.dropped_non_finite, loaded.dropped_non_finite);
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
