#include "lidarclust/fusion/detection.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace lidarclust::fusion {
namespace {

bool EqualNoCase(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

float BoxArea(const Eigen::Vector4f& box) {
  return std::max(0.0F, box[2] - box[0]) * std::max(0.0F, box[3] - box[1]);
}

float BoxIou(const Eigen::Vector4f& a, const Eigen::Vector4f& b) {
  const float w = std::min(a[2], b[2]) - std::max(a[0], b[0]);
  const float h = std::min(a[3], b[3]) - std::max(a[1], b[1]);
  const float inter = w > 0.0F && h > 0.0F ? w * h : 0.0F;
  const float uni = BoxArea(a) + BoxArea(b) - inter;
  return uni > 0.0F ? inter / uni : 0.0F;
}

// Written here rather than with cv::dnn::NMSBoxes: OpenCV 4.6 has no per-class (batched)
// variant, and its ordering of equal scores is unspecified; this one is stable and testable.
std::vector<Detection> NonMaxSuppression(std::vector<Detection> detections, float iou_threshold) {
  if (!(iou_threshold >= 0.0F && iou_threshold <= 1.0F)) {
    throw std::invalid_argument("NonMaxSuppression: iou_threshold must be in [0, 1]");
  }
  std::vector<std::size_t> order(detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return detections[a].score > detections[b].score;
  });
  std::vector<Detection> kept;
  for (const std::size_t i : order) {
    const Detection& d = detections[i];
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return k.class_id == d.class_id && BoxIou(k.box, d.box) > iou_threshold;
    });
    if (!suppressed) kept.push_back(std::move(detections[i]));
  }
  return kept;
}

std::vector<Detection> KeepClasses(const std::vector<Detection>& detections,
                                   const std::vector<std::string>& class_names) {
  if (class_names.empty()) return detections;
  std::vector<Detection> out;
  for (const Detection& d : detections) {
    if (std::any_of(class_names.begin(), class_names.end(),
                    [&](const std::string& n) { return EqualNoCase(n, d.class_name); })) {
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace lidarclust::fusion
