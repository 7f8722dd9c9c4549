// libFuzzer target: the KITTI raw calib_cam_to_cam.txt and calib_velo_to_cam.txt readers on the
// same bytes (io::ParseKittiRawCamToCam, io::ParseKittiRawVeloToCam).
#include <cstdint>
#include <string>
#include <string_view>

#include "lidarclust/io/kitti_raw_calib.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lidarclust;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ParsesOrFailsClearly(fuzz::kPath, [&] {
    const io::KittiRawCamToCam calib = io::ParseKittiRawCamToCam(bytes, std::string(fuzz::kPath));
    for (int cam = 0; cam < 4; ++cam) {
      if (calib.cameras[static_cast<std::size_t>(cam)]) (void)calib.Camera(cam);
    }
  });
  fuzz::ParsesOrFailsClearly(fuzz::kPath, [&] {
    const io::KittiRawVeloToCam calib = io::ParseKittiRawVeloToCam(bytes, std::string(fuzz::kPath));
    if (!calib.T_cam0_velo().allFinite()) fuzz::Abort("calib", "non-finite T_cam0_velo");
  });
  return 0;
}
