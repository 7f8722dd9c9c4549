#include "lidarclust/fusion/yolov5.hpp"

namespace lidarclust::fusion {

std::vector<Detection> DecodeYoloV5(const cv::Mat& output, const DecodeParams& params) {
  const cv::Mat rows = detail::RowsView(output, 6);
  const int num_classes = rows.cols - 5;
  std::vector<Detection> out;
  for (int r = 0; r < rows.rows; ++r) {
    const float* row = rows.ptr<float>(r);
    if (row[4] < params.score_threshold) continue;  // score <= objectness
    detail::AppendRow(row, num_classes, row[0], row[1], row[2], row[3], params, out);
  }
  return out;
}

}  // namespace lidarclust::fusion
