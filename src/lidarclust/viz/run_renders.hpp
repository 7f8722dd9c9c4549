#pragma once
/// The pictures `lidarclust run --render` writes: the study's sequence (study_renders.hpp) and,
/// for a scan in a KITTI object layout (`<root>/velodyne/NNNNNN.bin` with `<root>/calib/` and
/// `<root>/image_2/` beside it), two camera overlays.

#include <filesystem>
#include <vector>

#include "lidarclust/pipeline/pipeline.hpp"

namespace lidarclust::viz {

/// The KITTI files of a scan's frame, found beside its velodyne/ folder.
struct KittiFrameFiles {
  /// `<root>/calib/NNNNNN.txt`.
  std::filesystem::path calib;
  /// `<root>/image_2/NNNNNN.png`.
  std::filesystem::path image;
  /// `<root>/label_2/NNNNNN.txt` when it exists; empty otherwise.
  std::filesystem::path labels;
};

/// The calibration and image of the scan's frame when both exist (nullopt otherwise).
[[nodiscard]] std::optional<KittiFrameFiles> FindKittiFrameFiles(const std::filesystem::path& scan);

/// Writes the study's sequence into `dir`, titled with the scan's frame name, plus, when
/// FindKittiFrameFiles finds the frame's files, 07_camera_depth.png (points coloured by depth;
/// the labelled objects' 2D boxes in yellow and 3D boxes in green) and 08_camera_clusters.png
/// (clustered points and their oriented boxes in the cluster colours). Returns the paths
/// written; on failure removes them and rethrows.
std::vector<std::filesystem::path> WriteRunRenders(const std::filesystem::path& dir,
                                                   const std::filesystem::path& scan,
                                                   const PointCloud& cloud,
                                                   const PipelineResult& result);

}  // namespace lidarclust::viz
