#include "hobos/vision/view_offset.h"

#include <string>

#include "hobos/core/error.h"
#include "hobos/vision/camera_levelling.h"

namespace hobos::vision {

std::vector<NormalizedCorrespondence> viewCorrespondences(const ImageFeatures& view,
                                                          const ImageFeatures& current,
                                                          const PinholeIntrinsics& intrinsics,
                                                          const MatchConfig& match) {
  std::string error;
  if (!intrinsics.isValid(&error)) throw InputError("viewCorrespondences: " + error);
  std::vector<NormalizedCorrespondence> correspondences;
  for (const FeatureMatch& m : matchFeatures(view, current, match)) {
    const SiftKeypoint& a = view.keypoints[std::size_t(m.query_index)];
    const SiftKeypoint& b = current.keypoints[std::size_t(m.train_index)];
    correspondences.push_back({normalizedImagePoint(intrinsics, a.u_px, a.v_px),
                               normalizedImagePoint(intrinsics, b.u_px, b.v_px)});
  }
  return correspondences;
}

PlanarRansacResult estimateOffsetFromView(const ImageFeatures& view, const ImageFeatures& current,
                                          const PinholeIntrinsics& intrinsics,
                                          const ViewOffsetConfig& config) {
  std::vector<NormalizedCorrespondence> correspondences =
      viewCorrespondences(view, current, intrinsics, config.match);
  if (correspondences.size() < 4)
    throw InputError("estimateOffsetFromView: " + std::to_string(correspondences.size()) +
                     " keypoints match the view; the planar essential matrix needs at least 4");
  for (NormalizedCorrespondence& c : correspondences)
    c = levelled(c, config.R_level_view, config.R_level_current);
  return estimatePlanarMotionRansac(correspondences, config.ransac);
}

}  // namespace hobos::vision
