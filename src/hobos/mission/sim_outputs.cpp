#include "hobos/mission/sim_outputs.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "hobos/io/atomic_file.h"
#include "hobos/io/gltf_writer.h"
#include "hobos/io/image_file.h"
#include "hobos/io/metrics_csv.h"
#include "hobos/io/ply_writer.h"
#include "hobos/io/trajectory_file.h"
#include "hobos/mission/sim_report.h"

namespace hobos::mission {
namespace {

nlohmann::json toJson(const MapAccuracy& a) {
  return {{"mesh_vertices", a.vertices},
          {"mean_error_m", a.mean_error_m},
          {"median_error_m", a.median_error_m},
          {"seen_surface_samples", a.seen_points},
          {"completeness", a.completeness}};
}

// One line per patch: what Algorithm 1 did with it, and the pose graph solve it triggered.
void writeAlignmentsCsv(const std::filesystem::path& path,
                        const std::vector<align::AlignmentRecord>& records) {
  io::writeFileAtomically(path, [&](std::ostream& out) {
    out << "robot,patch,reference_robot,reference_patch,outcome,icp_status,fitness,inlier_rmse_m,"
           "correction_m,correction_deg,overlap_m3,time_s,map_thread_time_s,graph_solve_s,"
           "patches_moved\n";
    for (const align::AlignmentRecord& r : records) {
      const double angle_deg =
          Eigen::AngleAxisd(r.T_correction.linear()).angle() * 180.0 / 3.14159265358979323846;
      char line[320];
      std::snprintf(line, sizeof(line), "%u,%u,%s,%s,%s,%s,%.4f,%.5f,%.4f,%.3f,%.2f,%.4f,%.5f,%.5f,%zu\n",
                    r.candidate.robot, r.candidate.patch,
                    r.reference ? std::to_string(r.reference->key.robot).c_str() : "",
                    r.reference ? std::to_string(r.reference->key.patch).c_str() : "",
                    align::toString(r.outcome), r.reference ? align::toString(r.icp.status) : "",
                    r.icp.fitness, r.icp.inlier_rmse_m, r.T_correction.translation().norm(),
                    angle_deg, r.reference ? r.reference->overlap_m3 : 0.0, r.compute_time_s,
                    r.map_thread_time_s, r.graph_solve.time_s, r.moved_patches.size());
      out << line;
    }
  });
}

}  // namespace

nlohmann::json writeAlignmentOutputs(const std::filesystem::path& robot_dir,
                                     const std::vector<align::AlignmentRecord>& records,
                                     const std::vector<StampedPose>& corrected_trajectory) {
  io::writeTumTrajectory(robot_dir / "trajectory_corrected.tum", timedPoses(corrected_trajectory));
  writeAlignmentsCsv(robot_dir / "alignments.csv", records);
  const AlignmentSummary a = summarizeAlignments(records);
  return {{"patches", a.patches},
          {"corrected", a.corrected},
          {"fused", a.fused},
          {"no_reference", a.no_reference},
          {"icp_failed", a.icp_failed},
          {"rejected", a.rejected},
          {"median_time_s", a.median_time_s},
          {"max_time_s", a.max_time_s},
          {"median_map_thread_s", a.median_map_thread_s},
          {"max_map_thread_s", a.max_map_thread_s}};
}

void writeSimOutputs(const std::filesystem::path& dir, const SimMissionResult& result,
                     const SimMissionConfig& config) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "images");
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotRun& run : result.robots) {
    const fs::path robot_dir = dir / run.name;
    fs::create_directories(robot_dir);
    io::writePly(robot_dir / "map.ply", run.mesh);
    io::writeTumTrajectory(robot_dir / "trajectory_true.tum", timedPoses(run.true_trajectory));
    io::writeTumTrajectory(robot_dir / "trajectory_estimated.tum",
                           timedPoses(run.estimated_trajectory));
    nlohmann::json alignment = nullptr;
    if (config.align_patches) {
      alignment = writeAlignmentOutputs(robot_dir, run.alignments, run.corrected_trajectory);
      alignment["corrected_trajectory"] = {{"rmse_m", run.corrected.rmse_m},
                                           {"final_error_m", run.corrected.final_error_m}};
    }
    robots.push_back({{"name", run.name},
                      {"alignment", alignment},
                      {"depth_frames", run.depth_frames},
                      {"patches", run.map->privateMap().size()},
                      {"finished_route", run.finished},
                      {"collided", run.collided},
                      {"map", toJson(run.accuracy)},
                      {"trajectory",
                       {{"length_m", run.trajectory.length_m},
                        {"rmse_m", run.trajectory.rmse_m},
                        {"final_error_m", run.trajectory.final_error_m},
                        {"final_error_percent_of_length",
                         run.trajectory.length_m > 0.0
                             ? 100.0 * run.trajectory.final_error_m / run.trajectory.length_m
                             : 0.0}}}});
  }
  io::writePly(dir / "map.ply", result.merged_mesh);
  // The merged map for glTF viewers too; each robot's map is PLY only.
  io::writeGlb(dir / "map.glb", result.merged_mesh);
  for (const SavedFrame& frame : result.saved) {
    const std::string stem =
        result.robots[std::size_t(frame.robot)].name + "_depth_" + std::to_string(frame.frame);
    io::writeDepthPngMm(dir / "images" / (stem + "_mm.png"), frame.depth);
    io::writeDepthPreviewPng(dir / "images" / (stem + ".png"), frame.depth,
                             float(config.camera.max_range_m));
    io::writeColorPng(dir / "images" /
                          (result.robots[std::size_t(frame.robot)].name + "_color_" +
                           std::to_string(frame.frame) + ".png"),
                      frame.color);
  }
  const nlohmann::json metrics = {
      {"world", result.world},
      {"route", config.route},
      {"laps", config.laps},
      {"robots", robots},
      {"merged_map", toJson(result.merged_accuracy)},
      {"mapped_with", config.map_with_true_poses ? "true poses" : "odometry"},
      {"voxel_size_m", config.map.voxel_size_m},
      {"truncation_m", config.map.integrator.truncation_m},
      {"sim_time_s", result.sim_time_s},
      {"wall_time_s", result.wall_time_s},
      {"metrics_wall_s", result.metrics_wall_s},
      {"real_time_factor", result.wall_time_s > 0.0 ? result.sim_time_s / result.wall_time_s : 0.0},
  };
  io::writeMetricsFiles(dir / "metrics.json", metrics);
  writeReportPage(dir / "report.html", simReportPage(result, metrics));
}

}  // namespace hobos::mission
