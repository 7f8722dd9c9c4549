// Regression tests for the findings of the fuzz campaign (FUZZING.md): each loads the input the
// fuzzer found, committed under tests/fixtures/fuzz/, and expects the correct result or a clear
// error naming the file.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "io_test_util.hpp"
#include "lidarclust/io/camera_yaml.hpp"
#include "lidarclust/io/config_file.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/io/kitti_object.hpp"
#include "lidarclust/io/pcd.hpp"
#include "lidarclust/io/ply.hpp"
#include "lidarclust/io/timestamps.hpp"
#include "test_paths.hpp"

namespace lidarclust::io {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_util::RuntimeErrorOf;

std::filesystem::path Finding(const std::string& name) {
  return lidarclust::testing::FixturesDir() / "fuzz" / name;
}

// UBSan: an empty .bin made the decoder offset the null data pointer of the empty point array.
TEST(FuzzRegression, EmptyKittiBinIsAnEmptyCloud) {
  const LoadedCloud c = ReadKittiBin(Finding("kitti_bin_empty.bin"));
  EXPECT_EQ(c.cloud.size(), 0U);
  EXPECT_TRUE(c.file_index.empty());
  EXPECT_EQ(c.dropped_non_finite, 0U);
  EXPECT_EQ(c.width, 0U);
  EXPECT_EQ(c.height, 1U);
}

// UBSan: the same null-pointer offset for a binary PLY whose vertex element has 0 instances
// (elements camera 1, vertex 0, face 3), decoded before the trailing bytes were refused.
TEST(FuzzRegression, PlyWithZeroVerticesIsAnEmptyCloud) {
  const auto path = Finding("ply_zero_vertices.ply");
  EXPECT_EQ(RuntimeErrorOf([&] { (void)ReadPly(path); }),
            path.string() + ": 152 bytes after the last element");
  const LoadedCloud c = ParsePly(
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n",
      "empty.ply");
  EXPECT_EQ(c.cloud.size(), 0U);
  EXPECT_EQ(c.width, 0U);
  EXPECT_EQ(c.height, 1U);
}

// UBSan: year 4022 overflowed the int64 nanoseconds (signed overflow) instead of being refused.
TEST(FuzzRegression, DateBeyondInt64NanosecondsIsRefused) {
  const auto path = Finding("timestamps_year_4022_overflow.txt");
  const std::string error = RuntimeErrorOf([&] { (void)ReadTimestamps(path); });
  EXPECT_THAT(error, StartsWith(path.string() + ":2: expected a date-time"));
  std::int64_t ns = 0;
  EXPECT_FALSE(ParseDateTimeNs("4022-09-26 14:30:15.105801147", ns));
  EXPECT_FALSE(ParseDateTimeNs("1677-09-21 00:00:00", ns));
  EXPECT_TRUE(ParseDateTimeNs("2262-04-11 23:47:16.854775807", ns));
  EXPECT_EQ(ns, INT64_MAX);
  EXPECT_FALSE(ParseDateTimeNs("2262-04-11 23:47:16.854775808", ns));
  EXPECT_TRUE(ParseDateTimeNs("1677-09-21 00:12:44", ns));
  EXPECT_EQ(ns, -9'223'372'036'000'000'000);
  EXPECT_FALSE(ParseDateTimeNs("1677-09-21 00:12:43.5", ns));
}

// A list as a mapping key escaped as yaml-cpp's "bad conversion", naming neither file nor line.
TEST(FuzzRegression, CameraYamlListAsKeyNamesFileAndLine) {
  const auto path = Finding("camera_yaml_list_as_key.yaml");
  EXPECT_EQ(RuntimeErrorOf([&] { (void)ReadCameraYaml(path); }),
            path.string() + ":1: a key must be a name, not a list or map");
}

// Timeout (> 1 s, then gigabytes): 8 lines of YAML aliases of aliases expand to 10^8 values.
TEST(FuzzRegression, ConfigYamlAliasBombIsRefused) {
  const auto path = Finding("config_yaml_alias_bomb.yaml");
  EXPECT_EQ(
      RuntimeErrorOf([&] { (void)ReadConfigFile(path); }),
      path.string() + ": more than 10000 values once its aliases are expanded (not a config)");
  // Aliases that stay small still read (and expand).
  const nlohmann::json j = ParseConfigFile("a: &x [1, 2]\nb: *x\n", "small.yaml");
  EXPECT_EQ(j.at("b"), nlohmann::json::array({1, 2}));
}

// Crash (uncaught exception): a number beyond double ("1e999") in a JSON config threw
// nlohmann's out_of_range, which the parse_error handler let through without the file's name.
TEST(FuzzRegression, ConfigJsonNumberOverflowNamesTheFile) {
  const auto path = Finding("config_json_number_overflow.json");
  EXPECT_THAT(RuntimeErrorOf([&] { (void)ReadConfigFile(path); }),
              AllOf(StartsWith(path.string() + ": not valid JSON: "),
                    HasSubstr("number overflow parsing '1e999'")));
}

// ASan stack-overflow: an alias inside its own anchor made the YAML -> JSON conversion recurse
// without end.
TEST(FuzzRegression, ConfigYamlRecursiveAliasIsRefused) {
  const auto path = Finding("config_yaml_recursive_alias.yaml");
  EXPECT_EQ(
      RuntimeErrorOf([&] { (void)ReadConfigFile(path); }),
      path.string() + ": nested more than 64 levels deep (or an alias inside its own anchor)");
}

// libFuzzer timeout (> 1 s) in the 2026-12-15 campaign at 8.9 million runs of kitti_label, with
// the machine at load average 7: the stack was AddressSanitizer returning its quarantine to the
// kernel (madvise), not the parser, and the input replays in 11 ms. Kept so that it keeps
// parsing to the same clear error (its 57th line is cut short).
TEST(FuzzRegression, KittiLabelCampaignTimeoutInputFailsClearly) {
  const auto path = Finding("kitti_label_campaign_timeout_under_load.txt");
  EXPECT_EQ(RuntimeErrorOf([&] { (void)ReadKittiLabels(path); }),
            path.string() + ":57: 6 fields, expected 15 (16 with a score)");
}

// Finding 11: three libFuzzer timeouts (> 1 s) of pcd in the third campaign of 2026-12-15 (at
// 0.61, 0.16 and 7.70 million runs, load average 3.4 to 6.7 on the 2 cores): the stacks were in
// AddressSanitizer's allocator (madvise returning memory; memset recycling its quarantine), not
// the parser, and the inputs replay in 6 to 32 ms. Kept so that they keep failing clearly.
TEST(FuzzRegression, PcdCampaignTimeoutInputsFailClearly) {
  const auto first = Finding("pcd_campaign_timeout_under_load_1.pcd");
  EXPECT_EQ(RuntimeErrorOf([&] { (void)ReadPcd(first); }),
            first.string() + ":5: TYPE has 10 entries but FIELDS has 9");
  const auto second = Finding("pcd_campaign_timeout_under_load_2.pcd");
  EXPECT_EQ(RuntimeErrorOf([&] { (void)ReadPcd(second); }),
            second.string() +
                ": DATA binary_compressed: corrupt LZF stream at input byte 31: back-reference "
                "before the start of the output");
  const auto third = Finding("pcd_campaign_timeout_under_load_3.pcd");
  EXPECT_EQ(RuntimeErrorOf([&] { (void)ReadPcd(third); }),
            third.string() +
                ": DATA binary_compressed: corrupt LZF stream at input byte 293: back-reference "
                "before the start of the output");
}

// Fuzz check (the campaign, kitti_object_calib at 1.46 million runs): finite values (an
// R0_rect entry of 991283985, a translation of 1.1e308) whose product R0_rect * Tr_velo_to_cam
// overflowed to infinity, silently: every projection would have been infinite. Both matrices
// must now be rotations and the transform finite.
TEST(FuzzRegression, KittiObjectCalibWithAnOverflowingTransformIsRefused) {
  const auto path = Finding("kitti_object_calib_overflowing_transform.txt");
  EXPECT_EQ(
      RuntimeErrorOf([&] { (void)ReadKittiObjectCalib(path); }),
      path.string() + ":5: R0_rect is not a rotation (not orthonormal to 1e-5, or a reflection)");
}

}  // namespace
}  // namespace lidarclust::io
