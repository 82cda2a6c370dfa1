#pragma once
// What `hobos scavenge` writes: metrics.json (each object's time to be found, the robot that
// found it and the error of its reported position; each robot's region, stops, distance,
// replans, localization error and traffic; the deployment's balance) with metrics.csv beside
// it, objects.csv, the floor plan the robots received (map_server PGM + YAML), regions.png (the
// deployment, a colour per robot, its tour's stops dark), each robot's trajectories (TUM) and
// report.html.

#include <filesystem>

#include "hobos/mission/scavenge_mission.h"

namespace hobos::mission {

void writeScavengeOutputs(const std::filesystem::path& dir, const ScavengeMissionResult& result,
                          const ScavengeMissionConfig& config);

}  // namespace hobos::mission
