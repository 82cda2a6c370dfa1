#pragma once
// Object recognition (HOBOS paper, "Object Recognition", a simplified Lowe 2004): a database
// of object views, each an image's SIFT keys; "If more than 10% of the keys from any view of
// the object in the database match, we consider the object to be present".
//
// A view's keys are matched against the scene image's keys (the view as the match's query,
// with the ratio test of feature_matching.h), so the fraction is of the view's keys.

#include <string>
#include <vector>

#include "hobos/vision/feature_matching.h"
#include "hobos/vision/sift_features.h"

namespace hobos::vision {

struct ObjectView {
  std::string object;  // the object's name; several views share it
  std::string view;    // where the view came from (a file name, a pose), for messages
  ImageFeatures features;
};

class ObjectDatabase {
 public:
  // Adds a view of `object`. Throws InputError, naming the object and the view, for an empty
  // object name or a view without keys (a textureless image cannot be recognized).
  void addView(std::string object, std::string view, ImageFeatures features);

  [[nodiscard]] const std::vector<ObjectView>& views() const { return views_; }
  // The objects' names, in the order of their first view.
  [[nodiscard]] const std::vector<std::string>& objects() const { return objects_; }
  [[nodiscard]] bool empty() const { return views_.empty(); }

 private:
  std::vector<ObjectView> views_;
  std::vector<std::string> objects_;
};

struct ObjectRecognitionConfig {
  double min_matched_fraction = 0.10;  // present if a view's matched fraction is above it
  MatchConfig match;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct ObjectRecognition {
  std::string object;
  bool present = false;
  double best_matched_fraction = 0.0;  // the best view's matched keys / its keys
  int best_view = -1;                  // into ObjectDatabase::views()
  int best_view_matches = 0;
  std::vector<FeatureMatch> best_view_match_list{};  // the best view's keys (query) in the scene
};

// One result per object of the database, in objects() order; the scene is indexed once for
// all the views (FeatureMatcher). A scene without keys finds nothing. Throws InputError for an
// empty database or an invalid config.
[[nodiscard]] std::vector<ObjectRecognition> recognizeObjects(
    const ObjectDatabase& database, const ImageFeatures& scene,
    const ObjectRecognitionConfig& config = {});

}  // namespace hobos::vision
