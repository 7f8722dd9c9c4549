#pragma once
/// Section 2 of ../shared/METRICS.md: class-agnostic instance clustering, computed from one
/// tally per frame (per-instance and per-segment records) so that any class group can be counted
/// and frames aggregated by summing counts. Used by sections 2 (SemanticKITTI) and 3 (KITTI boxes).

#include <array>
#include <cstdint>
#include <vector>

#include "lidarclust/core/point_cloud.hpp"

namespace lidarclust::eval {

/// The ground truth of one frame for the instance metrics, one entry per point of the cloud.
struct InstanceGroundTruth {
  /// Per point: its instance 0..M-1, or -1 when it belongs to no instance.
  std::vector<std::int32_t> instance;
  /// Per point: its ground-truth class (>= 0), used for a segment's majority class.
  std::vector<std::int32_t> semantic;
  /// Per point: 1 if it takes part, 0 if it is removed before all counting (unlabeled points,
  /// points outside the image).
  std::vector<std::uint8_t> counted;
  /// Per instance: its class.
  std::vector<std::int32_t> instance_class;
};

/// One ground-truth instance of a frame.
struct InstanceRecord {
  /// Its class (SemanticKITTI static class, or a protocol::KittiClass).
  std::int32_t semantic = 0;
  /// Its counted points.
  std::uint32_t points = 0;
  /// True below protocol::kMinInstancePoints: neither a true positive nor a miss.
  bool ignored = true;
  /// Distance of its points' centroid from the sensor origin, metres (NaN without points).
  double range_m = 0.0;
  /// Index into InstanceTally::segments of the segment with IoU > 0.5, or -1.
  std::int32_t matched_segment = -1;
  /// Point IoU with the matched segment (0 when unmatched).
  double iou = 0.0;
  /// Segments holding at least 10 % of its points (over-segmented when >= 2).
  std::uint32_t parts = 0;
  /// Entropy (natural log) of the predicted labels of its points, -1 and -2 as one label (OSE).
  double entropy = 0.0;
  /// Of its points: predicted ground (kGround), and in no cluster (kUnassigned or any other
  /// negative label).
  std::uint32_t ground_points = 0, unassigned_points = 0;
  /// Index into InstanceTally::segments of the segment holding most of its points (ties: the
  /// smaller index), or -1 when none does; and how many of its points that segment holds.
  std::int32_t main_segment = -1;
  std::uint32_t main_shared_points = 0;
  /// Section 3 only: best 3D IoU of its box hull with any segment's box (NaN when not computed).
  double best_box_iou = 0.0;
  /// Section 3 only: |range of the matched segment's centroid - range of the box centre|,
  /// metres (NaN when unmatched or not computed).
  double distance_error_m = 0.0;
};

/// One predicted segment (a cluster id >= 0 with at least one counted point).
struct SegmentRecord {
  /// The cluster id of the prediction.
  std::int32_t label = 0;
  /// Its counted points.
  std::uint32_t points = 0;
  /// Most frequent ground-truth class of its points (ties: the smaller class).
  std::int32_t majority_class = 0;
  /// Index into InstanceTally::instances of the instance it matches, or -1.
  std::int32_t matched_instance = -1;
  /// Instances (ignored ones too) supplying at least 10 % of its points (under-segmented: >= 2).
  std::uint32_t parts = 0;
  /// Entropy (natural log) of the instance labels of its points, non-instance points as one
  /// label (USE).
  double entropy = 0.0;
  /// Classes of the non-ignored instances that have points in it (once per instance).
  std::vector<std::int32_t> instance_classes;
};

/// Everything one frame contributes to the instance metrics.
struct InstanceTally {
  /// One record per ground-truth instance, in instance order.
  std::vector<InstanceRecord> instances;
  /// One record per segment, in increasing cluster id.
  std::vector<SegmentRecord> segments;
};

/// Builds the records of one frame. `pred`, the per-point vectors of `gt` and `cloud` must have
/// the same size and gt.instance values must be < gt.instance_class.size(); otherwise
/// std::invalid_argument naming the field. best_box_iou and distance_error_m are left NaN.
[[nodiscard]] InstanceTally TallyInstances(const Labels& pred, const InstanceGroundTruth& gt,
                                           const PointCloud& cloud);

/// Selects the instances and segments of a class group (a segment by its majority class).
using ClassFilter = bool (*)(std::int32_t);

/// Counts of the instance metrics, additive over frames (sum, then divide).
struct InstanceCounts {
  /// Matched non-ignored instances, false-positive segments, unmatched non-ignored instances.
  std::int64_t tp = 0, fp = 0, fn = 0;
  /// Sum of the IoUs of the true positives.
  double sum_tp_iou = 0.0;
  /// Per range bin (protocol::kRangeBinEdgesM): true positives and non-ignored instances.
  std::array<std::int64_t, 3> range_tp{}, range_instances{};
  /// Non-ignored instances split into >= 2 parts.
  std::int64_t oversegmented = 0;
  /// Segments of >= 50 points whose majority class is in the group; those with >= 2 parts.
  std::int64_t candidate_segments = 0, undersegmented = 0;
  /// Sum of the entropies for OSE (terms: tp + fn) and for USE, and the USE term count.
  double sum_ose = 0.0, sum_use = 0.0;
  /// Segments holding points of a non-ignored instance of the group.
  std::int64_t use_segments = 0;
  /// Adds another frame's counts.
  InstanceCounts& operator+=(const InstanceCounts& o);
};

/// Counts one tally for the instances and segments whose class passes `in_group`.
[[nodiscard]] InstanceCounts CountInstances(const InstanceTally& tally, ClassFilter in_group);

/// The figures of section 2; NaN where a denominator is zero.
struct InstanceMetrics {
  /// TP / (TP + FP), TP / (TP + FN) and their harmonic mean.
  double precision = 0.0, recall = 0.0, f1 = 0.0;
  /// Mean IoU of the true positives; TP / (TP + FP/2 + FN/2); SQ x RQ.
  double sq = 0.0, rq = 0.0, pq = 0.0;
  /// Recall for instance centroids in [0, 20), [20, 40) and [40, inf) metres.
  std::array<double, 3> recall_by_range{};
  /// Share of instances over-segmented; share of candidate segments under-segmented.
  double overseg_rate = 0.0, underseg_rate = 0.0;
  /// Over- and under-segmentation entropies (TRAVEL, Oh et al., RA-L 2022), lower is better.
  double ose = 0.0, use = 0.0;
};

/// The metrics of (possibly summed) counts.
[[nodiscard]] InstanceMetrics ComputeInstanceMetrics(const InstanceCounts& counts);

}  // namespace lidarclust::eval
