#include "hobos/mission/align_experiment.h"

#include <algorithm>
#include <cstdio>

#include "hobos/core/median.h"
#include "hobos/mission/sim_outputs.h"

namespace hobos::mission {
namespace {

std::size_t patchesIn(const SimMissionResult& result) {
  std::size_t n = 0;
  for (const RobotRun& run : result.robots) n += run.map->privateMap().size();
  return n;
}

}  // namespace

std::vector<AlignRunSummary> runAlignExperiment(const sim::World& world,
                                                const AlignExperimentConfig& config,
                                                const AlignExperimentProgress& progress,
                                                const AlignMissionProgress& mission_progress) {
  std::vector<AlignRunSummary> runs;
  for (const std::uint64_t seed : config.seeds) {
    AlignRunSummary row;
    row.seed = seed;
    SimMissionConfig mission = config.mission;
    mission.seed = seed;
    for (const bool align : {false, true}) {
      mission.align_patches = align;
      const int index = int(2 * runs.size()) + (align ? 1 : 0);
      const int missions = int(2 * config.seeds.size());
      const SimMissionResult result =
          runSimMission(world, mission, [&](double sim_time_s, double route_done) {
            if (mission_progress) mission_progress(index, missions, sim_time_s, route_done);
          });
      if (align) {
        std::vector<align::AlignmentRecord> records;
        for (const RobotRun& run : result.robots) {
          row.corrected.push_back(run.corrected);
          records.insert(records.end(), run.alignments.begin(), run.alignments.end());
        }
        row.alignment = summarizeAlignments(records);
        row.map_aligned = result.merged_accuracy;
        row.patches_aligned = patchesIn(result);
        row.wall_aligned_s = result.wall_time_s;
      } else {
        for (const RobotRun& run : result.robots) {
          row.odometry.push_back(run.trajectory);
          row.colocalized_at_s.push_back(run.colocalized_at_s.value_or(-1.0));
        }
        row.map_odometry = result.merged_accuracy;
        row.patches_odometry = patchesIn(result);
        row.wall_odometry_s = result.wall_time_s;
      }
      if (!config.out.empty())
        writeSimOutputs(
            config.out / ("seed-" + std::to_string(seed)) / (align ? "aligned" : "odometry"),
            result, mission);
    }
    runs.push_back(row);
    if (progress) progress(row, int(runs.size()), int(config.seeds.size()));
  }
  return runs;
}

namespace {

// "a / b / ..." of one value per robot.
template <typename Value>
std::string perRobot(const std::vector<TrajectoryError>& errors, Value value, const char* format) {
  std::string out;
  char text[32];
  for (std::size_t i = 0; i < errors.size(); ++i) {
    std::snprintf(text, sizeof(text), format, value(errors[i]));
    out += (i ? " / " : "") + std::string(text);
  }
  return out;
}

double finalError(const TrajectoryError& e) { return e.final_error_m; }
double length(const TrajectoryError& e) { return e.length_m; }

}  // namespace

std::string alignTableMarkdown(const std::vector<AlignRunSummary>& runs) {
  std::string out =
      "| seed | length (m) | end drift odometry (m) | end drift corrected (m) | map mean error "
      "odometry (m) | map mean error aligned (m) | patches aligned / corrected / fused / no "
      "reference / ICP failed / rejected | time per patch median / max (s) | map thread per patch "
      "median / max (s) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  char line[768];
  std::vector<double> drift_before, drift_after, error_before, error_after, times;
  for (const AlignRunSummary& r : runs) {
    const AlignmentSummary& a = r.alignment;
    std::snprintf(
        line, sizeof(line),
        "| %llu | %s | %s | %s | %.4f | %.4f | %zu / %zu / %zu / %zu / %zu / %zu | "
        "%.3f / %.3f | %.4f / %.4f |\n",
        static_cast<unsigned long long>(r.seed), perRobot(r.odometry, length, "%.1f").c_str(),
        perRobot(r.odometry, finalError, "%.3f").c_str(),
        perRobot(r.corrected, finalError, "%.3f").c_str(), r.map_odometry.mean_error_m,
        r.map_aligned.mean_error_m, a.patches, a.corrected, a.fused, a.no_reference, a.icp_failed,
        a.rejected, a.median_time_s, a.max_time_s, a.median_map_thread_s, a.max_map_thread_s);
    out += line;
    for (const TrajectoryError& e : r.odometry) drift_before.push_back(e.final_error_m);
    for (const TrajectoryError& e : r.corrected) drift_after.push_back(e.final_error_m);
    error_before.push_back(r.map_odometry.mean_error_m);
    error_after.push_back(r.map_aligned.mean_error_m);
    times.push_back(a.median_time_s);
  }
  std::snprintf(line, sizeof(line), "| median | | %.3f | %.3f | %.4f | %.4f | | %.3f | |\n",
                median(drift_before), median(drift_after), median(error_before),
                median(error_after), median(times));
  out += line;
  return out;
}

std::string alignRunsCsv(const std::vector<AlignRunSummary>& runs) {
  std::string out =
      "seed,robot,length_m,colocalized_at_s,drift_odometry_m,drift_corrected_m,rmse_odometry_m,"
      "rmse_corrected_m,map_error_odometry_m,map_error_aligned_m,completeness_odometry,"
      "completeness_aligned,patches_odometry,patches_aligned,aligned,corrected,fused,"
      "no_reference,icp_failed,rejected,time_median_s,time_max_s,map_thread_median_s,"
      "map_thread_max_s,wall_odometry_s,"
      "wall_aligned_s\n";
  char line[768];
  for (const AlignRunSummary& r : runs) {
    const AlignmentSummary& a = r.alignment;
    for (std::size_t i = 0; i < r.odometry.size() && i < r.corrected.size(); ++i) {
      std::snprintf(line, sizeof(line),
                    "%llu,%zu,%.2f,%.2f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.4f,%.4f,%zu,%zu,%zu,%zu,"
                    "%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%.1f,%.1f\n",
                    static_cast<unsigned long long>(r.seed), i, r.odometry[i].length_m,
                    r.colocalized_at_s[i], r.odometry[i].final_error_m,
                    r.corrected[i].final_error_m, r.odometry[i].rmse_m, r.corrected[i].rmse_m,
                    r.map_odometry.mean_error_m, r.map_aligned.mean_error_m,
                    r.map_odometry.completeness, r.map_aligned.completeness, r.patches_odometry,
                    r.patches_aligned, a.patches, a.corrected, a.fused, a.no_reference,
                    a.icp_failed, a.rejected, a.median_time_s, a.max_time_s, a.median_map_thread_s,
                    a.max_map_thread_s, r.wall_odometry_s, r.wall_aligned_s);
      out += line;
    }
  }
  return out;
}

}  // namespace hobos::mission
