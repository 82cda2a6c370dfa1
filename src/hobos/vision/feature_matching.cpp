#include "hobos/vision/feature_matching.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include "hobos/core/error.h"
#include "hobos/vision/flann_seed.h"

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

struct FeatureMatcher::Forest {
  cv::flann::Index index;
};

FeatureMatcher::FeatureMatcher(const ImageFeatures& train, const MatchConfig& config)
    : train_(&train), config_(config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  if (config.matcher == MatcherKind::kFlann && train.size() >= 2) {
    forest_ = std::make_unique<Forest>();
    const FlannSeed seed;
    forest_->index.build(descriptorMat(train), cv::flann::KDTreeIndexParams(4),
                         cvflann::FLANN_DIST_L2);
  }
}

FeatureMatcher::~FeatureMatcher() = default;

std::vector<FeatureMatch> FeatureMatcher::match(const ImageFeatures& query) const {
  std::vector<FeatureMatch> matches;
  if (query.empty() || train_->size() < 2) return matches;
  // The ratio test, d1 < ratio * d2 (see the header on the paper's wording).
  const auto keep = [&](int q, int t, float d1, float d2) {
    if (double(d1) < config_.max_distance_ratio * double(d2)) matches.push_back({q, t, d1, d2});
  };
  if (forest_) {
    const cv::Mat q = descriptorMat(query);
    cv::Mat indices(q.rows, 2, CV_32S), squared(q.rows, 2, CV_32F);
    forest_->index.knnSearch(q, indices, squared, 2, cv::flann::SearchParams(64));
    for (int i = 0; i < q.rows; ++i) {
      const int* idx = indices.ptr<int>(i);
      const float* d2 = squared.ptr<float>(i);
      if (idx[0] < 0 || idx[1] < 0) continue;
      keep(i, idx[0], std::sqrt(std::max(d2[0], 0.0f)), std::sqrt(std::max(d2[1], 0.0f)));
    }
    return matches;
  }
  std::vector<std::vector<cv::DMatch>> nearest;
  cv::BFMatcher(cv::NORM_L2).knnMatch(descriptorMat(query), descriptorMat(*train_), nearest, 2);
  for (const std::vector<cv::DMatch>& pair : nearest)
    if (pair.size() == 2)
      keep(pair[0].queryIdx, pair[0].trainIdx, pair[0].distance, pair[1].distance);
  return matches;
}

std::vector<FeatureMatch> matchFeatures(const ImageFeatures& query, const ImageFeatures& train,
                                        const MatchConfig& config) {
  return FeatureMatcher(train, config).match(query);
}

}  // namespace hobos::vision
