#include "hobos/vision/view_correspondences.h"

#include <string>

#include "hobos/core/error.h"

namespace hobos::vision {

ViewMapCorrespondences correspondencesFromViewMatches(std::span<const int> view_matches,
                                                      std::span<const int> location_of_view,
                                                      int location_count) {
  if (view_matches.size() != location_of_view.size())
    throw InputError("correspondences: " + std::to_string(view_matches.size()) +
                     " match counts for " + std::to_string(location_of_view.size()) + " views");
  ViewMapCorrespondences c;
  c.view_matches.assign(view_matches.begin(), view_matches.end());
  c.location_matches.assign(std::size_t(std::max(location_count, 0)), 0);
  c.best_view_of_location.assign(c.location_matches.size(), -1);
  int best_count = 0;
  for (std::size_t v = 0; v < view_matches.size(); ++v) {
    const int l = location_of_view[v];
    if (l < 0 || l >= location_count)
      throw InputError("correspondences: view " + std::to_string(v) + " in location " +
                       std::to_string(l) + " of " + std::to_string(location_count));
    const int count = view_matches[v];
    if (count > c.location_matches[std::size_t(l)]) {  // C(i): the best view of location i
      c.location_matches[std::size_t(l)] = count;
      c.best_view_of_location[std::size_t(l)] = int(v);
    }
    if (count > best_count) {
      best_count = count;
      c.best_view = int(v);
      c.best_location = l;
    }
  }
  return c;
}

ViewMapCorrespondences matchAgainstViewMap(const ViewMap& map, const ImageFeatures& query,
                                           const MatchConfig& config) {
  std::vector<int> view_matches(std::size_t(map.viewCount()), 0);
  for (int v = 0; v < map.viewCount(); ++v)
    view_matches[std::size_t(v)] = int(matchFeatures(query, map.view(v).features, config).size());
  return correspondencesFromViewMatches(view_matches, map.locationOfView(), map.locationCount());
}

}  // namespace hobos::vision
