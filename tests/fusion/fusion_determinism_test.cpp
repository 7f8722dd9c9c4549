// Determinism of the fusion: every fusion method gives identical labels, objects.json (without
// its stage times) and label_2 text on a real KITTI frame for 1, 2 and 8 threads and run again.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include <string>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/eval/dataset.hpp"
#include "lidarclust/eval/evaluate.hpp"
#include "lidarclust/fusion/detection_files.hpp"
#include "lidarclust/fusion/fusion_outputs.hpp"
#include "lidarclust/fusion/fusion_pipeline.hpp"
#include "lidarclust/io/kitti_object.hpp"
#include "test_paths.hpp"

namespace lidarclust::fusion {
namespace {

struct Outputs {
  Labels labels;
  std::string objects_json;
  std::string label_2;
  bool operator==(const Outputs&) const = default;
};

TEST(FusionDeterminism, EveryMethodIdenticalForOneTwoAndEightThreadsAndAcrossRuns) {
  const auto dir = lidarclust::testing::SharedDataDir() / "kitti_object";
  const auto calib = io::ReadKittiObjectCalib(dir / "calib" / "000008.txt");
  const std::vector<Detection> detections =
      DetectionsFromKittiLabels(io::ReadKittiLabels(dir / "label_2" / "000008.txt"));
  const eval::LoadedFrame frame = eval::LoadFrame(
      eval::SelectFrames(eval::DiscoverDataset(dir), eval::ParseFrameSelection("8")).front());
  const CameraModel camera = CameraFromKittiObject(calib, frame.boxes->image_size);
  for (const FusionMethod method : AllFusionMethods()) {
    SCOPED_TRACE(std::string(FusionMethodName(method)));
    FusionParams params;
    params.method = method;
    const auto run = [&](int threads) {
      const parallel::ThreadLimit limit(threads);
      cv::setNumThreads(threads);
      return parallel::WithThreads(threads, [&] {
        EXPECT_EQ(parallel::MaxThreads(), threads);
        const FusionResult r = RunFusion(frame.scan.cloud, detections, camera, params);
        nlohmann::ordered_json json = ObjectsJson("000008", r);
        json.erase("stages_ms");
        return Outputs{r.labels, json.dump(1), KittiLabelText(r.objects, calib.T_cam_velo())};
      });
    };
    const Outputs reference = run(1);
    std::size_t clustered = 0;
    for (const auto label : reference.labels) clustered += label >= 0 ? 1 : 0;
    EXPECT_GT(clustered, 200U);
    for (const int threads : {2, 8, 1, 8}) {
      const Outputs again = run(threads);
      EXPECT_TRUE(again.labels == reference.labels) << threads << " threads";
      EXPECT_EQ(again.objects_json, reference.objects_json) << threads << " threads";
      EXPECT_EQ(again.label_2, reference.label_2) << threads << " threads";
    }
  }
  cv::setNumThreads(-1);
}

}  // namespace
}  // namespace lidarclust::fusion
