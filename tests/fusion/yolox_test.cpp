// YOLOX and YOLOv5 decoding on synthetic output tensors with known boxes, the letterbox, the
// post-processing, and the real YOLOX-Nano model on KITTI frame 000008.
#include "lidarclust/fusion/yolox.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/fusion/detector.hpp"
#include "lidarclust/fusion/yolov5.hpp"
#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

constexpr int kColumns = 85;  // cx, cy, w, h, objectness, 80 classes

/// Sets one output row: raw box values, objectness and one class score.
void SetRow(cv::Mat& out, int row, std::array<float, 4> box, float objectness, int cls,
            float score) {
  float* p = out.ptr<float>(0) + static_cast<std::ptrdiff_t>(row) * kColumns;
  for (int i = 0; i < 4; ++i) p[i] = box[static_cast<std::size_t>(i)];
  p[4] = objectness;
  p[5 + cls] = score;
}

cv::Mat Output(int rows) {
  const int sizes[] = {1, rows, kColumns};
  return cv::Mat(3, sizes, CV_32F, cv::Scalar(0.0F));
}

void ExpectBox(const Detection& d, float l, float t, float r, float b) {
  EXPECT_NEAR(d.box[0], l, 1e-3F);
  EXPECT_NEAR(d.box[1], t, 1e-3F);
  EXPECT_NEAR(d.box[2], r, 1e-3F);
  EXPECT_NEAR(d.box[3], b, 1e-3F);
}

TEST(YoloX, RowCountOfTheThreeGrids) {
  EXPECT_EQ(YoloXRowCount({416, 416}), 52 * 52 + 26 * 26 + 13 * 13);  // 3549, the README's N
  EXPECT_EQ(YoloXRowCount({640, 640}), 8400);
}

TEST(YoloX, DecodesKnownBoxesOnEachStride) {
  cv::Mat out = Output(3549);
  // Stride 8, cell (gx 10, gy 5), row 5 * 52 + 10: centre ((0.5 + 10) 8, (0.25 + 5) 8) =
  // (84, 42), size (4 x 8, 2 x 8) = (32, 16); score 0.9 x 0.8.
  SetRow(out, 5 * 52 + 10, {0.5F, 0.25F, std::log(4.0F), std::log(2.0F)}, 0.9F, 2, 0.8F);
  // Stride 16, the last cell (25, 25): centre (400, 400), size (16, 16).
  SetRow(out, 2704 + 25 * 26 + 25, {0.0F, 0.0F, 0.0F, 0.0F}, 0.5F, 7, 0.9F);
  // Stride 32, cell (3, 7): centre (96, 224), size (64, 96); score 0.6 x 0.5 = 0.3.
  SetRow(out, 2704 + 676 + 7 * 13 + 3, {0.0F, 0.0F, std::log(2.0F), std::log(3.0F)}, 0.6F, 0, 0.5F);
  // Below the threshold: 0.2 x 0.9.
  SetRow(out, 100, {0.0F, 0.0F, 0.0F, 0.0F}, 0.2F, 0, 0.9F);
  DecodeParams p;
  p.score_threshold = 0.25F;
  p.class_names = CocoClassNames();
  p.input = {416, 416};
  p.scale = 0.5F;  // an 832 x 832 image
  p.image = {832, 832};
  const std::vector<Detection> d = DecodeYoloX(out, p);
  ASSERT_EQ(d.size(), 3U);
  ExpectBox(d[0], (84 - 16) / 0.5F, (42 - 8) / 0.5F, (84 + 16) / 0.5F, (42 + 8) / 0.5F);
  EXPECT_EQ(d[0].class_name, "car");
  EXPECT_NEAR(d[0].score, 0.72F, 1e-6F);
  ExpectBox(d[1], 784, 784, 816, 816);
  EXPECT_EQ(d[1].class_name, "truck");
  ExpectBox(d[2], 128, 352, 256, 544);
  EXPECT_EQ(d[2].class_id, 0);
  // Boxes are clipped to the image.
  p.image = {800, 800};
  EXPECT_FLOAT_EQ(DecodeYoloX(out, p)[1].box[2], 800.0F);
  // A tensor of the wrong size for the input is an error.
  p.input = {640, 640};
  EXPECT_THROW((void)DecodeYoloX(out, p), std::invalid_argument);
}

TEST(YoloV5, DecodesRowsInInputPixelsThroughACentredLetterbox) {
  cv::Mat out = Output(3);
  // A 1280 x 640 image in 640 x 640: scale 0.5, 160 px of padding above.
  SetRow(out, 0, {320, 260, 64, 32}, 0.8F, 7, 0.9F);
  SetRow(out, 1, {10, 10, 4, 4}, 0.1F, 2, 0.9F);  // 0.09: dropped
  SetRow(out, 2, {600, 500, 100, 100}, 0.9F, 80 - 1, 0.5F);
  DecodeParams p;
  p.score_threshold = 0.25F;
  p.class_names = CocoClassNames();
  p.input = {640, 640};
  p.scale = 0.5F;
  p.pad_y = 160.0F;
  p.image = {1280, 640};
  const std::vector<Detection> d = DecodeYoloV5(out, p);
  ASSERT_EQ(d.size(), 2U);
  ExpectBox(d[0], 576, 168, 704, 232);
  EXPECT_EQ(d[0].class_name, "truck");
  EXPECT_NEAR(d[0].score, 0.72F, 1e-6F);
  ExpectBox(d[1], 1100, 580, 1280, 640);  // clipped at the right and the bottom
  EXPECT_EQ(d[1].class_name, "toothbrush");
  const cv::Mat narrow(2, 5, CV_32F, cv::Scalar(0.0F));
  EXPECT_THROW((void)DecodeYoloV5(narrow, p), std::invalid_argument);
}

TEST(Letterbox, TopLeftAndCentredPlacement) {
  const cv::Mat image(50, 100, CV_8UC3, cv::Scalar(7, 7, 7));
  const Letterbox tl = MakeLetterbox(image, {64, 64}, LetterboxPlacement::kTopLeft);
  EXPECT_FLOAT_EQ(tl.scale, 0.64F);
  EXPECT_EQ(tl.image.size(), cv::Size(64, 64));
  EXPECT_EQ(tl.image.at<cv::Vec3b>(0, 0)[0], 7);
  EXPECT_EQ(tl.image.at<cv::Vec3b>(31, 63)[1], 7);
  EXPECT_EQ(tl.image.at<cv::Vec3b>(32, 0)[2], 114);  // resized to 64 x 32: padding below
  const Letterbox c = MakeLetterbox(image, {64, 64}, LetterboxPlacement::kCentre);
  EXPECT_FLOAT_EQ(c.pad_x, 0.0F);
  EXPECT_FLOAT_EQ(c.pad_y, 16.0F);
  EXPECT_EQ(c.image.at<cv::Vec3b>(15, 10)[0], 114);
  EXPECT_EQ(c.image.at<cv::Vec3b>(16, 10)[0], 7);
  EXPECT_EQ(c.image.at<cv::Vec3b>(48, 10)[0], 114);
  EXPECT_THROW((void)MakeLetterbox(cv::Mat(), {64, 64}, LetterboxPlacement::kTopLeft),
               std::invalid_argument);
  EXPECT_THROW((void)MakeLetterbox(image, {0, 64}, LetterboxPlacement::kTopLeft),
               std::invalid_argument);
}

TEST(YoloX, PostProcessFiltersClassesThenSuppressesPerClass) {
  cv::Mat out = Output(3549);
  SetRow(out, 5 * 52 + 10, {0.5F, 0.5F, std::log(4.0F), std::log(4.0F)}, 0.9F, 2, 0.9F);
  SetRow(out, 5 * 52 + 11, {0.0F, 0.5F, std::log(4.0F), std::log(4.0F)}, 0.9F, 2, 0.8F);
  SetRow(out, 5 * 52 + 12, {0.0F, 0.5F, std::log(4.0F), std::log(4.0F)}, 0.9F, 0, 0.7F);
  SetRow(out, 30 * 52 + 30, {0.0F, 0.0F, 0.0F, 0.0F}, 0.9F, 9, 0.9F);  // traffic light
  DetectorParams params;
  params.model_path = "unused.onnx";
  Letterbox lb;
  lb.scale = 1.0F;
  const auto d = PostProcess(out, lb, {416, 416}, params, CocoClassNames());
  // The two cars 4 px apart (IoU 28 / 36 > 0.45) become one; the person stays; the traffic
  // light is not a road user.
  ASSERT_EQ(d.size(), 2U);
  EXPECT_EQ(d[0].class_name, "car");
  EXPECT_NEAR(d[0].score, 0.81F, 1e-6F);
  EXPECT_EQ(d[1].class_name, "person");
}

TEST(Detector, ParamsAndMissingModel) {
  DetectorParams p;
  EXPECT_THROW(p.Validate(), std::invalid_argument);  // no model
  p.model_path = "/nonexistent/model.onnx";
  p.Validate();
  EXPECT_EQ(p.InputSize(), 416);
  p.layout = ParseDetectorLayout("yolov5");
  EXPECT_EQ(p.InputSize(), 640);
  p.input_size = 100;
  EXPECT_THROW(p.Validate(), std::invalid_argument);  // not a multiple of 32
  p.input_size = 0;
  p.score_threshold = 2.0F;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p.score_threshold = 0.3F;
  EXPECT_THROW(OnnxDetector{p}, std::runtime_error);
  EXPECT_THROW((void)ParseDetectorLayout("ssd"), std::invalid_argument);
  EXPECT_EQ(CocoClassNames().size(), 80U);
}

TEST(YoloX, NanoFindsTheLabelledCarsOfFrame000008) {
  const auto data = testing::SharedDataDir();
  DetectorParams p;
  p.model_path = data / "models" / "yolox_nano" / "yolox_nano.onnx";
  OnnxDetector detector(p);
  const cv::Mat image = cv::imread((data / "kitti_object" / "image_2" / "000008.png").string());
  ASSERT_FALSE(image.empty());
  const std::vector<Detection> found = detector.Detect(image);
  const auto objects = io::ReadKittiLabels(data / "kitti_object" / "label_2" / "000008.txt");
  int matched_untruncated = 0;
  for (const io::KittiObject& o : objects) {
    if (o.type != "Car") continue;
    float best_iou = 0.0F;
    const Detection* best = nullptr;
    for (const Detection& d : found) {
      if (d.class_name == "car" && BoxIou(d.box, o.box_2d) > best_iou) {
        best_iou = BoxIou(d.box, o.box_2d);
        best = &d;
      }
    }
    ASSERT_NE(best, nullptr);
    EXPECT_GT(best_iou, 0.5F) << "car at " << o.box_2d.transpose();
    if (o.truncated < 0.5F) {  // the five cars inside the image
      EXPECT_GE(best->score, 0.5F);
      EXPECT_LE(best->score, 0.9F);
      ++matched_untruncated;
    }
  }
  EXPECT_EQ(matched_untruncated, 5);
  for (std::size_t k = 1; k < found.size(); ++k) EXPECT_LE(found[k].score, found[k - 1].score);
}

}  // namespace
}  // namespace lidarclust::fusion
