#include "hobos/vision/feature_matching.h"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "hobos/core/error.h"

namespace hobos::vision {
namespace {

// A read-only OpenCV header over the descriptors (no copy).
cv::Mat descriptorMat(const ImageFeatures& features) {
  return cv::Mat(int(features.size()), kSiftDescriptorLength, CV_32F,
                 const_cast<float*>(features.descriptors.data()));
}

}  // namespace

bool MatchConfig::isValid(std::string* error) const {
  if (!(max_distance_ratio > 0.0 && max_distance_ratio <= 1.0)) {
    if (error) *error = "MatchConfig: max_distance_ratio must be in (0, 1]";
    return false;
  }
  return true;
}

std::vector<FeatureMatch> matchFeatures(const ImageFeatures& query, const ImageFeatures& train,
                                        const MatchConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  std::vector<FeatureMatch> matches;
  if (query.empty() || train.size() < 2) return matches;
  std::vector<std::vector<cv::DMatch>> nearest;
  if (config.matcher == MatcherKind::kFlann) {
    cv::FlannBasedMatcher matcher(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                                  cv::makePtr<cv::flann::SearchParams>(64));
    matcher.knnMatch(descriptorMat(query), descriptorMat(train), nearest, 2);
  } else {
    cv::BFMatcher matcher(cv::NORM_L2);
    matcher.knnMatch(descriptorMat(query), descriptorMat(train), nearest, 2);
  }
  for (const std::vector<cv::DMatch>& pair : nearest) {
    if (pair.size() < 2) continue;
    // The ratio test, d1 < ratio * d2 (see the header on the paper's wording).
    if (double(pair[0].distance) < config.max_distance_ratio * double(pair[1].distance))
      matches.push_back({pair[0].queryIdx, pair[0].trainIdx, pair[0].distance, pair[1].distance});
  }
  return matches;
}

}  // namespace hobos::vision
