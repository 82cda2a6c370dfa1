#pragma once
// The partition of a mapping run's images into locations (HOBOS paper, "Environmental
// Representation"): "A new location aggregates views until there is an insufficient number of
// matching keypoints between sequentially captured images. Two sequential views are considered
// to be part of the same location if at least 4 percent of keypoints are matched and if there
// are at least 6 matched keypoints."
//
// So an image starts a new location when fewer than 4% of its keypoints OR fewer than 6
// keypoints match the previous image (the paper's rule, the default). Issue 8 words it as
// "fewer than 4% and fewer than 6"; that reading is kept as an option.
//
// The fraction is of the newer image's keypoints (the query of the match), which the paper
// leaves open.

#include <span>
#include <string>
#include <vector>

namespace hobos::vision {

enum class NewLocationRule {
  kEitherBelow,  // paper: same location only if both thresholds are met
  kBothBelow,    // issue 8's wording: a new location only if both thresholds fail
};

struct LocationPartitionConfig {
  double min_matched_fraction = 0.04;
  int min_matched_keypoints = 6;
  NewLocationRule rule = NewLocationRule::kEitherBelow;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// How image k of a run matched image k - 1.
struct ConsecutiveMatch {
  int matched_keypoints = 0;  // keypoints of image k that matched image k - 1
  int keypoints = 0;          // keypoints of image k
};

// Whether image k stays in the location of image k - 1.
[[nodiscard]] bool sameLocation(const ConsecutiveMatch& match,
                                const LocationPartitionConfig& config = {});

// The location of each image of a run: image 0 opens location 0, image k (k >= 1) stays in its
// predecessor's location or opens the next one according to matches_to_previous[k - 1]. Returns
// matches_to_previous.size() + 1 indices, consecutive and starting at 0. Throws InputError for
// an invalid config or a match with negative counts or more matches than keypoints.
[[nodiscard]] std::vector<int> partitionIntoLocations(
    std::span<const ConsecutiveMatch> matches_to_previous,
    const LocationPartitionConfig& config = {});

}  // namespace hobos::vision
