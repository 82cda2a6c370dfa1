#pragma once
// The report page (report_page.h) of `hobos sim`: the merged map coloured by robot; each
// robot's true, estimated (odometry) and, with --align, corrected trajectories; plots of each
// robot's position error over time (estimated; corrected dashed) and of the alignment
// corrections (how far alignment moved each pose); metrics.json.

#include <nlohmann/json.hpp>

#include "hobos/mission/report_page.h"
#include "hobos/mission/sim_mission.h"

namespace hobos::mission {

// `metrics` is what the mission wrote to metrics.json.
[[nodiscard]] ReportPage simReportPage(const SimMissionResult& result,
                                       const nlohmann::json& metrics);

}  // namespace hobos::mission
