// libFuzzer target: a KITTI odometry sequences/NN/calib.txt (io::ParseOdometryCalib).
#include <cstdint>
#include <string>
#include <string_view>

#include "lidarclust/io/odometry_calib.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ParsesOrFailsClearly(fuzz::kPath, [&] {
    const io::OdometryCalib calib = io::ParseOdometryCalib(bytes, std::string(fuzz::kPath));
    if (!calib.T_cam_velo().allFinite()) fuzz::Abort("calib", "non-finite T_cam_velo");
  });
  return 0;
}
