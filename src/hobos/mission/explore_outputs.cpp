#include "hobos/mission/explore_outputs.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hobos/io/atomic_file.h"
#include "hobos/io/gltf_writer.h"
#include "hobos/io/metrics_csv.h"
#include "hobos/io/ply_writer.h"
#include "hobos/io/trajectory_file.h"
#include "hobos/mission/explore_report.h"
#include "hobos/mission/sim_outputs.h"

namespace hobos::mission {

std::pair<double, double> medianAndMax(std::vector<double> values) {
  if (values.empty()) return {0.0, 0.0};
  std::sort(values.begin(), values.end());
  return {values[values.size() / 2], values.back()};
}

namespace {

// One robot's HOBOSnet traffic, with its rates per minute of simulated time.
nlohmann::json networkJson(const NetworkRun& n, double sim_time_s) {
  const double minutes = sim_time_s > 0.0 ? sim_time_s / 60.0 : 0.0;
  const auto perMinute = [&](std::uint64_t count) {
    return minutes > 0.0 ? double(count) / minutes : 0.0;
  };
  return {
      {"frames_sent", n.node.frames_sent},
      {"bytes_sent", n.node.bytes_sent},
      {"frames_sent_per_min", perMinute(n.node.frames_sent)},
      {"bytes_sent_per_min", perMinute(n.node.bytes_sent)},
      {"frames_received", n.radio.frames_received},
      {"bytes_received", n.radio.bytes_received},
      {"frames_lost", n.radio.frames_lost},
      {"packets_resent", n.radio.packets_resent},
      {"airtime_s", n.radio.airtime_s},
      {"frames_dropped", n.node.droppedTotal()},
      {"discoveries", n.node.discoveries_proactive + n.node.discoveries_on_demand},
      {"state_updates_originated", n.node.messages_originated},
      {"state_updates_delivered", n.node.messages_delivered},
      {"fleet_items_sent", n.node.fleet_items_sent},
      {"fleet_item_bytes_sent", n.node.fleet_item_bytes_sent},
      {"fleet_items_received", n.node.fleet_items_received},
      {"fleet_items_received_again", n.node.fleet_duplicates},
      {"positions_sent", n.node.positions_sent},
      {"position_bytes_sent", n.node.position_bytes_sent},
      {"published",
       {{"patch_versions", n.link.patch_versions_published},
        {"patch_bytes", n.link.patch_bytes_published},
        {"grids", n.link.grids_published},
        {"grid_bytes", n.link.grid_bytes_published},
        {"positions", n.link.positions_published}}},
      {"received",
       {{"patch_versions", n.link.patch_versions_received},
        {"patch_bytes", n.link.patch_bytes_received},
        {"grids", n.link.grids_received},
        {"grid_bytes", n.link.grid_bytes_received},
        {"positions", n.link.positions_received},
        {"rejected", n.link.rejected},
        {"duplicates", n.link.duplicates},
        {"versions_waiting", n.versions_waiting}}},
  };
}

}  // namespace

void writeExploreOutputs(const std::filesystem::path& dir, const ExploreMissionResult& result,
                         const ExploreMissionConfig& config) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  nlohmann::json robots = nlohmann::json::array();
  std::vector<double> all_nbv;
  for (const ExplorerRun& run : result.robots) {
    const fs::path robot_dir = dir / run.name;
    fs::create_directories(robot_dir);
    io::writePly(robot_dir / "map.ply", run.mesh);
    io::writeTumTrajectory(robot_dir / "trajectory_true.tum", timedPoses(run.true_trajectory));
    io::writeTumTrajectory(robot_dir / "trajectory_estimated.tum",
                           timedPoses(run.estimated_trajectory));
    const nlohmann::json alignment =
        config.agent.align_patches
            ? writeAlignmentOutputs(robot_dir, run.alignments, run.corrected_trajectory)
            : nlohmann::json(nullptr);
    auto poseError = [&](const std::vector<StampedPose>& estimate) {
      if (estimate.empty()) return nlohmann::json(nullptr);
      const TrajectoryError e = trajectoryError(run.true_trajectory, estimate);
      return nlohmann::json{{"rmse_m", e.rmse_m}, {"final_m", e.final_error_m}};
    };
    const nlohmann::json pose_error = {{"odometry", poseError(run.estimated_trajectory)},
                                       {"planning", poseError(run.planning_trajectory)},
                                       {"corrected", poseError(run.corrected_trajectory)}};
    const auto [median, max] = medianAndMax(run.nbv_times_s);
    // What its own grid held at the end (what it saw and what it received).
    const nlohmann::json grid_coverage =
        run.samples.empty() ? nlohmann::json(nullptr) : nlohmann::json(run.samples.back().grid);
    all_nbv.insert(all_nbv.end(), run.nbv_times_s.begin(), run.nbv_times_s.end());
    robots.push_back({{"name", run.name},
                      {"start", {run.start.x_m, run.start.y_m, run.start.yaw_rad}},
                      {"grid_coverage", grid_coverage},
                      {"distance_m", run.distance_m},
                      {"views_planned", run.views_planned},
                      {"views_failed", run.views_failed},
                      {"nbv_time_median_s", median},
                      {"nbv_time_max_s", max},
                      {"collided", run.collided},
                      {"stopped_because", run.done_reason},
                      {"dropped_messages", run.dropped_messages},
                      {"pose_error", pose_error},
                      {"network", run.network ? networkJson(*run.network, result.sim_time_s)
                                              : nlohmann::json(nullptr)},
                      {"alignment", alignment}});
  }
  io::writePly(dir / "map.ply", result.merged_mesh);
  // The merged map for glTF viewers too; each robot's map, much the same map again, is PLY only.
  io::writeGlb(dir / "map.glb", result.merged_mesh);
  std::ostringstream csv;
  csv << "time_s,grid_coverage,truth_coverage\n";
  for (const CoverageSample& s : result.coverage)
    csv << s.time_s << "," << s.grid << "," << s.truth << "\n";
  const std::string text = csv.str();
  io::writeFileAtomically(dir / "coverage.csv", [&](std::ostream& out) { out << text; });
  const auto [nbv_median, nbv_max] = medianAndMax(all_nbv);
  const CoverageSample last = result.coverage.empty() ? CoverageSample{} : result.coverage.back();
  const nlohmann::json metrics = {
      {"world", result.world},
      {"strategy", result.strategy},
      {"robots", robots},
      {"stop_coverage", config.stop_coverage},
      {"time_to_stop_coverage_s",
       result.stop_time_s >= 0.0 ? nlohmann::json(result.stop_time_s) : nlohmann::json(nullptr)},
      {"ended_because", result.end_reason},
      {"final_grid_coverage", last.grid},
      {"final_truth_coverage", last.truth},
      {"map_mean_error_m", result.merged_map.mean_error_m},
      {"box_cells", result.box_cells},
      {"observable_cells", result.observable_cells},
      {"grid_cell_m", config.agent.grid_cell_m},
      {"marking", config.agent.marking == explore::ViewMode::kFrustum ? "frustum" : "visibility"},
      {"nbv_time_median_s", nbv_median},
      {"nbv_time_max_s", nbv_max},
      {"messages",
       {{"patches", result.messages[std::size_t(agent::MessageKind::kPatch)]},
        {"grids", result.messages[std::size_t(agent::MessageKind::kGrid)]},
        {"positions", result.messages[std::size_t(agent::MessageKind::kPosition)]},
        {"bytes", result.message_bytes}}},
      {"radio", toString(result.radio)},
      {"links_up_fraction", result.links_up_fraction},
      {"partitioned_fraction", result.partitioned_fraction},
      {"max_partitions", result.max_partitions},
      {"patch_updates",
       {{"patches", result.patches.patches},
        {"updates", result.patches.updates},
        {"update_bytes", result.patches.update_bytes},
        {"whole_patch_raw_bytes", result.patches.raw_bytes},
        {"whole_patch_encoded_bytes", config.measure_whole_patches
                                          ? nlohmann::json(result.patches.whole_bytes)
                                          : nlohmann::json(nullptr)},
        {"later_updates", result.patches.later_updates},
        {"later_update_bytes", result.patches.later_update_bytes},
        {"later_whole_patch_raw_bytes", result.patches.later_raw_bytes},
        {"later_whole_patch_encoded_bytes", config.measure_whole_patches
                                                ? nlohmann::json(result.patches.later_whole_bytes)
                                                : nlohmann::json(nullptr)}}},
      {"mapped_with", config.map_with_true_poses ? "true poses" : "odometry"},
      {"sim_time_s", result.sim_time_s},
      {"wall_time_s", result.wall_time_s},
  };
  io::writeMetricsFiles(dir / "metrics.json", metrics);
  writeReportPage(dir / "report.html", exploreReportPage(result, metrics));
}

}  // namespace hobos::mission
