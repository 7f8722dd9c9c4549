#include "lidarclust/pipeline/ground_step.hpp"

#include <utility>

namespace lidarclust {

GroundStep SegmentGround(const PointCloud& cloud, const Indices& subset, GroundMethod method,
                         const GroundModels& models) {
  GroundStep step;
  switch (method) {
    case GroundMethod::kNone:
      step.segmentation = GroundSegmentation{{}, subset};
      return step;
    case GroundMethod::kRansac:
    case GroundMethod::kMsac: {
      PlaneFitParams params = models.plane;
      params.cost = method == GroundMethod::kRansac ? PlaneCost::kRansac : PlaneCost::kMsac;
      PlaneFitResult fit = FitGroundPlane(cloud, subset, params);
      step.segmentation = GroundFromPlane(fit, subset);
      step.plane = std::move(fit);
      return step;
    }
    case GroundMethod::kRegionwise: {
      RegionGroundSummary summary;
      step.segmentation = SegmentGroundRegionwise(cloud, subset, models.regionwise, &summary);
      step.regionwise = summary;
      return step;
    }
    case GroundMethod::kRangeImage:
      step.segmentation = SegmentGroundRangeImage(cloud, subset, models.range_image);
      return step;
  }
  step.segmentation = GroundSegmentation{{}, subset};
  return step;
}

}  // namespace lidarclust
