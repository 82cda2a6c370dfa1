#include "hobos/mission/explore_report.h"

#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/trajectory_plots.h"

namespace hobos::mission {

ReportSeries bandwidthSeries(const std::vector<double>& time_s,
                             const std::vector<double>& cumulative_bytes, double window_s) {
  ReportSeries s;
  std::size_t start = 0;
  for (std::size_t k = 1; k < time_s.size() && k < cumulative_bytes.size(); ++k) {
    const double dt = time_s[k] - time_s[start];
    if (dt < window_s && k + 1 < time_s.size()) continue;
    if (dt <= 0.0) continue;
    s.time_s.push_back(time_s[k]);
    s.values.push_back((cumulative_bytes[k] - cumulative_bytes[start]) / dt / 1000.0);
    start = k;
  }
  return s;
}

ReportPage exploreReportPage(const ExploreMissionResult& result, const nlohmann::json& metrics) {
  ReportPage page;
  page.title = "hobos explore: " + result.world + ", " + std::to_string(result.robots.size()) +
               (result.robots.size() == 1 ? " robot" : " robots") + ", " + result.strategy;
  page.metrics = metrics;
  page.mesh = result.merged_mesh;
  if (!result.frontier_world.empty())
    page.cells.push_back({"frontier (the fleet's grid)", result.grid_cell_m, result.frontier_world});
  ReportPlot coverage{"coverage", "Coverage of the box", "share of the box's cells", {}};
  ReportPlot traffic{"traffic", "HOBOSnet traffic", "MB sent (received dashed)", {}};
  ReportPlot bandwidth{
      "bandwidth", "HOBOSnet bandwidth, 10 s means", "kB/s sent (received dashed)", {}};
  ReportPlot corrections{"alignment-corrections", "Alignment corrections",
                         "m the alignment moved each pose", {}};
  ReportSeries fleet_grid{"fleet-grid", "fleet, grid (the paper's)", std::nullopt, false, {}, {}};
  ReportSeries fleet_truth{"fleet-truth", "fleet, ground truth", std::nullopt, true, {}, {}};
  for (const CoverageSample& s : result.coverage) {
    fleet_grid.time_s.push_back(s.time_s);
    fleet_grid.values.push_back(s.grid);
    fleet_truth.time_s.push_back(s.time_s);
    fleet_truth.values.push_back(s.truth);
  }
  coverage.series = {std::move(fleet_grid), std::move(fleet_truth)};
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const ExplorerRun& run = result.robots[i];
    page.robots.push_back({run.name, manifold::robotColor(RobotId(i))});
    page.trajectories.push_back({i, TrajectoryKind::kTrue, positionsOf(run.true_trajectory)});
    page.trajectories.push_back(
        {i, TrajectoryKind::kEstimated, positionsOf(run.estimated_trajectory)});
    if (!run.corrected_trajectory.empty()) {
      page.trajectories.push_back(
          {i, TrajectoryKind::kCorrected, positionsOf(run.corrected_trajectory)});
      ReportSeries moved = distanceOverTime(run.estimated_trajectory, run.corrected_trajectory);
      moved.key = "robot-" + std::to_string(i);
      moved.name = run.name;
      moved.robot = i;
      corrections.series.push_back(std::move(moved));
    }
    for (const PlannedView& v : run.planned_views)
      page.intentions.push_back({i, v.position_world, v.yaw_rad, v.time_s,
                                 run.name + " at " + std::to_string(int(v.time_s)) + " s"});
    ReportSeries grid{"robot-" + std::to_string(i), run.name + ", its grid", i, false, {}, {}};
    std::vector<double> times, sent, received;
    for (const RobotSample& s : run.samples) {
      grid.time_s.push_back(s.time_s);
      grid.values.push_back(s.grid);
      times.push_back(s.time_s);
      sent.push_back(double(s.bytes_sent));
      received.push_back(double(s.bytes_received));
    }
    coverage.series.push_back(std::move(grid));
    if (result.radio == RadioMode::kInProcess) continue;  // no HOBOSnet: no traffic
    const auto megabytes = [](std::vector<double> bytes) {
      for (double& b : bytes) b /= 1e6;
      return bytes;
    };
    const std::string key = "robot-" + std::to_string(i);
    traffic.series.push_back(
        {key + "-sent", run.name + ", sent", i, false, times, megabytes(sent)});
    traffic.series.push_back(
        {key + "-received", run.name + ", received", i, true, times, megabytes(received)});
    ReportSeries sent_rate = bandwidthSeries(times, sent, 10.0);
    sent_rate.key = key + "-sent";
    sent_rate.name = run.name + ", sent";
    sent_rate.robot = i;
    ReportSeries received_rate = bandwidthSeries(times, received, 10.0);
    received_rate.key = key + "-received";
    received_rate.name = run.name + ", received";
    received_rate.robot = i;
    received_rate.dashed = true;
    bandwidth.series.push_back(std::move(sent_rate));
    bandwidth.series.push_back(std::move(received_rate));
  }
  page.plots.push_back(std::move(coverage));
  if (!traffic.series.empty()) {
    page.plots.push_back(std::move(traffic));
    page.plots.push_back(std::move(bandwidth));
  }
  if (!corrections.series.empty()) page.plots.push_back(std::move(corrections));
  return page;
}

}  // namespace hobos::mission
