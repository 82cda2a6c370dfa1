#pragma once
// What a query image matches in the view map: the matched keypoints against every view, the
// correspondence C(i) of each location (HOBOS paper, after Eq. 2: "the maximum correspondence
// with a constituent view of the i-th location"), and the naive best-view match (the view with
// the most matched keypoints, the paper's "initial naive approach").

#include <span>
#include <vector>

#include "hobos/vision/feature_matching.h"
#include "hobos/vision/sift_features.h"
#include "hobos/vision/view_map.h"

namespace hobos::vision {

struct ViewMapCorrespondences {
  std::vector<int> view_matches;           // matched query keypoints against each view
  std::vector<int> location_matches;       // C(i), the maximum over location i's views
  std::vector<int> best_view_of_location;  // the view giving C(i); -1 if C(i) = 0
  int best_view = -1;                      // naive match: most matched view; -1 if none matched
  int best_location = -1;                  // the naive match's location (argmax C)

  [[nodiscard]] bool anyMatch() const { return best_view >= 0; }
};

// C(i) and the naive match from per-view match counts (ties: the lowest index). Throws
// InputError if the spans differ in size or a location is out of [0, location_count).
[[nodiscard]] ViewMapCorrespondences correspondencesFromViewMatches(
    std::span<const int> view_matches, std::span<const int> location_of_view, int location_count);

// Matches the query against every view of the map (the query's keypoints as the match's
// query, so counts are of the query's keypoints).
[[nodiscard]] ViewMapCorrespondences matchAgainstViewMap(const ViewMap& map,
                                                         const ImageFeatures& query,
                                                         const MatchConfig& config = {});

}  // namespace hobos::vision
