#include "hobos/vision/object_recognition.h"

#include <algorithm>

#include "hobos/core/error.h"

namespace hobos::vision {

void ObjectDatabase::addView(std::string object, std::string view, ImageFeatures features) {
  if (object.empty()) throw InputError("ObjectDatabase: view '" + view + "' has no object name");
  if (features.empty())
    throw InputError("ObjectDatabase: view '" + view + "' of object '" + object +
                     "' has no SIFT keys (a blank or textureless image)");
  if (std::find(objects_.begin(), objects_.end(), object) == objects_.end())
    objects_.push_back(object);
  views_.push_back({std::move(object), std::move(view), std::move(features)});
}

bool ObjectRecognitionConfig::isValid(std::string* error) const {
  if (!(min_matched_fraction >= 0.0 && min_matched_fraction < 1.0)) {
    if (error) *error = "ObjectRecognitionConfig: min_matched_fraction must be in [0, 1)";
    return false;
  }
  return match.isValid(error);
}

std::vector<ObjectRecognition> recognizeObjects(const ObjectDatabase& database,
                                                const ImageFeatures& scene,
                                                const ObjectRecognitionConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  if (database.empty()) throw InputError("recognizeObjects: the object database is empty");
  std::vector<ObjectRecognition> results;
  for (const std::string& object : database.objects()) results.push_back({object});
  const FeatureMatcher matcher(scene, config.match);
  for (std::size_t v = 0; v < database.views().size(); ++v) {
    const ObjectView& view = database.views()[v];
    std::vector<FeatureMatch> found = matcher.match(view.features);
    const int matches = int(found.size());
    const double fraction = double(matches) / double(view.features.size());
    const auto it = std::find(database.objects().begin(), database.objects().end(), view.object);
    ObjectRecognition& result = results[std::size_t(it - database.objects().begin())];
    if (result.best_view < 0 || fraction > result.best_matched_fraction) {
      result.best_matched_fraction = fraction;
      result.best_view = int(v);
      result.best_view_matches = matches;
      result.best_view_match_list = std::move(found);
    }
    // "more than 10% of the keys from any view of the object"
    if (fraction > config.min_matched_fraction) result.present = true;
  }
  return results;
}

}  // namespace hobos::vision
