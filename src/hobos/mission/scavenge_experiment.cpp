#include "hobos/mission/scavenge_experiment.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "hobos/core/median.h"
#include "hobos/mission/scavenge_outputs.h"

namespace hobos::mission {
namespace {

ScavengeRunSummary summarize(const ScavengeMissionResult& r, int robots, std::uint64_t seed) {
  ScavengeRunSummary s;
  s.robots = robots;
  s.seed = seed;
  s.objects = int(r.objects.size());
  for (const ObjectReport& o : r.objects)
    if (o.found) {
      ++s.found;
      s.mean_error_m += o.error_m;
      s.max_error_m = std::max(s.max_error_m, o.error_m);
    }
  if (s.found > 0) s.mean_error_m /= s.found;
  s.all_found_s = r.all_found_s;
  s.sim_time_s = r.sim_time_s;
  std::size_t images = 0, hmm = 0, naive = 0;
  for (const ScavengerRun& run : r.robots) {
    s.distance_per_robot_m += run.distance_m / double(robots);
    s.localization_rmse_m += run.localization.rmse_m / double(robots);
    s.odometry_rmse_m += run.odometry_localization.rmse_m / double(robots);
    s.first_run_s = std::max(s.first_run_s, run.first_run_s);
    const LocalizationCounts seen = countLocalization(run.localization_log);
    images += seen.images;
    hmm += seen.hmm_right;
    naive += seen.naive_right;
  }
  if (images > 0) {
    s.hmm_right = double(hmm) / double(images);
    s.naive_right = double(naive) / double(images);
  }
  s.deployment_imbalance = r.deployment.imbalance;
  s.wall_time_s = r.wall_time_s;
  s.end_reason = r.end_reason;
  return s;
}

}  // namespace

std::vector<ScavengeRunSummary> runScavengeExperiment(
    const sim::World& world, const ScavengeExperimentConfig& config,
    const ScavengeExperimentProgress& progress,
    const ScavengeMissionInExperimentProgress& mission_progress) {
  std::vector<ScavengeRunSummary> runs;
  const int total = int(config.team_sizes.size() * config.seeds.size());
  for (const int robots : config.team_sizes)
    for (const std::uint64_t seed : config.seeds) {
      ScavengeMissionConfig mission = config.mission;
      mission.robots = robots;
      mission.seed = seed;
      const int index = int(runs.size());
      const ScavengeMissionResult result =
          runScavengeMission(world, mission, [&](const ScavengeProgressInfo& info) {
            if (mission_progress) mission_progress(index, total, info);
          });
      if (!config.out.empty())
        writeScavengeOutputs(
            config.out / ("robots" + std::to_string(robots) + "-seed" + std::to_string(seed)),
            result, mission);
      runs.push_back(summarize(result, robots, seed));
      if (progress) progress(runs.back(), int(runs.size()), total);
    }
  return runs;
}

std::string scavengeRunsCsv(const std::vector<ScavengeRunSummary>& runs) {
  std::string csv =
      "robots,seed,found,objects,all_found_s,sim_time_s,mean_error_m,max_error_m,"
      "distance_per_robot_m,first_run_s,localization_rmse_m,odometry_rmse_m,hmm_right,"
      "naive_right,deployment_imbalance,wall_time_s,end_reason\n";
  for (const ScavengeRunSummary& r : runs) {
    char line[512];
    std::snprintf(line, sizeof(line),
                  "%d,%llu,%d,%d,%.2f,%.2f,%.3f,%.3f,%.2f,%.2f,%.3f,%.3f,%.4f,%.4f,%.3f,%.1f,"
                  "\"%s\"\n",
                  r.robots, static_cast<unsigned long long>(r.seed), r.found, r.objects,
                  r.all_found_s, r.sim_time_s, r.mean_error_m, r.max_error_m,
                  r.distance_per_robot_m, r.first_run_s, r.localization_rmse_m, r.odometry_rmse_m,
                  r.hmm_right, r.naive_right, r.deployment_imbalance, r.wall_time_s,
                  r.end_reason.c_str());
    csv += line;
  }
  return csv;
}

std::string scavengeTableMarkdown(const std::vector<ScavengeRunSummary>& runs) {
  std::map<int, std::vector<const ScavengeRunSummary*>> by_size;
  for (const ScavengeRunSummary& r : runs) by_size[r.robots].push_back(&r);
  std::string table =
      "| robots | runs | all found | time to find all (median, s) | speed-up | ideal | "
      "objects found | position error (mean, m) | localization RMS (m) | odometry RMS (m) | "
      "HMM right | distance per robot (m) | deployment imbalance |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  double base_time = 0.0;
  int base_size = 0;
  for (const auto& [size, rows] : by_size) {
    std::vector<double> times, found, error, loc, odo, hmm, distance, imbalance;
    int all = 0;
    for (const ScavengeRunSummary* r : rows) {
      all += r->all_found_s >= 0.0;
      // A run that did not find everything counts at its end time: a lower bound.
      times.push_back(r->all_found_s >= 0.0 ? r->all_found_s : r->sim_time_s);
      found.push_back(double(r->found) / std::max(1, r->objects));
      error.push_back(r->mean_error_m);
      loc.push_back(r->localization_rmse_m);
      odo.push_back(r->odometry_rmse_m);
      if (r->hmm_right >= 0.0) hmm.push_back(r->hmm_right);
      distance.push_back(r->distance_per_robot_m);
      imbalance.push_back(r->deployment_imbalance);
    }
    const double t = median(times);
    if (base_size == 0) {
      base_size = size;
      base_time = t;
    }
    char line[512];
    std::snprintf(
        line, sizeof(line),
        "| %d | %zu | %d | %.1f%s | %.2f | %.2f | %.0f%% | %.2f | %.2f | %.2f | %s | "
        "%.1f | %.2f |\n",
        size, rows.size(), all, t, all < int(rows.size()) ? " (>=)" : "",
        t > 0.0 ? base_time / t : 0.0, double(size) / double(base_size), 100.0 * median(found),
        median(error), median(loc), median(odo),
        hmm.empty() ? "-" : (std::to_string(int(100.0 * median(hmm) + 0.5)) + "%").c_str(),
        median(distance), median(imbalance));
    table += line;
  }
  return table;
}

}  // namespace hobos::mission
