#pragma once
/// 2D object detectors: an interface, and YOLOX / YOLOv5 ONNX models run with OpenCV's DNN
/// module (letterbox, forward pass, decoding, score threshold, class filter, NMS per class).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "lidarclust/fusion/detection.hpp"
#include "lidarclust/fusion/detector_decode.hpp"

namespace lidarclust::fusion {

/// A detector: from a BGR 8-bit image to detections in its pixels.
class Detector {
 public:
  virtual ~Detector() = default;
  /// Detections in `bgr_image` (CV_8UC3), in decreasing score.
  [[nodiscard]] virtual std::vector<Detection> Detect(const cv::Mat& bgr_image) = 0;
};

/// The output layout of an ONNX detector (and its matching preprocessing).
enum class DetectorLayout {
  /// YOLOX: 416 x 416, BGR 0-255, letterbox at the top-left, anchor-point rows to decode.
  kYoloX,
  /// YOLOv5 export: 640 x 640, RGB 0-1, letterbox centred, rows already in input pixels.
  kYoloV5,
};

/// The layout of a name ("yolox", "yolov5"); std::invalid_argument for any other.
[[nodiscard]] DetectorLayout ParseDetectorLayout(const std::string& name);

/// Settings of an ONNX detector.
struct DetectorParams {
  /// The .onnx model file.
  std::filesystem::path model_path;
  /// Class names, one per line (empty: `coco_classes.txt` beside the model if present, else
  /// the 80 COCO names).
  std::filesystem::path class_names_path;
  /// Output layout and preprocessing.
  DetectorLayout layout = DetectorLayout::kYoloX;
  /// Network input size, pixels (0: the layout's own, 416 for YOLOX, 640 for YOLOv5).
  int input_size = 0;
  /// Detections scoring below this (objectness x class score) are dropped ([0, 1]).
  float score_threshold = 0.3F;
  /// Same-class detections overlapping a better one by more than this IoU are dropped ([0, 1]).
  float nms_iou_threshold = 0.45F;
  /// Only these classes are kept (case-insensitive; empty keeps all): road users.
  std::vector<std::string> keep_classes = {"person",     "bicycle", "car",  "motorbike",
                                           "motorcycle", "bus",     "truck"};

  /// The input size in use (input_size, or the layout's default), pixels.
  [[nodiscard]] int InputSize() const;
  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// Reads class names, one per line (blank lines ignored at the end). Throws
/// std::runtime_error naming the file when unreadable.
[[nodiscard]] std::vector<std::string> ReadClassNames(const std::filesystem::path& path);

/// The 80 COCO class names in the order of the YOLO models.
[[nodiscard]] std::vector<std::string> CocoClassNames();

/// A YOLOX or YOLOv5 ONNX model through cv::dnn.
class OnnxDetector final : public Detector {
 public:
  /// Loads the model. Throws std::invalid_argument for bad params and std::runtime_error naming
  /// the file when the model cannot be read.
  explicit OnnxDetector(DetectorParams params);
  /// See Detector::Detect. Throws std::invalid_argument for an empty or non-8-bit BGR image.
  [[nodiscard]] std::vector<Detection> Detect(const cv::Mat& bgr_image) override;
  /// The raw network output for an image, and the letterbox used (for tests and benches).
  [[nodiscard]] cv::Mat Forward(const cv::Mat& bgr_image, Letterbox& letterbox);
  /// The settings in use (class names resolved).
  [[nodiscard]] const DetectorParams& Params() const { return params_; }

 private:
  DetectorParams params_;
  std::vector<std::string> class_names_;
  cv::dnn::Net net_;
};

/// Post-processing of a raw output: decode (by layout), class filter, NMS per class.
[[nodiscard]] std::vector<Detection> PostProcess(const cv::Mat& output, const Letterbox& letterbox,
                                                 cv::Size image_size, const DetectorParams& params,
                                                 const std::vector<std::string>& class_names);

}  // namespace lidarclust::fusion
