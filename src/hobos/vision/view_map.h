#pragma once
// The environmental representation (HOBOS paper, "Environmental Representation"): the views of
// a mapping run, each a set of SIFT keypoints captured at a recorded pose, grouped into
// locations by location_partition.h, with the locations' neighbourhood (location_graph.h).
//
// Neighbours: locations consecutive in the run. Optionally (not in the paper) also two
// locations of which some view of one matches some view of the other by the same rule that
// keeps consecutive views together: the robot saw the same place twice, or the places overlap,
// so it can move from one to the other as it can between consecutive locations. Or (not in
// the paper either) two locations with views recorded near each other: a run that passes a
// place twice, or its look-around at a stop, leaves locations that are steps apart in space
// but far apart in the run, and the robot may go from one to the other in a step.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hobos/core/types.h"
#include "hobos/vision/feature_matching.h"
#include "hobos/vision/location_graph.h"
#include "hobos/vision/location_partition.h"
#include "hobos/vision/sift_features.h"

namespace hobos::vision {

struct MapView {
  ImageFeatures features;
  std::optional<Transform> T_world_camera;  // the recorded pose, if any
};

struct ViewMapConfig {
  MatchConfig match;
  LocationPartitionConfig partition;
  // Link non-consecutive locations whose views match (see above). Matches every pair of views
  // in different, non-consecutive locations: quadratic in the views.
  bool link_overlapping_locations = false;
  // Link locations with views whose recorded camera positions are at most link_views_within_m
  // apart and whose optical axes make at most link_views_within_rad (0 m: not; views without a
  // recorded pose are left out). Quadratic in the views, but no matching.
  double link_views_within_m = 0.0;
  double link_views_within_rad = M_PI;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

class ViewMap {
 public:
  // Partitions a mapping run's views (in capture order) into locations, each view matched to
  // its predecessor. Throws InputError for no views, a view without keypoints (naming its
  // index) or an invalid config.
  [[nodiscard]] static ViewMap build(std::vector<MapView> views, const ViewMapConfig& config = {});

  // A map from a partition made elsewhere: location_of_view[v] is view v's location, the
  // locations numbered 0.. without gaps, and graph has as many locations. Throws InputError
  // otherwise or for no views.
  ViewMap(std::vector<MapView> views, std::vector<int> location_of_view, LocationGraph graph);

  [[nodiscard]] int viewCount() const { return int(views_.size()); }
  [[nodiscard]] int locationCount() const { return graph_.locationCount(); }
  [[nodiscard]] const MapView& view(int v) const { return views_[std::size_t(v)]; }
  [[nodiscard]] const std::vector<MapView>& views() const { return views_; }
  [[nodiscard]] int locationOf(int view) const { return location_of_view_[std::size_t(view)]; }
  [[nodiscard]] const std::vector<int>& locationOfView() const { return location_of_view_; }
  [[nodiscard]] const std::vector<int>& viewsOf(int location) const {
    return views_of_location_[std::size_t(location)];
  }
  [[nodiscard]] const LocationGraph& graph() const { return graph_; }
  // How each view k >= 1 matched view k - 1 when the map was built (empty otherwise).
  [[nodiscard]] const std::vector<ConsecutiveMatch>& consecutiveMatches() const {
    return consecutive_matches_;
  }

 private:
  ViewMap() = default;
  void indexLocations();

  std::vector<MapView> views_;
  std::vector<int> location_of_view_;
  std::vector<std::vector<int>> views_of_location_;
  LocationGraph graph_;
  std::vector<ConsecutiveMatch> consecutive_matches_;
};

// The map's graph with links added between locations that have views recorded at most
// within_m apart with optical axes at most within_rad apart (ViewMapConfig::link_views_within_m;
// within_m 0: the graph as it is). Views without a recorded pose are left out.
[[nodiscard]] LocationGraph linkedByPose(const ViewMap& map, double within_m, double within_rad);

}  // namespace hobos::vision
