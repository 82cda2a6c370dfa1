#include "hobos/vision/location_partition.h"

#include "hobos/core/error.h"

namespace hobos::vision {

bool LocationPartitionConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(min_matched_fraction >= 0.0 && min_matched_fraction <= 1.0))
    return fail("LocationPartitionConfig: min_matched_fraction must be in [0, 1]");
  if (min_matched_keypoints < 0)
    return fail("LocationPartitionConfig: min_matched_keypoints must be >= 0");
  return true;
}

bool sameLocation(const ConsecutiveMatch& match, const LocationPartitionConfig& config) {
  const bool enough_fraction =
      match.keypoints > 0 &&
      double(match.matched_keypoints) >= config.min_matched_fraction * double(match.keypoints);
  const bool enough_count = match.matched_keypoints >= config.min_matched_keypoints;
  if (config.rule == NewLocationRule::kBothBelow) return enough_fraction || enough_count;
  return enough_fraction && enough_count;
}

std::vector<int> partitionIntoLocations(std::span<const ConsecutiveMatch> matches_to_previous,
                                        const LocationPartitionConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  std::vector<int> location_of_image{0};
  location_of_image.reserve(matches_to_previous.size() + 1);
  for (std::size_t k = 0; k < matches_to_previous.size(); ++k) {
    const ConsecutiveMatch& m = matches_to_previous[k];
    if (m.matched_keypoints < 0 || m.keypoints < 0 || m.matched_keypoints > m.keypoints)
      throw InputError("partitionIntoLocations: image " + std::to_string(k + 1) + " has " +
                       std::to_string(m.matched_keypoints) + " matches of " +
                       std::to_string(m.keypoints) + " keypoints");
    const int previous = location_of_image.back();
    location_of_image.push_back(sameLocation(m, config) ? previous : previous + 1);
  }
  return location_of_image;
}

}  // namespace hobos::vision
