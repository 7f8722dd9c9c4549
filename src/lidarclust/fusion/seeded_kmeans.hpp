#pragma once
/// Detection-seeded K-means on the frustum points (issue 5, section 4): K = the number of
/// detections, each centre seeded at the nearest dense depth mode of its box's central region,
/// with an explicit background model (a depth gate around each seed and a noise cluster, after
/// R. N. Dave, "Characterization and detection of noise in clustering", Pattern Recognition
/// Letters 12(11), 1991) so that the third of the frustum points that belong to no object is
/// not absorbed into the objects, then intra-cluster outlier removal in depth and in space.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lidarclust/core/point_cloud.hpp"
#include "lidarclust/fusion/detection.hpp"
#include "lidarclust/fusion/frustum.hpp"

namespace lidarclust::fusion {

/// The size of the objects of one class, the unit of every spatial threshold of the method.
struct ClassScale {
  /// Detector class name (compared case-insensitively).
  std::string class_name;
  /// Typical largest extent of such an object, metres.
  float scale_m = 2.0F;
};

/// Settings of SeededKMeans. Defaults: KITTI HDL-64E scans, label_2 or COCO class names.
struct SeededKMeansParams {
  /// Share of a box's width and of its height left out on each side to form the central region
  /// the seed is taken from ([0, 0.5)).
  float central_margin = 0.25F;
  /// Depth gap that separates two depth modes of a central region, metres (> 0).
  float mode_gap_m = 0.5F;
  /// A dense mode holds at least this many points (>= 1)...
  std::uint32_t min_mode_points = 5;
  /// ... and at least this share of the points of the box's largest unclaimed mode ([0, 1]).
  float min_mode_share = 0.3F;
  /// ... and its pixels span at least this share of the central region (width share times
  /// height share, each capped at 1), so that a pole in front of the object is not taken for
  /// it ([0, 1]; relaxed when no mode passes).
  float min_mode_coverage = 0.3F;
  /// A mode is claimed by a nearer detection (boxes taken by decreasing bottom edge) when more
  /// than half its points lie inside that detection's box and within this depth of its seed
  /// mode, metres (>= 0). A box whose modes are all claimed gets no cluster (a duplicate).
  float claim_margin_m = 0.5F;
  /// Depth gate: a point may join a detection only when its depth is at least the seed mode's
  /// nearest depth minus this, metres (>= 0)...
  float gate_front_m = 0.5F;
  /// ... and at most that depth plus this many class scales (> 0).
  float gate_back_scales = 1.5F;
  /// The noise cluster: a point farther than this many class scales from every centre it may
  /// join is background (> 0).
  float background_scales = 1.0F;
  /// Lloyd iterations at most (>= 1); stops earlier when no label changes.
  int max_iterations = 30;
  /// Depth outlier cut: a point whose depth is more than this many robust deviations (1.4826
  /// MAD) from its cluster's median depth, and more than depth_outlier_floor_scales class
  /// scales, leaves the cluster (0: off, the default: on KITTI every setting tried lowered the
  /// IoU, objects seen from the side are deep and the depth gate already bounds it; >= 0).
  float depth_outlier_mads = 0.0F;
  /// The smallest depth cut, class scales (>= 0).
  float depth_outlier_floor_scales = 0.25F;
  /// Space outlier cut: a point farther from its cluster's median point than the median such
  /// distance plus this many robust deviations, and plus space_outlier_floor_scales class
  /// scales, leaves the cluster (0: off; >= 0).
  float space_outlier_mads = 8.0F;
  /// The smallest space cut beyond the median distance, class scales (>= 0).
  float space_outlier_floor_scales = 0.5F;
  /// Object sizes by class (label_2 types and COCO names).
  std::vector<ClassScale> class_scales = {
      {"Car", 4.5F},        {"Van", 5.5F},       {"Truck", 10.0F},         {"Tram", 15.0F},
      {"Pedestrian", 0.9F}, {"Person", 0.9F},    {"Person_sitting", 1.0F}, {"Cyclist", 2.0F},
      {"Bicycle", 2.0F},    {"Motorbike", 2.0F}, {"Motorcycle", 2.0F},     {"Bus", 12.0F},
      {"Train", 15.0F},     {"Misc", 3.0F}};
  /// Scale of any other class, metres (> 0).
  float default_scale_m = 2.0F;

  /// The scale of a class name (class_scales, else default_scale_m), metres.
  [[nodiscard]] float ScaleOf(const std::string& class_name) const;
  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// How one detection was seeded.
struct DetectionSeed {
  /// False when its box held no usable mode (then its cluster is empty).
  bool seeded = false;
  /// Seed centre: per-axis median of the mode's points, metres, sensor frame.
  Eigen::Vector3f center_m = Eigen::Vector3f::Zero();
  /// Nearest and farthest depth of the seed mode, metres.
  float depth_min_m = 0.0F, depth_max_m = 0.0F;
  /// The class scale used, metres.
  float scale_m = 0.0F;
};

/// The clustering of the frustum points.
struct SeededKMeansResult {
  /// Per frustum point (parallel to Frustums::points): the detection index, or kUnassigned.
  Labels labels;
  /// One per detection.
  std::vector<DetectionSeed> seeds;
  /// Final centres (mean of each cluster; the seed when it is empty), metres.
  std::vector<Eigen::Vector3f> centers_m;
  /// Lloyd iterations run.
  int iterations = 0;
};

/// Seeds one centre per detection (the modes of its box's central region, nearest dense
/// unclaimed first). `frustums` must come from ComputeFrustums with these detections' boxes.
/// Throws std::invalid_argument for bad params or when the sizes disagree.
[[nodiscard]] std::vector<DetectionSeed> SeedDetections(const PointCloud& cloud,
                                                        const Frustums& frustums,
                                                        const std::vector<Detection>& detections,
                                                        const SeededKMeansParams& params);

/// The whole method: seeds, constrained Lloyd iterations (a point may only join a detection
/// whose box holds it and whose depth gate it passes, at the scaled distance |p - c| / scale,
/// or the noise cluster), then the outlier cuts. Deterministic, single-threaded. Throws
/// std::invalid_argument as SeedDetections.
[[nodiscard]] SeededKMeansResult SeededKMeans(const PointCloud& cloud, const Frustums& frustums,
                                              const std::vector<Detection>& detections,
                                              const SeededKMeansParams& params);

}  // namespace lidarclust::fusion
