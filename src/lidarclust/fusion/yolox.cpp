#include "lidarclust/fusion/yolox.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lidarclust::fusion {

int YoloXRowCount(cv::Size input) {
  int rows = 0;
  for (const int s : kYoloXStrides) rows += (input.width / s) * (input.height / s);
  return rows;
}

std::vector<Detection> DecodeYoloX(const cv::Mat& output, const DecodeParams& params) {
  const cv::Mat rows = detail::RowsView(output, 6);
  if (rows.rows != YoloXRowCount(params.input)) {
    throw std::invalid_argument("DecodeYoloX: " + std::to_string(rows.rows) + " rows, expected " +
                                std::to_string(YoloXRowCount(params.input)) + " for the input");
  }
  const int num_classes = rows.cols - 5;
  std::vector<Detection> out;
  int r = 0;
  for (const int s : kYoloXStrides) {
    const int grid_w = params.input.width / s;
    const int grid_h = params.input.height / s;
    const auto stride = static_cast<float>(s);
    for (int gy = 0; gy < grid_h; ++gy) {
      for (int gx = 0; gx < grid_w; ++gx, ++r) {
        const float* row = rows.ptr<float>(r);
        if (row[4] < params.score_threshold) continue;  // score <= objectness
        detail::AppendRow(row, num_classes, (row[0] + static_cast<float>(gx)) * stride,
                          (row[1] + static_cast<float>(gy)) * stride, std::exp(row[2]) * stride,
                          std::exp(row[3]) * stride, params, out);
      }
    }
  }
  return out;
}

}  // namespace lidarclust::fusion
