#pragma once
// The exploration experiment of paper 000, Section V-C (Table I): for each strategy and
// team size, several missions from random starts, stopped at the stop coverage; the mean
// time to it and distance per robot, and their gains with respect to one robot.

#include <functional>
#include <string>
#include <vector>

#include "hobos/mission/explore_mission.h"

namespace hobos::mission {

struct ExploreExperimentConfig {
  std::vector<int> team_sizes = {1, 2, 3};
  int runs = 5;  // paper: five experiments per team size
  std::vector<explore::ExploreStrategy> strategies = {explore::ExploreStrategy::kNextBestView,
                                                      explore::ExploreStrategy::kNearestFrontier};
  std::uint64_t first_seed = 1;  // run k uses seed first_seed + k (starts and noise)
  ExploreMissionConfig mission;  // robots, strategy and seed are set per run
};

struct ExploreRunSummary {
  std::string strategy;
  int robots = 0;
  std::uint64_t seed = 0;
  bool reached = false;     // the stop coverage, within the time limit
  double time_s = 0.0;      // to the stop coverage (the time limit if not reached)
  double distance_m = 0.0;  // mean over the robots
  double grid_coverage = 0.0, truth_coverage = 0.0;  // at the end
  double nbv_median_s = 0.0, nbv_max_s = 0.0;
  bool collided = false;
  std::string end_reason;
};

struct ExploreTableRow {
  std::string strategy;
  int robots = 0;
  int reached = 0, runs = 0;
  double mean_time_s = 0.0, time_gain = 0.0;
  double mean_distance_m = 0.0, distance_gain = 0.0;
  double mean_truth_coverage = 0.0;
  double nbv_median_s = 0.0, nbv_max_s = 0.0;
};

using ExperimentProgress =
    std::function<void(const ExploreRunSummary& finished, int done, int total)>;
// Within the mission running (0-based, of `missions`): its simulated time and coverage.
using ExperimentMissionProgress =
    std::function<void(int mission, int missions, double sim_time_s, double coverage)>;

// Runs every mission (strategies x team sizes x runs) in turn.
[[nodiscard]] std::vector<ExploreRunSummary> runExploreExperiment(
    const sim::World& world, const ExploreExperimentConfig& config,
    const ExperimentProgress& progress = {},
    const ExperimentMissionProgress& mission_progress = {});

// One row per strategy and team size; gains are against the same strategy's one-robot row
// (time: t1 / tn; distance per robot: d1 / dn). Means are over the runs that reached the
// stop coverage (`reached` says how many); the runs that did not are in the run list.
[[nodiscard]] std::vector<ExploreTableRow> summarizeExperiment(
    const std::vector<ExploreRunSummary>& runs);

// The table as Markdown, like the paper's Table I.
[[nodiscard]] std::string experimentTableMarkdown(const std::vector<ExploreTableRow>& rows);

}  // namespace hobos::mission
