#pragma once
// The first run of the scavenger hunt (HOBOS paper, "Localization": "The algorithm requires an
// initialization stage in which an environmental map is gathered as a set of captured views
// before the robot can localize"). Each robot drives its region's tour once through the
// building as it is before the hunt (no people, no objects placed yet), guided so that its
// poses are known: the simulator's true pose stands for a surveyed run. It keeps a camera view
// every 1 / image_hz, and the views become its view map (vision/view_map.h).

#include <memory>
#include <string>
#include <vector>

#include "hobos/agent/stop_navigator.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/vision/sift_features.h"
#include "hobos/vision/view_map.h"

namespace hobos::mission {

struct FirstRunConfig {
  double image_hz = 1.0;
  double control_hz = 20.0;  // the scavenger mission sets it, and sift, to the hunt's
  double max_time_s = 900.0;
  // Locations: the paper's 4% keeps a whole office in one location, as the walls stay in view
  // (docs/benchmarks.md, "Localization in the simulator"); 10% gives a location for each part
  // of a room a stop's look-around sees (20% gave half as many views per location, and the HMM
  // trailed the robot more).
  vision::ViewMapConfig view_map = [] {
    vision::ViewMapConfig c;
    c.partition.min_matched_fraction = 0.1;
    return c;
  }();
  vision::SiftConfig sift;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct FirstRun {
  std::shared_ptr<const vision::ViewMap> map;
  double time_s = 0.0;  // simulated
  double distance_m = 0.0;
  std::size_t images = 0, blank_images = 0;  // blank: no keys (a wall too close), not kept
  std::size_t bumps = 0;                      // contacts the infrared missed
  bool tour_done = false;
};

// One robot's first run from `start` along `tour_world` on the floor plan `nav`, seen in
// `building` by `camera` mounted at T_robot_camera. Throws InputError when no image had keys.
[[nodiscard]] FirstRun driveFirstRun(const sim::RayCaster& building, const plan::GridMap& nav,
                                     const std::vector<Eigen::Vector2d>& tour_world,
                                     const sim::Pose2d& start, const sim::DiffDriveConfig& robot,
                                     const agent::StopNavigatorConfig& navigation,
                                     const sim::ColorCamera& camera,
                                     const Transform& T_robot_camera, const FirstRunConfig& config,
                                     std::uint64_t seed);

}  // namespace hobos::mission
