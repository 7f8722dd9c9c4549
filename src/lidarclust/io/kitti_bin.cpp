#include "lidarclust/io/kitti_bin.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/io/cloud_builder.hpp"

namespace lidarclust::io {

LoadedCloud ReadKittiBin(const std::filesystem::path& path) {
  return ParseKittiBin(ReadWholeFileBytes(path).View(), path);
}

LoadedCloud ParseKittiBin(std::string_view bytes, const std::filesystem::path& path) {
  if (bytes.size() % 16 != 0) {
    throw std::runtime_error(path.string() + ": KITTI .bin size " + std::to_string(bytes.size()) +
                             " bytes is not a multiple of 16 (x, y, z, reflectance float32)");
  }
  const std::size_t n = bytes.size() / 16;
  if (n > UINT32_MAX) throw std::runtime_error(path.string() + ": more than 2^32 points");
  using detail::FieldRef;
  using detail::ScalarType;
  const detail::BinaryLayout layout{.x = FieldRef{ScalarType::kFloat32, 0, 16},
                                    .y = FieldRef{ScalarType::kFloat32, 4, 16},
                                    .z = FieldRef{ScalarType::kFloat32, 8, 16},
                                    .intensity = FieldRef{ScalarType::kFloat32, 12, 16}};
  return detail::DecodeBinaryPoints(bytes, n, layout, n, 1);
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
