#pragma once
// What `hobos explore` writes: the merged map (PLY and GLB, coloured by robot as in paper
// 000's Fig. 1b), each robot's map (PLY) and trajectories (TUM), coverage over time (CSV:
// time, grid coverage, ground-truth coverage) and metrics.json (time to the stop coverage, distance
// per robot, next-best-view times, messages, why the mission ended, and with HOBOSnet each robot's
// network traffic: frames and bytes sent in all and per minute, lost frames, airtime, fleet
// items and positions by kind; the patch updates against whole patches) with metrics.csv
// beside it (io/metrics_csv.h), and report.html (explore_report.h).

#include <filesystem>

#include "hobos/mission/explore_mission.h"

namespace hobos::mission {

void writeExploreOutputs(const std::filesystem::path& dir, const ExploreMissionResult& result,
                         const ExploreMissionConfig& config);

// The median and the maximum of some values (0, 0 when empty).
[[nodiscard]] std::pair<double, double> medianAndMax(std::vector<double> values);

}  // namespace hobos::mission
