#pragma once
// The smallest exploration of test_explore_mission.cpp (two robots, two small rooms), with
// patch alignment for the corrected trajectories and HOBOSnet on ideal links for the traffic:
// the mission of the report page's tests.

#include "hobos/mission/explore_mission.h"

namespace hobos::test {

inline mission::ExploreMissionConfig smallMission() {
  mission::ExploreMissionConfig config;
  config.robots = 2;
  config.camera.width_px = 160;
  config.camera.height_px = 128;
  config.agent.map.voxel_size_m = 0.1f;
  config.agent.map.integrator.truncation_m = 0.3f;
  config.agent.visible.pixel_stride = 2;
  config.agent.marking = explore::ViewMode::kVisibility;
  config.agent.align_patches = true;
  config.max_time_s = 120.0;
  return config;
}

}  // namespace hobos::test
