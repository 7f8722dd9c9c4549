#include "lidarclust/core/roi.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "lidarclust/core/input_checks.hpp"

namespace lidarclust {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("RoiParams.") + what);
}

}  // namespace

void RoiParams::Validate() const {
  static constexpr const char* kAxis[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = kAxis[axis];
    Require(!std::isnan(box_min_m[axis]), "box_min_m." + name + " is NaN");
    Require(!std::isnan(box_max_m[axis]), "box_max_m." + name + " is NaN");
    std::string above = "box_min_m." + name;
    above += " is above box_max_m.";
    above += name;
    Require(box_min_m[axis] <= box_max_m[axis], above);
  }
  Require(!std::isnan(min_range_m) && min_range_m >= 0.0F, "min_range_m must be >= 0 (metres)");
  Require(!std::isnan(max_range_m) && max_range_m >= min_range_m,
          "max_range_m must be >= min_range_m (metres)");
  Require(!min_z_m.has_value() || std::isfinite(*min_z_m), "min_z_m must be finite (metres)");
}

namespace {

// The points index_of(0 .. count - 1) of `cloud` (in range) that lie in the region, in that order.
template <class IndexOf>
Indices Crop(const PointCloud& cloud, std::size_t count, const IndexOf& index_of,
             const RoiParams& params) {
  const double min_range_sq = static_cast<double>(params.min_range_m) * params.min_range_m;
  const double max_range_sq = static_cast<double>(params.max_range_m) * params.max_range_m;
  // Without a height crop, -inf keeps every finite z (the test below is strict).
  const float min_z = params.min_z_m.value_or(-std::numeric_limits<float>::infinity());
  const Point3f& lo = params.box_min_m;
  const Point3f& hi = params.box_max_m;

  Indices kept;
  kept.reserve(count);
  // The default region (an unbounded box and range band) keeps exactly the finite points above
  // min_z: for those every box and range test holds (a squared range of floats is finite in
  // double), and a NaN or infinite coordinate fails one. x - x is 0 only for a finite x.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (lo == Point3f::Constant(-kInf) && hi == Point3f::Constant(kInf) &&
      params.min_range_m == 0.0F && params.max_range_m == kInf) {
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t index = index_of(k);
      const Point3f& p = cloud.points[index];
      const float finite = (p.x() - p.x()) + (p.y() - p.y()) + (p.z() - p.z());
      if (finite == 0.0F && p.z() > min_z) kept.push_back(index);
    }
    return kept;
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t index = index_of(k);
    const Point3f& p = cloud.points[index];
    const double x = p.x();
    const double y = p.y();
    const double z = p.z();
    const double range_sq = x * x + y * y + z * z;
    // Every comparison is false for NaN; the range test also drops +-inf coordinates.
    const bool in_box = p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() &&
                        p.z() >= lo.z() && p.z() <= hi.z();
    const bool in_range =
        std::isfinite(range_sq) && range_sq >= min_range_sq && range_sq <= max_range_sq;
    if (in_box && in_range && p.z() > min_z) kept.push_back(index);
  }
  return kept;
}

}  // namespace

Indices CropToRoi(const PointCloud& cloud, const Indices& subset, const RoiParams& params) {
  params.Validate();
  detail::CheckSubsetInRange(cloud.size(), subset, "CropToRoi");
  return Crop(
      cloud, subset.size(), [&](std::size_t k) { return subset[k]; }, params);
}

Indices CropToRoi(const PointCloud& cloud, const RoiParams& params) {
  params.Validate();
  return Crop(
      cloud, cloud.size(), [](std::size_t k) { return static_cast<std::uint32_t>(k); }, params);
}

}  // namespace lidarclust
