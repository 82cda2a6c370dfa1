#pragma once
// Keypoint matching by the Euclidean distance between SIFT descriptors with the ratio test
// (HOBOS paper, "SIFT Keypoints").
//
// The paper: "Two points are considered a match only if the ratio between the second best
// match and the first best match is greater than 0.6". Read literally (d2 / d1 > 0.6) the test
// would pass almost always, since d2 >= d1; it is Lowe's ratio test written the other way round.
// This layer applies d1 < ratio * d2 with ratio 0.6 by default, i.e. d2 / d1 > 1 / 0.6 = 1.67.

#include <memory>
#include <string>
#include <vector>

#include "hobos/vision/sift_features.h"

namespace hobos::vision {

enum class MatcherKind {
  kBruteForce,  // exact nearest neighbours (cv::BFMatcher, L2)
  kFlann,       // approximate (cv::FlannBasedMatcher, randomized k-d trees): faster on big sets
};

struct MatchConfig {
  // A query keypoint matches its nearest train descriptor (distance d1) only if
  // d1 < max_distance_ratio * d2, d2 the second nearest's distance.
  double max_distance_ratio = 0.6;
  MatcherKind matcher = MatcherKind::kBruteForce;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct FeatureMatch {
  int query_index = 0;  // into the query's keypoints
  int train_index = 0;  // into the train's keypoints
  float distance = 0.0f;
  float second_distance = 0.0f;
};

// The query's keypoints that pass the ratio test against the train's descriptors. A train
// set with fewer than two descriptors gives no match: no ratio can be formed. Several query
// keypoints may match one train keypoint. Throws InputError for an invalid config.
[[nodiscard]] std::vector<FeatureMatch> matchFeatures(const ImageFeatures& query,
                                                      const ImageFeatures& train,
                                                      const MatchConfig& config = {});

// One train image prepared once for many queries (an object database's views against one
// scene): match(q) is matchFeatures(q, train), and with kFlann the forest is built once, not
// per query. Keeps a reference to `train`. Not thread-safe.
class FeatureMatcher {
 public:
  // Throws InputError for an invalid config.
  explicit FeatureMatcher(const ImageFeatures& train, const MatchConfig& config = {});
  ~FeatureMatcher();
  [[nodiscard]] std::vector<FeatureMatch> match(const ImageFeatures& query) const;

 private:
  struct Forest;
  const ImageFeatures* train_;
  MatchConfig config_;
  std::unique_ptr<Forest> forest_;  // kFlann only
};

}  // namespace hobos::vision
