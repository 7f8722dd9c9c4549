#pragma once
/// YOLOv5 ONNX export layout (ultralytics/yolov5 `export.py`, Detect head in inference mode):
/// 1 x 25200 x 85 at 640 x 640, each row (cx, cy, w, h) already in pixels of the letterboxed
/// input, objectness and 80 class scores (sigmoids).

#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/fusion/detector_decode.hpp"

namespace lidarclust::fusion {

/// Decodes a YOLOv5 output (1 x N x (5 + C) or N x (5 + C), float32, any N): score =
/// objectness x best class score; rows below the score threshold dropped, boxes mapped back
/// through the letterbox and clipped. No NMS.
[[nodiscard]] std::vector<Detection> DecodeYoloV5(const cv::Mat& output,
                                                  const DecodeParams& params);

}  // namespace lidarclust::fusion
