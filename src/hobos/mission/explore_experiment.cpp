#include "hobos/mission/explore_experiment.h"

#include <cstdio>
#include <map>

#include "hobos/mission/explore_outputs.h"

namespace hobos::mission {

namespace {

const char* strategyName(explore::ExploreStrategy s) {
  return s == explore::ExploreStrategy::kNextBestView ? "nbv" : "nearest";
}

}  // namespace

std::vector<ExploreRunSummary> runExploreExperiment(
    const sim::World& world, const ExploreExperimentConfig& config,
    const ExperimentProgress& progress, const ExperimentMissionProgress& mission_progress) {
  std::vector<ExploreRunSummary> out;
  const int total = int(config.strategies.size() * config.team_sizes.size()) * config.runs;
  for (const explore::ExploreStrategy strategy : config.strategies)
    for (const int robots : config.team_sizes)
      for (int k = 0; k < config.runs; ++k) {
        ExploreMissionConfig mission = config.mission;
        mission.robots = robots;
        mission.seed = config.first_seed + std::uint64_t(k);
        mission.random_starts = true;
        mission.agent.nbv.strategy = strategy;
        const int index = int(out.size());
        const ExploreMissionResult r =
            runExploreMission(world, mission, [&](double sim_time_s, double coverage) {
              if (mission_progress) mission_progress(index, total, sim_time_s, coverage);
            });
        ExploreRunSummary s;
        s.strategy = strategyName(strategy);
        s.robots = robots;
        s.seed = mission.seed;
        s.reached = r.stop_time_s >= 0.0;
        s.time_s = s.reached ? r.stop_time_s : r.sim_time_s;
        std::vector<double> nbv;
        for (const ExplorerRun& run : r.robots) {
          s.distance_m += run.distance_m / double(r.robots.size());
          s.collided = s.collided || run.collided;
          nbv.insert(nbv.end(), run.nbv_times_s.begin(), run.nbv_times_s.end());
        }
        std::tie(s.nbv_median_s, s.nbv_max_s) = medianAndMax(nbv);
        if (!r.coverage.empty()) {
          s.grid_coverage = r.coverage.back().grid;
          s.truth_coverage = r.coverage.back().truth;
        }
        s.end_reason = r.end_reason;
        out.push_back(s);
        if (progress) progress(s, int(out.size()), total);
      }
  return out;
}

std::vector<ExploreTableRow> summarizeExperiment(const std::vector<ExploreRunSummary>& runs) {
  std::map<std::pair<std::string, int>, std::vector<const ExploreRunSummary*>> groups;
  for (const ExploreRunSummary& r : runs) groups[{r.strategy, r.robots}].push_back(&r);
  std::vector<ExploreTableRow> rows;
  for (const auto& [key, group] : groups) {
    ExploreTableRow row;
    row.strategy = key.first;
    row.robots = key.second;
    row.runs = int(group.size());
    std::vector<double> nbv_medians;
    for (const ExploreRunSummary* r : group) {
      row.reached += r->reached;
      nbv_medians.push_back(r->nbv_median_s);
      row.nbv_max_s = std::max(row.nbv_max_s, r->nbv_max_s);
    }
    for (const ExploreRunSummary* r : group) {
      if (!r->reached) continue;
      row.mean_time_s += r->time_s / double(row.reached);
      row.mean_distance_m += r->distance_m / double(row.reached);
      row.mean_truth_coverage += r->truth_coverage / double(row.reached);
    }
    row.nbv_median_s = medianAndMax(nbv_medians).first;
    rows.push_back(row);
  }
  for (ExploreTableRow& row : rows)
    for (const ExploreTableRow& base : rows)
      if (base.strategy == row.strategy && base.robots == 1) {
        row.time_gain = row.mean_time_s > 0.0 ? base.mean_time_s / row.mean_time_s : 0.0;
        row.distance_gain =
            row.mean_distance_m > 0.0 ? base.mean_distance_m / row.mean_distance_m : 0.0;
      }
  return rows;
}

std::string experimentTableMarkdown(const std::vector<ExploreTableRow>& rows) {
  std::string out =
      "| strategy | robots | reached | time to stop (s) | gain | distance per robot (m) | gain | "
      "truth coverage | NBV median (s) | NBV max (s) "
      "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  char line[256];
  for (const ExploreTableRow& r : rows) {
    std::snprintf(line, sizeof(line),
                  "| %s | %d | %d/%d | %.1f | %.2f | %.1f | %.2f | %.3f | %.3f | %.3f |\n",
                  r.strategy.c_str(), r.robots, r.reached, r.runs, r.mean_time_s, r.time_gain,
                  r.mean_distance_m, r.distance_gain, r.mean_truth_coverage, r.nbv_median_s,
                  r.nbv_max_s);
    out += line;
  }
  return out;
}

}  // namespace hobos::mission
