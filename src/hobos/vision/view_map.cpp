#include "hobos/vision/view_map.h"

#include <algorithm>

#include "hobos/core/error.h"

namespace hobos::vision {

bool ViewMapConfig::isValid(std::string* error) const {
  if (!(link_views_within_m >= 0.0) || !(link_views_within_rad >= 0.0)) {
    if (error != nullptr) *error = "view map: link_views_within_m and _rad must be >= 0";
    return false;
  }
  return match.isValid(error) && partition.isValid(error);
}

ViewMap::ViewMap(std::vector<MapView> views, std::vector<int> location_of_view, LocationGraph graph)
    : views_(std::move(views)),
      location_of_view_(std::move(location_of_view)),
      graph_(std::move(graph)) {
  if (views_.empty()) throw InputError("ViewMap: no views");
  if (location_of_view_.size() != views_.size())
    throw InputError("ViewMap: " + std::to_string(location_of_view_.size()) + " locations for " +
                     std::to_string(views_.size()) + " views");
  for (std::size_t v = 0; v < location_of_view_.size(); ++v)
    if (location_of_view_[v] < 0 || location_of_view_[v] >= graph_.locationCount())
      throw InputError("ViewMap: view " + std::to_string(v) + " is in location " +
                       std::to_string(location_of_view_[v]) + " of " +
                       std::to_string(graph_.locationCount()));
  indexLocations();
  for (int l = 0; l < locationCount(); ++l)
    if (viewsOf(l).empty())
      throw InputError("ViewMap: location " + std::to_string(l) + " has no view");
}

void ViewMap::indexLocations() {
  views_of_location_.assign(std::size_t(graph_.locationCount()), {});
  for (std::size_t v = 0; v < views_.size(); ++v)
    views_of_location_[std::size_t(location_of_view_[v])].push_back(int(v));
}

ViewMap ViewMap::build(std::vector<MapView> views, const ViewMapConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  if (views.empty()) throw InputError("ViewMap::build: the mapping run has no views");
  for (std::size_t v = 0; v < views.size(); ++v)
    if (views[v].features.empty())
      throw InputError("ViewMap::build: view " + std::to_string(v) +
                       " has no keypoints (a blank or textureless image cannot be a view)");

  ViewMap map;
  map.consecutive_matches_.reserve(views.size() - 1);
  for (std::size_t k = 1; k < views.size(); ++k) {
    const auto matches = matchFeatures(views[k].features, views[k - 1].features, config.match);
    map.consecutive_matches_.push_back({int(matches.size()), int(views[k].features.size())});
  }
  map.location_of_view_ = partitionIntoLocations(map.consecutive_matches_, config.partition);
  map.graph_ = LocationGraph::chain(map.location_of_view_.back() + 1);
  map.views_ = std::move(views);
  map.indexLocations();

  if (config.link_overlapping_locations) {
    const int n = map.locationCount();
    for (int a = 0; a < n; ++a)
      for (int b = a + 2; b < n; ++b) {
        if (map.graph_.areNeighbours(a, b)) continue;
        bool overlap = false;
        for (const int va : map.viewsOf(a)) {
          for (const int vb : map.viewsOf(b)) {
            const ImageFeatures& fa = map.view(va).features;
            const auto matches = matchFeatures(fa, map.view(vb).features, config.match);
            if (sameLocation({int(matches.size()), int(fa.size())}, config.partition)) {
              overlap = true;
              break;
            }
          }
          if (overlap) break;
        }
        if (overlap) map.graph_.link(a, b);
      }
  }
  if (config.link_views_within_m > 0.0)
    map.graph_ = linkedByPose(map, config.link_views_within_m, config.link_views_within_rad);
  return map;
}

LocationGraph linkedByPose(const ViewMap& map, double within_m, double within_rad) {
  LocationGraph graph = map.graph();
  if (!(within_m > 0.0)) return graph;
  const double most2 = within_m * within_m;
  const double least_cos = std::cos(std::min(within_rad, M_PI));
  for (int a = 0; a < map.viewCount(); ++a)
    for (int b = a + 1; b < map.viewCount(); ++b) {
      const auto& pa = map.view(a).T_world_camera;
      const auto& pb = map.view(b).T_world_camera;
      const int la = map.locationOf(a), lb = map.locationOf(b);
      if (!pa || !pb || la == lb || graph.areNeighbours(la, lb)) continue;
      if ((pa->translation() - pb->translation()).squaredNorm() <= most2 &&
          pa->linear().col(2).dot(pb->linear().col(2)) >= least_cos)
        graph.link(la, lb);
    }
  return graph;
}

}  // namespace hobos::vision
