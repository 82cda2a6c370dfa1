#pragma once
// The robot's offset from its best matched view (HOBOS paper, "Structure From Motion": "an
// estimate of the current position of the robot relative to the best matched view"): the
// view's and the current image's keypoints matched, turned into normalized correspondences
// with the calibrated intrinsics, optionally levelled (camera_levelling.h), and given to the
// robust planar essential matrix. The first camera of the result is the view, the second the
// current image: theta is the robot's turn since the view (> 0: to the left) and
// secondCentreDirectionInFirst() the direction of its displacement in the view's camera frame.

#include <vector>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"
#include "hobos/vision/feature_matching.h"
#include "hobos/vision/planar_essential.h"
#include "hobos/vision/sift_features.h"

namespace hobos::vision {

struct ViewOffsetConfig {
  MatchConfig match;
  PlanarRansacConfig ransac;
  // Levelling rotations of the view's and the current camera (identity: level cameras).
  Mat3d R_level_view = Mat3d::Identity();
  Mat3d R_level_current = Mat3d::Identity();
};

// The view's keypoints matched to the current image's, as normalized correspondences (first:
// the view). Throws InputError for invalid intrinsics or match config.
[[nodiscard]] std::vector<NormalizedCorrespondence> viewCorrespondences(
    const ImageFeatures& view, const ImageFeatures& current, const PinholeIntrinsics& intrinsics,
    const MatchConfig& match = {});

// Throws InputError, saying how many matched, when fewer than 4 keypoints match.
[[nodiscard]] PlanarRansacResult estimateOffsetFromView(const ImageFeatures& view,
                                                        const ImageFeatures& current,
                                                        const PinholeIntrinsics& intrinsics,
                                                        const ViewOffsetConfig& config = {});

}  // namespace hobos::vision
