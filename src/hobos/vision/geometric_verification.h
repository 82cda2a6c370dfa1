#pragma once
// Geometric verification of keypoint matches (Lowe 2004, Section 7: the matches of a true
// object agree on one pose, chance matches do not): the matches consistent with one
// similarity transform of the image plane (rotation, uniform scale, translation), found by
// RANSAC (OpenCV's estimateAffinePartial2D). The HOBOS paper's "simplified" recognition counts
// matches only; the robots use this check too, since the simulator's procedural textures
// repeat blob-like spots on every surface, which match by chance.

#include <vector>

#include "hobos/vision/feature_matching.h"
#include "hobos/vision/sift_features.h"

namespace hobos::vision {

struct VerificationConfig {
  double max_reprojection_px = 6.0;  // an inlier lands this close to where the transform puts it
  int min_inliers = 6;               // fewer: no consistent pose
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// The matches (of `query` keys to `train` keys) consistent with one similarity transform, in
// their order; empty when fewer than min_inliers agree. Throws InputError for an invalid
// config or a match naming a keypoint that is not there.
[[nodiscard]] std::vector<FeatureMatch> consistentMatches(const ImageFeatures& query,
                                                          const ImageFeatures& train,
                                                          const std::vector<FeatureMatch>& matches,
                                                          const VerificationConfig& config = {});

}  // namespace hobos::vision
