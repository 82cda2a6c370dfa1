#pragma once
// What `hobos sim` writes: each robot's map as PLY and the merged map as PLY and GLB, the kept depth
// images as PNG, trajectories (true and estimated) in TUM format, metrics.json with
// metrics.csv beside it, and report.html (sim_report.h).

#include <filesystem>
#include <nlohmann/json.hpp>

#include "hobos/mission/sim_mission.h"

namespace hobos::mission {

// A robot's alignment outputs in its folder: trajectory_corrected.tum, alignments.csv (one
// line per patch: what Algorithm 1 did with it); returns the summary for metrics.json.
nlohmann::json writeAlignmentOutputs(const std::filesystem::path& robot_dir,
                                     const std::vector<align::AlignmentRecord>& records,
                                     const std::vector<StampedPose>& corrected_trajectory);

void writeSimOutputs(const std::filesystem::path& dir, const SimMissionResult& result,
                     const SimMissionConfig& config);

}  // namespace hobos::mission
