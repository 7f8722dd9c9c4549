#include "lidarclust/io/kitti_bin.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_builder.hpp"

namespace lidarclust::io {

namespace {

constexpr std::size_t kRecordBytes = 16;  // x, y, z, reflectance: little-endian float32
// Records streamed from the file at a time: 64 KiB, a buffer that stays in the cache.
constexpr std::size_t kChunkRecords = 4096;

// The point count of a file of `bytes` bytes; throws naming the file when it is no whole number
// of records.
std::size_t RecordCount(std::size_t bytes, const std::filesystem::path& path) {
  if (bytes % kRecordBytes != 0) {
    throw std::runtime_error(path.string() + ": KITTI .bin size " + std::to_string(bytes) +
                             " bytes is not a multiple of 16 (x, y, z, reflectance float32)");
  }
  const std::size_t n = bytes / kRecordBytes;
  if (n > UINT32_MAX) throw std::runtime_error(path.string() + ": more than 2^32 points");
  return n;
}

// Decodes `count` records into points and intensities (a non-finite reflectance reads as 0);
// returns whether every point's x, y and z are finite.
bool DecodeRecords(const char* src, std::size_t count, Point3f* points, float* intensity) {
  bool finite = true;
  for (std::size_t i = 0; i < count; ++i) {
    float v[4];
    std::memcpy(v, src + i * kRecordBytes, sizeof v);
    points[i] = Point3f(v[0], v[1], v[2]);
    intensity[i] = std::isfinite(v[3]) ? v[3] : 0.0F;
    finite = finite && std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
  }
  return finite;
}

// A cloud of n points (width n, height 1) whose records `decode(first, count, points,
// intensity)` fills piece by piece and reports finite; non-finite points dropped at the end.
template <class Decode>
LoadedCloud BuildCloud(std::size_t n, Decode&& decode) {
  LoadedCloud out;
  out.width = n;
  out.height = 1;
  out.cloud.points.resize(n);
  out.cloud.intensity.resize(n);
  bool finite = true;
  for (std::size_t first = 0; first < n; first += kChunkRecords) {
    const std::size_t count = std::min(kChunkRecords, n - first);
    finite =
        decode(first, count, out.cloud.points.data() + first, out.cloud.intensity.data() + first) &&
        finite;
  }
  if (finite) {
    out.file_index.resize(n);
    std::iota(out.file_index.begin(), out.file_index.end(), 0U);
  } else {
    detail::DropNonFinite(&out);
  }
  return out;
}

}  // namespace

LoadedCloud ReadKittiBin(const std::filesystem::path& path) {
  // Streamed through a small buffer into the cloud: a file-sized copy first would cost a page
  // fault per 4 KiB on its first touch, a third of the time of loading a scan.
  SequentialFileReader file(path);
  const std::size_t n = RecordCount(file.Size(), path);
  const auto buffer = std::make_unique_for_overwrite<char[]>(kChunkRecords * kRecordBytes);
  return BuildCloud(n, [&](std::size_t, std::size_t count, Point3f* points, float* intensity) {
    file.Read(buffer.get(), count * kRecordBytes);
    return DecodeRecords(buffer.get(), count, points, intensity);
  });
}

LoadedCloud ParseKittiBin(std::string_view bytes, const std::filesystem::path& path) {
  const std::size_t n = RecordCount(bytes.size(), path);
  return BuildCloud(
      n, [&](std::size_t first, std::size_t count, Point3f* points, float* intensity) {
        return DecodeRecords(bytes.data() + first * kRecordBytes, count, points, intensity);
      });
}

void WriteKittiBin(const std::filesystem::path& path, const PointCloud& cloud) {
  std::vector<float> raw(cloud.size() * 4);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    raw[4 * i + 0] = cloud.points[i].x();
    raw[4 * i + 1] = cloud.points[i].y();
    raw[4 * i + 2] = cloud.points[i].z();
    raw[4 * i + 3] = cloud.HasIntensity() ? cloud.intensity[i] : 0.0F;
  }
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(raw.data()),
              static_cast<std::streamsize>(raw.size() * sizeof(float)));
  });
}

}  // namespace lidarclust::io
