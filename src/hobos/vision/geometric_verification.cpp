#include "hobos/vision/geometric_verification.h"

#include <opencv2/calib3d.hpp>

#include "hobos/core/error.h"

namespace hobos::vision {

bool VerificationConfig::isValid(std::string* error) const {
  if (max_reprojection_px > 0.0 && min_inliers >= 2) return true;
  if (error != nullptr) *error = "verification: max_reprojection_px > 0 and min_inliers >= 2";
  return false;
}

std::vector<FeatureMatch> consistentMatches(const ImageFeatures& query, const ImageFeatures& train,
                                            const std::vector<FeatureMatch>& matches,
                                            const VerificationConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  if (int(matches.size()) < config.min_inliers) return {};
  std::vector<cv::Point2f> from, to;
  for (const FeatureMatch& m : matches) {
    if (m.query_index < 0 || std::size_t(m.query_index) >= query.size() || m.train_index < 0 ||
        std::size_t(m.train_index) >= train.size())
      throw InputError("verification: a match names a keypoint that is not there");
    const SiftKeypoint& q = query.keypoints[std::size_t(m.query_index)];
    const SiftKeypoint& t = train.keypoints[std::size_t(m.train_index)];
    from.emplace_back(q.u_px, q.v_px);
    to.emplace_back(t.u_px, t.v_px);
  }
  std::vector<std::uint8_t> inlier;
  const cv::Mat transform = cv::estimateAffinePartial2D(
      from, to, inlier, cv::RANSAC, config.max_reprojection_px, 2000, 0.995, 10);
  if (transform.empty()) return {};
  std::vector<FeatureMatch> kept;
  for (std::size_t i = 0; i < matches.size(); ++i)
    if (inlier[i]) kept.push_back(matches[i]);
  if (int(kept.size()) < config.min_inliers) return {};
  return kept;
}

}  // namespace hobos::vision
