#pragma once
// The report page (report_page.h) of an exploration mission: the merged map coloured by
// robot; each robot's true, estimated (odometry) and corrected trajectories; its planned
// views as intentions; the fleet's frontier at the end (border cells of the union of the
// grids) as a layer; coverage over time for the fleet (grid and ground truth) and per robot
// (its own grid); with HOBOSnet, each robot's traffic and bandwidth over time; with alignment,
// how far it moved each robot's poses (trajectory_plots.h); metrics.json.

#include <nlohmann/json.hpp>

#include "hobos/mission/explore_mission.h"
#include "hobos/mission/report_page.h"

namespace hobos::mission {

// `metrics` is what the mission wrote to metrics.json.
[[nodiscard]] ReportPage exploreReportPage(const ExploreMissionResult& result,
                                           const nlohmann::json& metrics);

// Bandwidth over windows of at least `window_s`: bytes per second between the samples that
// start and end each window, in kB/s, at the window's end.
[[nodiscard]] ReportSeries bandwidthSeries(const std::vector<double>& time_s,
                                           const std::vector<double>& cumulative_bytes,
                                           double window_s);

}  // namespace hobos::mission
