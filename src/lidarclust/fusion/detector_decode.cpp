#include "lidarclust/fusion/detector_decode.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lidarclust::fusion {

Letterbox MakeLetterbox(const cv::Mat& image, cv::Size input, LetterboxPlacement placement,
                        int pad_value) {
  if (image.empty()) throw std::invalid_argument("MakeLetterbox: the image is empty");
  if (input.width <= 0 || input.height <= 0) {
    throw std::invalid_argument("MakeLetterbox: the input size must be positive");
  }
  Letterbox lb;
  lb.scale = std::min(static_cast<float>(input.width) / static_cast<float>(image.cols),
                      static_cast<float>(input.height) / static_cast<float>(image.rows));
  const cv::Size resized(std::min(input.width, static_cast<int>(image.cols * lb.scale)),
                         std::min(input.height, static_cast<int>(image.rows * lb.scale)));
  if (placement == LetterboxPlacement::kCentre) {
    // Whole-pixel padding, as YOLOv5's letterbox: the integer division is meant.
    const int pad_x_px = (input.width - resized.width) / 2;
    const int pad_y_px = (input.height - resized.height) / 2;
    lb.pad_x = static_cast<float>(pad_x_px);
    lb.pad_y = static_cast<float>(pad_y_px);
  }
  lb.image = cv::Mat(input, image.type(), cv::Scalar::all(pad_value));
  cv::Mat target = lb.image(cv::Rect(static_cast<int>(lb.pad_x), static_cast<int>(lb.pad_y),
                                     resized.width, resized.height));
  cv::resize(image, target, resized, 0.0, 0.0, cv::INTER_LINEAR);
  return lb;
}

std::string ClassName(const std::vector<std::string>& names, int id) {
  if (id >= 0 && static_cast<std::size_t>(id) < names.size()) {
    return names[static_cast<std::size_t>(id)];
  }
  return "class" + std::to_string(id);
}

namespace detail {

void AppendRow(const float* row, int num_classes, float cx, float cy, float w, float h,
               const DecodeParams& params, std::vector<Detection>& out) {
  const float objectness = row[4];
  const float* classes = row + 5;
  const int best = static_cast<int>(std::max_element(classes, classes + num_classes) - classes);
  const float score = objectness * classes[best];
  if (!(score >= params.score_threshold)) return;
  const float inv = 1.0F / params.scale;
  const auto clip = [](float v, int hi) { return std::clamp(v, 0.0F, static_cast<float>(hi)); };
  Detection d;
  d.box = {clip((cx - 0.5F * w - params.pad_x) * inv, params.image.width),
           clip((cy - 0.5F * h - params.pad_y) * inv, params.image.height),
           clip((cx + 0.5F * w - params.pad_x) * inv, params.image.width),
           clip((cy + 0.5F * h - params.pad_y) * inv, params.image.height)};
  d.class_id = best;
  d.class_name = ClassName(params.class_names, best);
  d.score = score;
  out.push_back(std::move(d));
}

cv::Mat RowsView(const cv::Mat& output, int min_columns) {
  if (output.type() != CV_32F) throw std::invalid_argument("YOLO output: expected float32");
  cv::Mat rows;
  if (output.dims == 3 && output.size[0] == 1) {
    rows = cv::Mat(output.size[1], output.size[2], CV_32F,
                   const_cast<void*>(static_cast<const void*>(output.ptr<float>())));
  } else if (output.dims == 2) {
    rows = output;
  } else {
    throw std::invalid_argument("YOLO output: expected 1 x N x C or N x C");
  }
  if (rows.cols < min_columns) {
    throw std::invalid_argument("YOLO output: " + std::to_string(rows.cols) +
                                " columns, expected at least " + std::to_string(min_columns));
  }
  return rows;
}

}  // namespace detail
}  // namespace lidarclust::fusion
