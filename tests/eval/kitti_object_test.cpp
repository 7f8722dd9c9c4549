#include "lidarclust/io/kitti_object.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "lidarclust/io/atomic_file.hpp"
#include "test_paths.hpp"

namespace lidarclust::io {
namespace {

namespace fs = std::filesystem;

fs::path TempFile(const std::string& name, const std::string& contents) {
  const fs::path path = fs::temp_directory_path() / ("lidarclust_eval_" + name);
  WriteTextAtomically(path, contents);
  return path;
}

/// The message of the std::runtime_error `f` throws ("" when it throws nothing).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const std::string kCalib =
    "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n"
    "P1: 1 0 0 0 0 1 0 0 0 0 1 0\n"
    "P2: 700 0 600 45 0 700 180 -0.3 0 0 1 0.005\n"
    "P3: 1 0 0 0 0 1 0 0 0 0 1 0\n"
    "R0_rect: 1 0 0 0 1 0 0 0 1\n"
    "Tr_velo_to_cam: 0 -1 0 0.1 0 0 -1 0.2 1 0 0 0.3\n"
    "Tr_imu_to_velo: 1 0 0 0 0 1 0 0 0 0 1 0\n";

TEST(KittiObjectCalib, RealFileHasTheDevkitValues) {
  const auto calib =
      ReadKittiObjectCalib(testing::SharedDataDir() / "kitti_object/calib/000000.txt");
  EXPECT_DOUBLE_EQ(calib.P2(0, 0), 707.0493);
  EXPECT_DOUBLE_EQ(calib.P2(0, 3), 45.75831);
  EXPECT_DOUBLE_EQ(calib.P2(2, 3), 0.004981016);
  EXPECT_DOUBLE_EQ(calib.R0_rect(0, 1), 0.01009263);
  EXPECT_DOUBLE_EQ(calib.R0_rect(2, 2), 0.9999556);
  EXPECT_DOUBLE_EQ(calib.Tr_velo_to_cam(0, 1), -0.9999722);
  EXPECT_DOUBLE_EQ(calib.Tr_velo_to_cam(2, 3), -0.3321029);
  EXPECT_DOUBLE_EQ(calib.Tr_imu_to_velo(0, 3), -0.8086759);
  // T_cam_velo = R0_rect * Tr: check one entry by hand, row 0 . column 3.
  const Eigen::Matrix4d T = calib.T_cam_velo();
  const double expected =
      0.9999128 * -0.02457729 + 0.01009263 * -0.06127237 + -0.008511932 * -0.3321029;
  EXPECT_NEAR(T(0, 3), expected, 1e-12);
  EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(KittiObjectCalib, ArgoverseConversionParses) {
  const auto calib = ReadKittiObjectCalib(testing::SharedDataDir() /
                                          "other/argoverse_kitti_format/calib/000000.txt");
  EXPECT_NEAR(calib.P2(0, 0), 973.508500621594, 1e-9);
  EXPECT_EQ(calib.P0, (Eigen::Matrix<double, 3, 4>::Zero()));
}

TEST(KittiObjectCalib, SyntheticFileWithCrlfAndBlankLines) {
  std::string text = "\n" + kCalib + "\n\n";
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const auto calib = ReadKittiObjectCalib(TempFile("crlf_calib.txt", crlf));
  EXPECT_EQ(calib.Tr_velo_to_cam(0, 1), -1.0);
  EXPECT_EQ(calib.Tr_velo_to_cam(2, 3), 0.3);
  // Velodyne x forward maps to camera z.
  const Eigen::Vector4d p = calib.T_cam_velo() * Eigen::Vector4d(10, 0, 0, 1);
  EXPECT_EQ(p.head<3>(), Eigen::Vector3d(0.1, 0.2, 10.3));
}

TEST(KittiObjectCalib, MalformedLinesNameFileAndLine) {
  const auto replace = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  struct Case {
    std::string name, text, expected;
  };
  const Case cases[] = {
      {"count", replace(kCalib, "R0_rect: 1 0 0 0 1 0 0 0 1", "R0_rect: 1 0 0 0 1 0 0 0"),
       ":5: R0_rect has 8 values, expected 9"},
      {"number", replace(kCalib, "P2: 700", "P2: 7x0"), ":3: P2: '7x0' is not a number"},
      {"nan", replace(kCalib, "P2: 700", "P2: nan"), ":3: P2: 'nan' is not finite"},
      {"unknown", kCalib + "R_rect: 1 0 0 0 1 0 0 0 1\n", ":8: unknown calibration key 'R_rect'"},
      {"twice", kCalib + "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n", ":8: P0 given twice (first on line 1)"},
      {"nocolon", replace(kCalib, "P3:", "P3"), ":4: expected 'KEY: values'"},
      {"missing", replace(kCalib, "Tr_imu_to_velo: 1 0 0 0 0 1 0 0 0 0 1 0\n", ""),
       ": missing calibration key 'Tr_imu_to_velo'"},
      {"rect", replace(kCalib, "R0_rect: 1 0 0 0 1 0 0 0 1", "R0_rect: 2 0 0 0 1 0 0 0 1"),
       ":5: R0_rect is not a rotation (not orthonormal to 1e-5, or a reflection)"},
      {"mirror", replace(kCalib, "R0_rect: 1 0 0 0 1 0 0 0 1", "R0_rect: -1 0 0 0 1 0 0 0 1"),
       ":5: R0_rect is not a rotation (not orthonormal to 1e-5, or a reflection)"},
      {"velo", replace(kCalib, "Tr_velo_to_cam: 0 -1 0", "Tr_velo_to_cam: 0 -1 74445"),
       ":6: Tr_velo_to_cam's left 3 x 3 block is not a rotation (not orthonormal to 1e-5, or a "
       "reflection)"},
      // Found by the fuzzer: finite values whose product overflows to infinity.
      {"huge",
       replace(replace(kCalib, "R0_rect: 1 0 0 0 1 0 0 0 1",
                       "R0_rect: 0.70710678 0.70710678 0 -0.70710678 0.70710678 0 0 0 1"),
               "0 -1 0 0.1 0 0 -1 0.2", "0 -1 0 1.7e308 0 0 -1 1.7e308"),
       ":6: Tr_velo_to_cam's translation is too large (R0_rect * Tr_velo_to_cam is not finite)"},
  };
  for (const Case& c : cases) {
    const fs::path path = TempFile("bad_calib_" + c.name + ".txt", c.text);
    const std::string error = ErrorOf([&] { (void)ReadKittiObjectCalib(path); });
    EXPECT_NE(error.find(path.string() + c.expected), std::string::npos) << c.name << ": " << error;
  }
  EXPECT_NE(ErrorOf([] { (void)ReadKittiObjectCalib("/nonexistent/calib.txt"); }), "");
}

TEST(KittiLabels, RealFrame000008) {
  const auto objects =
      ReadKittiLabels(testing::SharedDataDir() / "kitti_object/label_2/000008.txt");
  ASSERT_EQ(objects.size(), 10U);
  // "Car 0.00 1 2.04 334.85 178.94 624.50 372.04 1.57 1.50 3.68 -1.17 1.65 7.86 1.90"
  const KittiObject& car = objects[1];
  EXPECT_EQ(car.type, "Car");
  EXPECT_EQ(car.truncated, 0.0F);
  EXPECT_EQ(car.occluded, 1);
  EXPECT_FLOAT_EQ(car.alpha, 2.04F);
  EXPECT_EQ(car.box_2d, Eigen::Vector4f(334.85F, 178.94F, 624.50F, 372.04F));
  EXPECT_FLOAT_EQ(car.h, 1.57F);
  EXPECT_FLOAT_EQ(car.w, 1.50F);
  EXPECT_FLOAT_EQ(car.l, 3.68F);
  EXPECT_EQ(car.location, Eigen::Vector3f(-1.17F, 1.65F, 7.86F));
  EXPECT_FLOAT_EQ(car.rotation_y, 1.90F);
  EXPECT_FALSE(car.score.has_value());
  EXPECT_EQ(objects[6].type, "DontCare");
  EXPECT_EQ(objects[6].occluded, -1);
  EXPECT_FLOAT_EQ(objects[6].location.x(), -1000.0F);
}

TEST(KittiLabels, ScoreColumnTrailingSpacesBlankLinesAndEmptyFile) {
  const auto objects = ReadKittiLabels(TempFile(
      "score_labels.txt",
      "\nPedestrian 0 0 -2.38 0 296.0 0 494.0 1.91 0.6 0.65 -7.82 1.27 9.78 -3.06 0.75  \n\n"));
  ASSERT_EQ(objects.size(), 1U);
  EXPECT_EQ(objects[0].type, "Pedestrian");
  ASSERT_TRUE(objects[0].score.has_value());
  EXPECT_FLOAT_EQ(*objects[0].score, 0.75F);
  EXPECT_TRUE(ReadKittiLabels(TempFile("empty_labels.txt", "")).empty());
}

TEST(KittiLabels, MalformedLinesNameFileAndLine) {
  const std::string good =
      "Car 0.00 1 2.04 334.85 178.94 624.50 372.04 1.57 1.50 3.68 -1.17 1.65 7.86 1.90\n";
  struct Case {
    std::string name, text, expected;
  };
  const Case cases[] = {
      {"fields", good + "Car 0 1 2\n", ":2: 4 fields, expected 15 (16 with a score)"},
      {"number", good + good.substr(0, good.size() - 5) + "1.9O\n",
       ":2: rotation_y: '1.9O' is not a number"},
      {"occluded",
       "Car 0.00 7 2.04 334.85 178.94 624.50 372.04 1.57 1.50 3.68 -1.17 1.65 7.86 1.90\n",
       ":1: occluded: 7 is outside -1..3"},
      {"float_occluded",
       "Car 0.00 1.5 2.04 334.85 178.94 624.50 372.04 1.57 1.50 3.68 -1.17 1.65 7.86 1.90\n",
       ":1: occluded: '1.5' is not a number"},
  };
  for (const Case& c : cases) {
    const fs::path path = TempFile("bad_labels_" + c.name + ".txt", c.text);
    const std::string error = ErrorOf([&] { (void)ReadKittiLabels(path); });
    EXPECT_NE(error.find(path.string() + c.expected), std::string::npos) << c.name << ": " << error;
  }
}

TEST(PngSize, RealImagesOfBothSizes) {
  const auto a = ReadPngSize(testing::SharedDataDir() / "kitti_object/image_2/000000.png");
  EXPECT_EQ(a.width, 1224);
  EXPECT_EQ(a.height, 370);
  const auto b = ReadPngSize(testing::SharedDataDir() / "kitti_object/image_2/000008.png");
  EXPECT_EQ(b.width, 1242);
  EXPECT_EQ(b.height, 375);
}

TEST(PngSize, NotAPngOrTruncated) {
  EXPECT_NE(ErrorOf([] { (void)ReadPngSize(TempFile("short.png", "\x89PNG")); }).find("too short"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              (void)ReadPngSize(TempFile("text.png", std::string(30, 'x')));
            }).find("not a PNG"),
            std::string::npos);
}

}  // namespace
}  // namespace lidarclust::io
