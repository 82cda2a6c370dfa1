#pragma once
// What `hobos sim` writes: each robot's map and the merged map as PLY, the kept depth
// images as PNG, trajectories (true and estimated) in TUM format, and metrics.json.

#include <filesystem>

#include "hobos/mission/sim_mission.h"

namespace hobos::mission {

// One line per patch: what Algorithm 1 did with it (alignments.csv).
void writeAlignmentsCsv(const std::filesystem::path& path,
                        const std::vector<align::AlignmentRecord>& records);

void writeSimOutputs(const std::filesystem::path& dir, const SimMissionResult& result,
                     const SimMissionConfig& config);

}  // namespace hobos::mission
