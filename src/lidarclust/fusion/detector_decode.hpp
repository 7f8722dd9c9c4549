#pragma once
/// What the YOLO decoders share: the letterbox that maps an image to the network input, and
/// the settings that turn network rows into detections in the original image's pixels.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/fusion/detection.hpp"

namespace lidarclust::fusion {

/// Where the resized image sits inside the network input.
enum class LetterboxPlacement {
  /// At the top-left corner, padding right and below (YOLOX's preproc).
  kTopLeft,
  /// Centred, padding split between both sides (YOLOv5's letterbox).
  kCentre,
};

/// An image resized keeping its aspect ratio into a padded network input.
struct Letterbox {
  /// The padded input, same type as the source image.
  cv::Mat image;
  /// Input pixels per source pixel.
  float scale = 1.0F;
  /// Padding before the resized image, input pixels: left, top.
  float pad_x = 0.0F, pad_y = 0.0F;
};

/// Resizes `image` by min(input.width / cols, input.height / rows) (bilinear) and places it
/// in an `input`-sized image filled with `pad_value`. Throws std::invalid_argument for an empty
/// image or a non-positive input size.
[[nodiscard]] Letterbox MakeLetterbox(const cv::Mat& image, cv::Size input,
                                      LetterboxPlacement placement, int pad_value = 114);

/// How network rows become detections.
struct DecodeParams {
  /// Rows whose score (objectness x best class score) is below this are dropped ([0, 1]).
  float score_threshold = 0.3F;
  /// Class names by index (a missing name reads "class<N>").
  std::vector<std::string> class_names;
  /// The network input size, pixels.
  cv::Size input{416, 416};
  /// The letterbox of the image (scale and padding), to map boxes back.
  float scale = 1.0F;
  /// See scale.
  float pad_x = 0.0F, pad_y = 0.0F;
  /// The original image size; boxes are clipped to it.
  cv::Size image{0, 0};
};

/// The name of class `id` in `names`, "class<id>" when there is none.
[[nodiscard]] std::string ClassName(const std::vector<std::string>& names, int id);

namespace detail {

/// One decoded row in input pixels (cx, cy, w, h), its objectness and class scores.
/// Appends the detection (mapped to the image, clipped) when its score passes.
void AppendRow(const float* row, int num_classes, float cx, float cy, float w, float h,
               const DecodeParams& params, std::vector<Detection>& out);

/// The rows x columns view of a 1xNxC or NxC float output; throws std::invalid_argument when
/// it is neither or has fewer than `min_columns` columns.
[[nodiscard]] cv::Mat RowsView(const cv::Mat& output, int min_columns);

}  // namespace detail
}  // namespace lidarclust::fusion
