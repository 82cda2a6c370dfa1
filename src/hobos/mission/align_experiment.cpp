#include "hobos/mission/align_experiment.h"

#include <algorithm>
#include <cstdio>

#include "hobos/mission/sim_outputs.h"

namespace hobos::mission {
namespace {

std::size_t patchesIn(const SimMissionResult& result) {
  std::size_t n = 0;
  for (const RobotRun& run : result.robots) n += run.map->privateMap().size();
  return n;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::vector<AlignRunSummary> runAlignExperiment(const sim::World& world,
                                                const AlignExperimentConfig& config,
                                                const AlignExperimentProgress& progress) {
  std::vector<AlignRunSummary> runs;
  for (const std::uint64_t seed : config.seeds) {
    AlignRunSummary row;
    row.seed = seed;
    SimMissionConfig mission = config.mission;
    mission.seed = seed;
    for (const bool align : {false, true}) {
      mission.align_patches = align;
      const SimMissionResult result = runSimMission(world, mission);
      const RobotRun& run = result.robots.front();
      if (align) {
        row.corrected = run.corrected;
        row.map_aligned = result.merged_accuracy;
        row.patches_aligned = patchesIn(result);
        row.alignment = summarizeAlignments(run.alignments);
        row.wall_aligned_s = result.wall_time_s;
      } else {
        row.length_m = run.trajectory.length_m;
        row.odometry = run.trajectory;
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

std::string alignTableMarkdown(const std::vector<AlignRunSummary>& runs) {
  std::string out =
      "| seed | length (m) | end drift odometry (m) | end drift corrected (m) | map mean error "
      "odometry (m) | map mean error aligned (m) | patches aligned / corrected / fused / no "
      "reference / ICP failed / rejected | time per patch median / max (s) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  char line[512];
  std::vector<double> drift_before, drift_after, error_before, error_after, times;
  for (const AlignRunSummary& r : runs) {
    const AlignmentSummary& a = r.alignment;
    std::snprintf(line, sizeof(line),
                  "| %llu | %.1f | %.3f | %.3f | %.4f | %.4f | %zu / %zu / %zu / %zu / %zu / %zu | "
                  "%.3f / %.3f |\n",
                  static_cast<unsigned long long>(r.seed), r.length_m, r.odometry.final_error_m,
                  r.corrected.final_error_m, r.map_odometry.mean_error_m,
                  r.map_aligned.mean_error_m, a.patches, a.corrected, a.fused, a.no_reference,
                  a.icp_failed, a.rejected, a.median_time_s, a.max_time_s);
    out += line;
    drift_before.push_back(r.odometry.final_error_m);
    drift_after.push_back(r.corrected.final_error_m);
    error_before.push_back(r.map_odometry.mean_error_m);
    error_after.push_back(r.map_aligned.mean_error_m);
    times.push_back(a.median_time_s);
  }
  std::snprintf(line, sizeof(line), "| median | | %.3f | %.3f | %.4f | %.4f | | %.3f |\n",
                median(drift_before), median(drift_after), median(error_before),
                median(error_after), median(times));
  out += line;
  return out;
}

std::string alignRunsCsv(const std::vector<AlignRunSummary>& runs) {
  std::string out =
      "seed,length_m,drift_odometry_m,drift_corrected_m,rmse_odometry_m,rmse_corrected_m,"
      "map_error_odometry_m,map_error_aligned_m,completeness_odometry,completeness_aligned,"
      "patches_odometry,patches_aligned,aligned,corrected,fused,no_reference,icp_failed,rejected,"
      "time_median_s,time_max_s,wall_odometry_s,wall_aligned_s\n";
  char line[512];
  for (const AlignRunSummary& r : runs) {
    const AlignmentSummary& a = r.alignment;
    std::snprintf(
        line, sizeof(line),
        "%llu,%.2f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.4f,%.4f,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%zu,"
        "%.4f,%.4f,%.1f,%.1f\n",
        static_cast<unsigned long long>(r.seed), r.length_m, r.odometry.final_error_m,
        r.corrected.final_error_m, r.odometry.rmse_m, r.corrected.rmse_m,
        r.map_odometry.mean_error_m, r.map_aligned.mean_error_m, r.map_odometry.completeness,
        r.map_aligned.completeness, r.patches_odometry, r.patches_aligned, a.patches, a.corrected,
        a.fused, a.no_reference, a.icp_failed, a.rejected, a.median_time_s, a.max_time_s,
        r.wall_odometry_s, r.wall_aligned_s);
    out += line;
  }
  return out;
}

}  // namespace hobos::mission
