#pragma once
/// YOLOX output decoding (Ge et al., "YOLOX: Exceeding YOLO Series in 2021", arXiv 2107.08430;
/// the demo's `demo_postprocess`): one row per anchor point of the stride-8, 16 and 32 grids,
/// (x, y, log w, log h) relative to the grid cell, objectness and class scores (sigmoids).

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "lidarclust/fusion/detector_decode.hpp"

namespace lidarclust::fusion {

/// The strides of YOLOX's three output levels, pixels.
inline constexpr std::array<int, 3> kYoloXStrides{8, 16, 32};

/// Rows of a YOLOX output for an input size: sum over strides of (w / s) x (h / s).
[[nodiscard]] int YoloXRowCount(cv::Size input);

/// Decodes a YOLOX output (1 x N x (5 + C) or N x (5 + C), float32, N = YoloXRowCount): for
/// the anchor point (gx, gy) of stride s, centre = ((x + gx) s, (y + gy) s), size =
/// (exp(w) s, exp(h) s), score = objectness x best class score; rows below the score threshold
/// dropped, boxes mapped back through the letterbox and clipped. No NMS. Throws
/// std::invalid_argument when N does not match the input size.
[[nodiscard]] std::vector<Detection> DecodeYoloX(const cv::Mat& output, const DecodeParams& params);

}  // namespace lidarclust::fusion
