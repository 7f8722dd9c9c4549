#include "lidarclust/fusion/detector.hpp"

#include <fstream>
#include <stdexcept>

#include "lidarclust/fusion/yolov5.hpp"
#include "lidarclust/fusion/yolox.hpp"

namespace lidarclust::fusion {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("DetectorParams.") + what);
}

}  // namespace

DetectorLayout ParseDetectorLayout(const std::string& name) {
  if (name == "yolox") return DetectorLayout::kYoloX;
  if (name == "yolov5") return DetectorLayout::kYoloV5;
  throw std::invalid_argument("detector layout '" + name + "' is unknown (known: yolox, yolov5)");
}

int DetectorParams::InputSize() const {
  if (input_size > 0) return input_size;
  return layout == DetectorLayout::kYoloX ? 416 : 640;
}

void DetectorParams::Validate() const {
  Require(!model_path.empty(), "model_path is empty");
  Require(input_size >= 0, "input_size must be >= 0 (pixels; 0 = the layout's own)");
  Require(InputSize() % 32 == 0, "input_size must be a multiple of 32 (the largest stride)");
  Require(score_threshold >= 0.0F && score_threshold <= 1.0F, "score_threshold must be in [0, 1]");
  Require(nms_iou_threshold >= 0.0F && nms_iou_threshold <= 1.0F,
          "nms_iou_threshold must be in [0, 1]");
}

std::vector<std::string> ReadClassNames(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read the class names");
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    names.push_back(line);
  }
  while (!names.empty() && names.back().empty()) names.pop_back();
  return names;
}

std::vector<std::string> CocoClassNames() {
  return {"person",        "bicycle",       "car",           "motorbike",
          "aeroplane",     "bus",           "train",         "truck",
          "boat",          "traffic light", "fire hydrant",  "stop sign",
          "parking meter", "bench",         "bird",          "cat",
          "dog",           "horse",         "sheep",         "cow",
          "elephant",      "bear",          "zebra",         "giraffe",
          "backpack",      "umbrella",      "handbag",       "tie",
          "suitcase",      "frisbee",       "skis",          "snowboard",
          "sports ball",   "kite",          "baseball bat",  "baseball glove",
          "skateboard",    "surfboard",     "tennis racket", "bottle",
          "wine glass",    "cup",           "fork",          "knife",
          "spoon",         "bowl",          "banana",        "apple",
          "sandwich",      "orange",        "broccoli",      "carrot",
          "hot dog",       "pizza",         "donut",         "cake",
          "chair",         "sofa",          "pottedplant",   "bed",
          "diningtable",   "toilet",        "tvmonitor",     "laptop",
          "mouse",         "remote",        "keyboard",      "cell phone",
          "microwave",     "oven",          "toaster",       "sink",
          "refrigerator",  "book",          "clock",         "vase",
          "scissors",      "teddy bear",    "hair drier",    "toothbrush"};
}

OnnxDetector::OnnxDetector(DetectorParams params) : params_(std::move(params)) {
  params_.Validate();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(params_.model_path, ec)) {
    throw std::runtime_error(params_.model_path.string() + ": model file not found");
  }
  try {
    net_ = cv::dnn::readNetFromONNX(params_.model_path.string());
  } catch (const cv::Exception& e) {
    throw std::runtime_error(params_.model_path.string() + ": cannot load the ONNX model (" +
                             e.what() + ")");
  }
  if (net_.empty()) throw std::runtime_error(params_.model_path.string() + ": empty network");
  std::filesystem::path names = params_.class_names_path;
  if (names.empty()) {
    const auto beside = params_.model_path.parent_path() / "coco_classes.txt";
    if (std::filesystem::is_regular_file(beside, ec)) names = beside;
  }
  class_names_ = names.empty() ? CocoClassNames() : ReadClassNames(names);
  params_.class_names_path = names;
}

cv::Mat OnnxDetector::Forward(const cv::Mat& bgr_image, Letterbox& letterbox) {
  if (bgr_image.empty() || bgr_image.type() != CV_8UC3) {
    throw std::invalid_argument("OnnxDetector: expected a non-empty 8-bit BGR image");
  }
  const int size = params_.InputSize();
  const bool yolox = params_.layout == DetectorLayout::kYoloX;
  letterbox = MakeLetterbox(bgr_image, {size, size},
                            yolox ? LetterboxPlacement::kTopLeft : LetterboxPlacement::kCentre);
  // YOLOX takes BGR 0-255 as is; YOLOv5 takes RGB scaled to 0-1.
  const cv::Mat blob = cv::dnn::blobFromImage(letterbox.image, yolox ? 1.0 : 1.0 / 255.0,
                                              cv::Size(), cv::Scalar(), /*swapRB=*/!yolox,
                                              /*crop=*/false, CV_32F);
  net_.setInput(blob);
  return net_.forward().clone();
}

std::vector<Detection> OnnxDetector::Detect(const cv::Mat& bgr_image) {
  Letterbox letterbox;
  const cv::Mat output = Forward(bgr_image, letterbox);
  return PostProcess(output, letterbox, bgr_image.size(), params_, class_names_);
}

std::vector<Detection> PostProcess(const cv::Mat& output, const Letterbox& letterbox,
                                   cv::Size image_size, const DetectorParams& params,
                                   const std::vector<std::string>& class_names) {
  DecodeParams decode;
  decode.score_threshold = params.score_threshold;
  decode.class_names = class_names;
  decode.input = {params.InputSize(), params.InputSize()};
  decode.scale = letterbox.scale;
  decode.pad_x = letterbox.pad_x;
  decode.pad_y = letterbox.pad_y;
  decode.image = image_size;
  std::vector<Detection> raw = params.layout == DetectorLayout::kYoloX
                                   ? DecodeYoloX(output, decode)
                                   : DecodeYoloV5(output, decode);
  return NonMaxSuppression(KeepClasses(raw, params.keep_classes), params.nms_iou_threshold);
}

}  // namespace lidarclust::fusion
