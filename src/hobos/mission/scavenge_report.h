#pragma once
// The report page (report_page.h) of a scavenger hunt: the floor plan in 3-D, each free
// square in the colour of the robot whose region holds it and the blocked squares raised
// grey; each robot's true, odometry and (with vision) localized trajectory; the objects found
// where their finders reported them; the objects found over time, and each robot's position
// error over time, by its localization and by odometry alone; metrics.json.

#include <nlohmann/json.hpp>

#include "hobos/mission/report_page.h"
#include "hobos/mission/scavenge_mission.h"

namespace hobos::mission {

// `metrics` is what the mission wrote to metrics.json.
[[nodiscard]] ReportPage scavengeReportPage(const ScavengeMissionResult& result,
                                            const ScavengeMissionConfig& config,
                                            const nlohmann::json& metrics);

// The horizontal distance between two trajectories at the times of `truth`, every `period_s`
// (the other's pose at or just before each time).
[[nodiscard]] ReportSeries positionErrorSeries(const std::vector<StampedPose>& truth,
                                               const std::vector<StampedPose>& other,
                                               double period_s);

}  // namespace hobos::mission
