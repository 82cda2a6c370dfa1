#include "hobos/mission/sim_report.h"

#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/trajectory_plots.h"

namespace hobos::mission {

ReportPage simReportPage(const SimMissionResult& result, const nlohmann::json& metrics) {
  ReportPage page;
  page.title = "hobos sim: " + result.world + ", " + std::to_string(result.robots.size()) +
               (result.robots.size() == 1 ? " robot" : " robots");
  page.metrics = metrics;
  page.mesh = result.merged_mesh;
  ReportPlot error{"position-error", "Position error against the truth",
                   "m (estimated; corrected dashed)", {}};
  ReportPlot corrections{"alignment-corrections", "Alignment corrections",
                         "m the alignment moved each pose", {}};
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const RobotRun& run = result.robots[i];
    const std::string key = "robot-" + std::to_string(i);
    page.robots.push_back({run.name, manifold::robotColor(RobotId(i))});
    page.trajectories.push_back({i, TrajectoryKind::kTrue, positionsOf(run.true_trajectory)});
    page.trajectories.push_back(
        {i, TrajectoryKind::kEstimated, positionsOf(run.estimated_trajectory)});
    // A series of robot i's, named.
    const auto named = [&](ReportSeries s, const std::string& suffix, bool dashed) {
      s.key = key + (suffix.empty() ? "" : "-" + suffix);
      s.name = run.name + (suffix.empty() ? "" : ", " + suffix);
      s.robot = i;
      s.dashed = dashed;
      return s;
    };
    error.series.push_back(named(distanceOverTime(run.true_trajectory, run.estimated_trajectory),
                                 "estimated", false));
    if (run.corrected_trajectory.empty()) continue;
    page.trajectories.push_back(
        {i, TrajectoryKind::kCorrected, positionsOf(run.corrected_trajectory)});
    error.series.push_back(named(distanceOverTime(run.true_trajectory, run.corrected_trajectory),
                                 "corrected", true));
    corrections.series.push_back(
        named(distanceOverTime(run.estimated_trajectory, run.corrected_trajectory), "", false));
  }
  page.plots.push_back(std::move(error));
  if (!corrections.series.empty()) page.plots.push_back(std::move(corrections));
  return page;
}

}  // namespace hobos::mission
