#include "lidarclust/io/cloud_builder.hpp"

#include <cstring>
#include <numeric>

namespace lidarclust::io::detail {

CloudBuilder::CloudBuilder(std::size_t capacity, Channels channels) : channels_(channels) {
  out_.cloud.points.reserve(capacity);
  out_.file_index.reserve(capacity);
  if (channels.intensity) out_.cloud.intensity.reserve(capacity);
  if (channels.labels) out_.labels.reserve(capacity);
  if (channels.colors) out_.colors.reserve(capacity);
}

LoadedCloud CloudBuilder::Finish(std::size_t width, std::size_t height) && {
  out_.width = width;
  out_.height = height;
  return std::move(out_);
}

namespace {

// Copies one field of n records into floats `dst_stride` floats apart, with the type switch
// outside the loop so that each loop is a plain strided copy.
void GatherFloats(const char* src, const FieldRef& f, std::size_t n, float* dst,
                  std::size_t dst_stride) {
  src += f.offset;
  if (f.type == ScalarType::kFloat32) {
    for (std::size_t i = 0; i < n; ++i) std::memcpy(dst + i * dst_stride, src + i * f.stride, 4);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) dst[i * dst_stride] = LoadAsFloat(src + i * f.stride, f.type);
}

// Whether x, y and z are float32 at consecutive offsets of one stride (KITTI .bin, most PCD and
// PLY files), so that each record's coordinates are one 12-byte copy.
bool PackedXyz(const BinaryLayout& layout) {
  return layout.x.type == ScalarType::kFloat32 && layout.y.type == ScalarType::kFloat32 &&
         layout.z.type == ScalarType::kFloat32 && layout.y.stride == layout.x.stride &&
         layout.z.stride == layout.x.stride && layout.y.offset == layout.x.offset + 4 &&
         layout.z.offset == layout.x.offset + 8;
}

// A float32 reflectance or intensity as the cloud keeps it: a non-finite value reads as 0.
float FiniteOrZero(float v) { return std::isfinite(v) ? v : 0.0F; }

// The coordinates of packed records, and the float32 intensity of the same records into
// `intensity_out` when `intensity` is given, in one pass; returns whether every coordinate is
// finite (x - x is exactly 0 for a finite x and NaN otherwise; a NaN stays in the sum).
bool GatherPackedXyz(const char* base, const BinaryLayout& layout, std::size_t n, float* xyz,
                     const FieldRef* intensity, float* intensity_out) {
  const char* src = base + layout.x.offset;
  const char* value = intensity != nullptr ? base + intensity->offset : nullptr;
  const std::size_t stride = layout.x.stride;
  float non_finite = 0.0F;
  for (std::size_t i = 0; i < n; ++i, src += stride, xyz += 3) {
    std::memcpy(xyz, src, 12);
    non_finite += (xyz[0] - xyz[0]) + (xyz[1] - xyz[1]) + (xyz[2] - xyz[2]);
    if (value != nullptr) {
      float v = 0.0F;
      std::memcpy(&v, value + i * stride, 4);
      intensity_out[i] = FiniteOrZero(v);
    }
  }
  return non_finite == 0.0F;
}

// Keeps the points with finite x, y and z (in order, with their channels) and records their
// file indices; the common case of no such point costs one pass over the coordinates, or none
// when the caller already knows (`all_finite`).
void DropNonFinite(LoadedCloud* c, bool all_finite) {
  auto& points = c->cloud.points;
  const std::size_t n = points.size();
  std::size_t first_bad = all_finite ? n : 0;
  while (first_bad < n && points[first_bad].allFinite()) ++first_bad;
  c->file_index.resize(n);
  std::iota(c->file_index.begin(), c->file_index.end(), 0U);
  if (first_bad == n) return;
  auto& intensity = c->cloud.intensity;
  std::size_t kept = first_bad;
  for (std::size_t i = first_bad; i < n; ++i) {
    if (!points[i].allFinite()) continue;
    points[kept] = points[i];
    if (!intensity.empty()) intensity[kept] = intensity[i];
    if (!c->labels.empty()) c->labels[kept] = c->labels[i];
    if (!c->colors.empty()) c->colors[kept] = c->colors[i];
    c->file_index[kept] = static_cast<std::uint32_t>(i);
    ++kept;
  }
  c->dropped_non_finite = n - kept;
  points.resize(kept);
  c->file_index.resize(kept);
  if (!intensity.empty()) intensity.resize(kept);
  if (!c->labels.empty()) c->labels.resize(kept);
  if (!c->colors.empty()) c->colors.resize(kept);
}

}  // namespace

LoadedCloud DecodeBinaryPoints(std::string_view data, std::size_t n, const BinaryLayout& layout,
                               std::size_t width, std::size_t height) {
  // Field by field into the final arrays, then one compaction pass for non-finite points.
  LoadedCloud out;
  out.width = width;
  out.height = height;
  // No records: nothing to gather (and no pointer to offset: an empty cloud's data() is null).
  if (n == 0) return out;
  const char* base = data.data();
  out.cloud.points.resize(n);
  float* xyz = out.cloud.points.empty() ? nullptr : out.cloud.points.front().data();
  static_assert(sizeof(Point3f) == 3 * sizeof(float), "points are packed x, y, z floats");
  // The intensity in the coordinates' pass when it is a float32 of the same packed records.
  const bool packed = PackedXyz(layout);
  const bool packed_intensity = packed && layout.intensity &&
                                layout.intensity->type == ScalarType::kFloat32 &&
                                layout.intensity->stride == layout.x.stride;
  if (layout.intensity) out.cloud.intensity.resize(n);
  bool all_finite = false;
  if (packed) {
    all_finite =
        GatherPackedXyz(base, layout, n, xyz, packed_intensity ? &*layout.intensity : nullptr,
                        out.cloud.intensity.data());
  } else {
    GatherFloats(base, layout.x, n, xyz, 3);
    GatherFloats(base, layout.y, n, xyz + 1, 3);
    GatherFloats(base, layout.z, n, xyz + 2, 3);
  }
  if (layout.intensity && !packed_intensity) {
    GatherFloats(base, *layout.intensity, n, out.cloud.intensity.data(), 1);
    for (float& v : out.cloud.intensity) v = FiniteOrZero(v);
  }
  if (layout.label) {
    out.labels.resize(n);
    const FieldRef& f = *layout.label;
    for (std::size_t i = 0; i < n; ++i)
      out.labels[i] = LoadLabel(base + f.offset + i * f.stride, f.type);
  }
  if (layout.packed_rgb) {
    out.colors.resize(n);
    const FieldRef& f = *layout.packed_rgb;
    for (std::size_t i = 0; i < n; ++i)
      out.colors[i] = UnpackRgb(LoadBits32(base + f.offset + i * f.stride));
  } else if (layout.red) {
    out.colors.resize(n);
    const FieldRef* rgb[3] = {&*layout.red, &*layout.green, &*layout.blue};
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        out.colors[i][k] = static_cast<std::uint8_t>(base[rgb[k]->offset + i * rgb[k]->stride]);
      }
    }
  }
  DropNonFinite(&out, all_finite);
  return out;
}

}  // namespace lidarclust::io::detail
