// Detections from label_2 files (the oracle), from projected 3D boxes, and from the JSON / CSV
// formats, with malformed inputs.
#include "lidarclust/fusion/detection_files.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

std::filesystem::path KittiDir() { return testing::SharedDataDir() / "kitti_object"; }

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("lidarclust_fusion_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

/// The runtime_error message of reading `path`, or "" when it does not throw.
std::string ErrorOf(const std::filesystem::path& path) {
  try {
    (void)ReadDetectionsFile(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(DetectionFiles, Label2OracleDropsDontCare) {
  // 000008: six cars and four DontCare boxes.
  const auto dets = ReadKittiLabelDetections(KittiDir() / "label_2" / "000008.txt");
  ASSERT_EQ(dets.size(), 6U);
  for (const auto& d : dets) {
    EXPECT_EQ(d.class_name, "Car");
    EXPECT_EQ(d.class_id, 0);
    EXPECT_FLOAT_EQ(d.score, 1.0F);
  }
  // Second line: Car 0.00 1 2.04 334.85 178.94 624.50 372.04 ...
  EXPECT_FLOAT_EQ(dets[1].box[0], 334.85F);
  EXPECT_FLOAT_EQ(dets[1].box[3], 372.04F);
  EXPECT_EQ(ReadDetectionsFile(KittiDir() / "label_2" / "000008.txt").size(), 6U);
  EXPECT_EQ(KittiTypeIndex("Cyclist"), 5);
  EXPECT_EQ(KittiTypeIndex("PEDESTRIAN"), 3);  // the Argoverse conversion's spelling
  EXPECT_EQ(KittiTypeIndex("DontCare"), -1);
}

TEST(DetectionFiles, ProjectedBoxesMatchTheLabelledRectangles) {
  // The 2D boxes of label_2 are the image rectangles of the objects; the rectangles of the 3D
  // boxes projected with P2 should overlap them well for objects inside the image.
  const auto calib = io::ReadKittiObjectCalib(KittiDir() / "calib" / "000008.txt");
  const auto objects = io::ReadKittiLabels(KittiDir() / "label_2" / "000008.txt");
  const io::ImageSize size = io::ReadPngSize(KittiDir() / "image_2" / "000008.png");
  const auto labelled = DetectionsFromKittiLabels(objects);
  const auto projected = DetectionsFromProjectedBoxes(objects, calib.P2, size);
  ASSERT_EQ(projected.size(), labelled.size());
  for (std::size_t k = 0; k < labelled.size(); ++k) {
    EXPECT_GT(BoxIou(projected[k].box, labelled[k].box), 0.6F) << k;
    EXPECT_GE(projected[k].box[0], 0.0F);
    EXPECT_LE(projected[k].box[2], static_cast<float>(size.width));
  }
  // An object behind the camera is dropped.
  io::KittiObject behind = objects.front();
  behind.location.z() = -5.0F;
  EXPECT_TRUE(DetectionsFromProjectedBoxes({behind}, calib.P2, size).empty());
}

TEST(DetectionFiles, JsonObjectAndBareArray) {
  const auto path = WriteTemp("a.json", R"({"detections": [
      {"box": [10, 20, 30, 40.5], "class": "car", "score": 0.75, "class_id": 2},
      {"box": [0, 0, 5, 5], "class": "person"}]})");
  const auto dets = ReadDetectionsFile(path);
  ASSERT_EQ(dets.size(), 2U);
  EXPECT_EQ(dets[0].box, Eigen::Vector4f(10, 20, 30, 40.5F));
  EXPECT_EQ(dets[0].class_name, "car");
  EXPECT_EQ(dets[0].class_id, 2);
  EXPECT_FLOAT_EQ(dets[0].score, 0.75F);
  EXPECT_EQ(dets[1].class_id, -1);
  EXPECT_FLOAT_EQ(dets[1].score, 1.0F);
  const auto bare = WriteTemp("b.json", R"([{"box": [1, 2, 3, 4], "class": "bus"}])");
  ASSERT_EQ(ReadDetectionsJson(bare).size(), 1U);
  EXPECT_TRUE(ReadDetectionsJson(WriteTemp("c.json", "[]")).empty());
  std::filesystem::remove(path);
  std::filesystem::remove(bare);
}

TEST(DetectionFiles, MalformedJsonNamesTheFileAndTheDetection) {
  const auto bad_syntax = WriteTemp("d.json", "{\"detections\": [");
  EXPECT_NE(ErrorOf(bad_syntax).find(bad_syntax.string()), std::string::npos);
  const auto no_class = WriteTemp("e.json", R"([{"box": [1, 2, 3, 4]}])");
  EXPECT_NE(ErrorOf(no_class).find("detection 0"), std::string::npos);
  const auto short_box = WriteTemp("f.json", R"([{"box": [1, 2, 3], "class": "car"}])");
  EXPECT_NE(ErrorOf(short_box).find("\"box\""), std::string::npos);
  const auto inverted = WriteTemp("g.json", R"([{"box": [5, 2, 3, 4], "class": "car"}])");
  EXPECT_NE(ErrorOf(inverted).find("right < left"), std::string::npos);
  const auto no_list = WriteTemp("h.json", R"({"boxes": []})");
  EXPECT_NE(ErrorOf(no_list).find("detections"), std::string::npos);
  for (const auto& p : {bad_syntax, no_class, short_box, inverted, no_list})
    std::filesystem::remove(p);
}

TEST(DetectionFiles, CsvWithHeaderCommentsAndAnyColumnOrder) {
  const auto path = WriteTemp("a.csv",
                              "# made by hand\n"
                              "class, score, left, top, right, bottom, class_id\n"
                              "car, 0.5, 1, 2, 3, 4, 2\n"
                              "\n"
                              "person,0.25,10,20,30,40,0\r\n");
  const auto dets = ReadDetectionsFile(path);
  ASSERT_EQ(dets.size(), 2U);
  EXPECT_EQ(dets[0].box, Eigen::Vector4f(1, 2, 3, 4));
  EXPECT_EQ(dets[0].class_id, 2);
  EXPECT_EQ(dets[1].class_name, "person");
  EXPECT_FLOAT_EQ(dets[1].score, 0.25F);
  std::filesystem::remove(path);
  const auto minimal = WriteTemp("b.csv", "left,top,right,bottom,class\n0,0,1,1,car\n");
  ASSERT_EQ(ReadDetectionsCsv(minimal).size(), 1U);
  EXPECT_FLOAT_EQ(ReadDetectionsCsv(minimal)[0].score, 1.0F);
  std::filesystem::remove(minimal);
}

TEST(DetectionFiles, MalformedCsvNamesTheLine) {
  const auto missing = WriteTemp("c.csv", "left,top,right,class\n0,0,1,car\n");
  EXPECT_NE(ErrorOf(missing).find(":1: header lacks the column 'bottom'"), std::string::npos);
  const auto count = WriteTemp("d.csv", "left,top,right,bottom,class\n0,0,1,1\n");
  EXPECT_NE(ErrorOf(count).find(":2: 4 fields"), std::string::npos);
  const auto nan = WriteTemp("e.csv", "left,top,right,bottom,class\n0,nan,1,1,car\n");
  EXPECT_NE(ErrorOf(nan).find(":2: 'nan' is not a finite number"), std::string::npos);
  const auto text = WriteTemp("f.csv", "left,top,right,bottom,class\n0,x,1,1,car\n");
  EXPECT_NE(ErrorOf(text).find(":2:"), std::string::npos);
  const auto empty = WriteTemp("g.csv", "# nothing\n");
  EXPECT_NE(ErrorOf(empty).find("no header"), std::string::npos);
  const auto other = WriteTemp("h.yaml", "a: 1\n");
  EXPECT_NE(ErrorOf(other).find("unknown detections format"), std::string::npos);
  for (const auto& p : {missing, count, nan, text, empty, other}) std::filesystem::remove(p);
  EXPECT_THROW((void)ReadDetectionsFile("/nonexistent/boxes.json"), std::runtime_error);
}

}  // namespace
}  // namespace lidarclust::fusion
