#include "lidarclust/eval/instance_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lidarclust/eval/protocol.hpp"

namespace lidarclust::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Points shared by one instance (or -1: none) and one segment (or -1: no cluster id >= 0).
struct Overlap {
  std::int32_t instance;
  std::int32_t segment;
  std::uint32_t points;
};

/// `part` holds at least protocol::kSegmentationShare of `whole` (exact for the 10 % share).
bool IsPart(std::uint32_t part, std::uint32_t whole) {
  return static_cast<double>(part) * 100.0 >=
         std::round(protocol::kSegmentationShare * 100.0) * static_cast<double>(whole);
}

/// IoU > protocol::kMatchIou = 0.5 in integers: c / (a + b - c) > 1/2  <=>  3c > a + b.
bool IsMatch(std::uint32_t common, std::uint32_t a, std::uint32_t b) {
  static_assert(protocol::kMatchIou == 0.5);
  return 3 * static_cast<std::uint64_t>(common) > static_cast<std::uint64_t>(a) + b;
}

/// Natural-log entropy of a distribution given by counts (zeros allowed).
class EntropyAccumulator {
 public:
  void Add(std::uint32_t count) {
    if (count == 0) return;
    sum_ += count;
    sum_c_log_c_ += static_cast<double>(count) * std::log(static_cast<double>(count));
  }
  [[nodiscard]] double Value() const {
    if (sum_ == 0) return 0.0;
    const auto n = static_cast<double>(sum_);
    return std::max(0.0, std::log(n) - sum_c_log_c_ / n);  // -sum p ln p
  }

 private:
  std::uint64_t sum_ = 0;
  double sum_c_log_c_ = 0.0;
};

double Ratio(double num, double den) { return den == 0.0 ? kNaN : num / den; }

}  // namespace

InstanceTally TallyInstances(const Labels& pred, const InstanceGroundTruth& gt,
                             const PointCloud& cloud) {
  const std::size_t n = pred.size();
  if (gt.instance.size() != n || gt.semantic.size() != n || gt.counted.size() != n ||
      cloud.size() != n) {
    throw std::invalid_argument("pred/gt/cloud: sizes differ (" + std::to_string(n) + " labels, " +
                                std::to_string(gt.instance.size()) + " instance ids, " +
                                std::to_string(cloud.size()) + " points)");
  }
  const auto num_instances = static_cast<std::int32_t>(gt.instance_class.size());
  for (const std::int32_t id : gt.instance) {
    if (id < -1 || id >= num_instances) {
      throw std::invalid_argument("gt.instance: id " + std::to_string(id) + " outside -1.." +
                                  std::to_string(num_instances - 1));
    }
  }
  // Segment ids: the distinct cluster ids >= 0 of counted points, in increasing order.
  std::vector<std::int32_t> segment_labels;
  for (std::size_t i = 0; i < n; ++i) {
    if (gt.counted[i] && pred[i] >= 0) segment_labels.push_back(pred[i]);
  }
  std::sort(segment_labels.begin(), segment_labels.end());
  segment_labels.erase(std::unique(segment_labels.begin(), segment_labels.end()),
                       segment_labels.end());
  const auto segment_of = [&](std::int32_t label) -> std::int32_t {
    if (label < 0) return -1;
    return static_cast<std::int32_t>(
        std::lower_bound(segment_labels.begin(), segment_labels.end(), label) -
        segment_labels.begin());
  };

  // One key per counted point: (instance + 1, segment + 1) and (segment + 1, class), sorted
  // and run-length counted. Sorting keeps the result independent of any hash order.
  std::vector<std::uint64_t> pair_keys;
  std::vector<std::uint64_t> class_keys;
  pair_keys.reserve(n);
  InstanceTally tally;
  tally.instances.resize(gt.instance_class.size());
  std::vector<Eigen::Vector3d> centroid_sum(gt.instance_class.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    if (!gt.counted[i]) continue;
    const std::int32_t inst = gt.instance[i];
    const std::int32_t seg = segment_of(pred[i]);
    pair_keys.push_back((static_cast<std::uint64_t>(inst + 1) << 32) |
                        static_cast<std::uint32_t>(seg + 1));
    if (seg >= 0) {
      class_keys.push_back((static_cast<std::uint64_t>(seg) << 32) |
                           static_cast<std::uint32_t>(gt.semantic[i]));
    }
    if (inst >= 0) {
      centroid_sum[inst] += cloud.points[i].cast<double>();
      if (pred[i] == kGround) ++tally.instances[inst].ground_points;
      if (pred[i] < 0 && pred[i] != kGround) ++tally.instances[inst].unassigned_points;
    }
  }
  std::sort(pair_keys.begin(), pair_keys.end());
  std::sort(class_keys.begin(), class_keys.end());
  std::vector<Overlap> overlaps;
  for (std::size_t i = 0; i < pair_keys.size();) {
    std::size_t j = i;
    while (j < pair_keys.size() && pair_keys[j] == pair_keys[i]) ++j;
    overlaps.push_back({static_cast<std::int32_t>(pair_keys[i] >> 32) - 1,
                        static_cast<std::int32_t>(pair_keys[i] & 0xFFFFFFFFU) - 1,
                        static_cast<std::uint32_t>(j - i)});
    i = j;
  }

  // Sizes.
  tally.segments.resize(segment_labels.size());
  for (std::size_t s = 0; s < segment_labels.size(); ++s) {
    tally.segments[s].label = segment_labels[s];
    tally.segments[s].majority_class = -1;
  }
  for (const Overlap& o : overlaps) {
    if (o.instance >= 0) tally.instances[o.instance].points += o.points;
    if (o.segment >= 0) tally.segments[o.segment].points += o.points;
  }
  for (std::size_t m = 0; m < tally.instances.size(); ++m) {
    InstanceRecord& r = tally.instances[m];
    r.semantic = gt.instance_class[m];
    r.ignored = r.points < protocol::kMinInstancePoints;
    r.range_m = r.points == 0 ? kNaN : (centroid_sum[m] / static_cast<double>(r.points)).norm();
    r.best_box_iou = kNaN;
    r.distance_error_m = kNaN;
  }

  // Per instance (overlaps are sorted by instance): matches, parts, entropy of predicted labels.
  for (std::size_t i = 0; i < overlaps.size();) {
    const std::int32_t inst = overlaps[i].instance;
    EntropyAccumulator entropy;
    for (; i < overlaps.size() && overlaps[i].instance == inst; ++i) {
      const Overlap& o = overlaps[i];
      if (inst < 0) continue;
      InstanceRecord& r = tally.instances[inst];
      entropy.Add(o.points);  // segment -1 (labels -1 and -2) is one label
      if (o.segment < 0) continue;
      SegmentRecord& s = tally.segments[o.segment];
      if (o.points > r.main_shared_points) {  // segments ascend: a tie keeps the smaller
        r.main_segment = o.segment;
        r.main_shared_points = o.points;
      }
      if (IsPart(o.points, r.points)) ++r.parts;
      if (IsPart(o.points, s.points)) ++s.parts;
      if (!r.ignored) s.instance_classes.push_back(r.semantic);
      if (IsMatch(o.points, r.points, s.points)) {
        r.matched_segment = o.segment;
        r.iou = static_cast<double>(o.points) / (r.points + s.points - o.points);
        s.matched_instance = inst;
      }
    }
    if (inst >= 0) tally.instances[inst].entropy = entropy.Value();
  }

  // Per segment: entropy of the instance labels (no instance = one label).
  std::vector<EntropyAccumulator> segment_entropy(tally.segments.size());
  for (const Overlap& o : overlaps) {
    if (o.segment >= 0) segment_entropy[o.segment].Add(o.points);
  }
  for (std::size_t s = 0; s < tally.segments.size(); ++s) {
    tally.segments[s].entropy = segment_entropy[s].Value();
  }

  // Per segment: majority class (class keys are sorted by segment, then class).
  std::vector<std::uint32_t> best_count(tally.segments.size(), 0);
  for (std::size_t i = 0; i < class_keys.size();) {
    std::size_t j = i;
    while (j < class_keys.size() && class_keys[j] == class_keys[i]) ++j;
    const auto seg = static_cast<std::size_t>(class_keys[i] >> 32);
    const auto count = static_cast<std::uint32_t>(j - i);
    if (count > best_count[seg]) {  // strictly more: a tie keeps the smaller class
      best_count[seg] = count;
      tally.segments[seg].majority_class = static_cast<std::int32_t>(class_keys[i] & 0xFFFFFFFFU);
    }
    i = j;
  }
  return tally;
}

InstanceCounts& InstanceCounts::operator+=(const InstanceCounts& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  sum_tp_iou += o.sum_tp_iou;
  for (std::size_t b = 0; b < range_tp.size(); ++b) {
    range_tp[b] += o.range_tp[b];
    range_instances[b] += o.range_instances[b];
  }
  oversegmented += o.oversegmented;
  candidate_segments += o.candidate_segments;
  undersegmented += o.undersegmented;
  sum_ose += o.sum_ose;
  sum_use += o.sum_use;
  use_segments += o.use_segments;
  return *this;
}

InstanceCounts CountInstances(const InstanceTally& tally, ClassFilter in_group) {
  InstanceCounts c;
  for (const InstanceRecord& r : tally.instances) {
    if (r.ignored || !in_group(r.semantic)) continue;
    const bool hit = r.matched_segment >= 0;
    (hit ? c.tp : c.fn) += 1;
    if (hit) c.sum_tp_iou += r.iou;
    std::size_t bin = 0;
    while (bin < protocol::kRangeBinEdgesM.size() && r.range_m >= protocol::kRangeBinEdgesM[bin]) {
      ++bin;
    }
    c.range_instances[bin] += 1;
    if (hit) c.range_tp[bin] += 1;
    if (r.parts >= 2) ++c.oversegmented;
    c.sum_ose += r.entropy;
  }
  for (const SegmentRecord& s : tally.segments) {
    const bool candidate = s.points >= protocol::kMinInstancePoints && s.majority_class >= 0 &&
                           in_group(s.majority_class);
    if (candidate) {
      ++c.candidate_segments;
      if (s.parts >= 2) ++c.undersegmented;
      if (s.matched_instance < 0) ++c.fp;
    }
    if (std::any_of(s.instance_classes.begin(), s.instance_classes.end(), in_group)) {
      ++c.use_segments;
      c.sum_use += s.entropy;
    }
  }
  return c;
}

InstanceMetrics ComputeInstanceMetrics(const InstanceCounts& c) {
  InstanceMetrics m;
  const auto tp = static_cast<double>(c.tp);
  const auto fp = static_cast<double>(c.fp);
  const auto fn = static_cast<double>(c.fn);
  m.precision = Ratio(tp, tp + fp);
  m.recall = Ratio(tp, tp + fn);
  m.f1 = Ratio(2.0 * tp, 2.0 * tp + fp + fn);
  m.sq = Ratio(c.sum_tp_iou, tp);
  m.rq = Ratio(tp, tp + 0.5 * fp + 0.5 * fn);
  // With no true positive SQ is undefined (NaN) but PQ is 0 whenever RQ is defined.
  m.pq = c.tp == 0 ? (std::isnan(m.rq) ? kNaN : 0.0) : m.sq * m.rq;
  for (std::size_t b = 0; b < m.recall_by_range.size(); ++b) {
    m.recall_by_range[b] =
        Ratio(static_cast<double>(c.range_tp[b]), static_cast<double>(c.range_instances[b]));
  }
  m.overseg_rate = Ratio(static_cast<double>(c.oversegmented), tp + fn);
  m.underseg_rate =
      Ratio(static_cast<double>(c.undersegmented), static_cast<double>(c.candidate_segments));
  m.ose = Ratio(c.sum_ose, tp + fn);
  m.use = Ratio(c.sum_use, static_cast<double>(c.use_segments));
  return m;
}

}  // namespace lidarclust::eval
