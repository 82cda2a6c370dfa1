#pragma once
// The scaling experiment of the HOBOS paper ("Optimal Deployment": "adding robots will at best
// linearly decrease the search time"): the scavenger hunt with 1, 2, 4 and 8 robots on one
// world, the time until every object is found, the reports' position errors, the localization
// and the distance per robot; the speed-up of each team size against one robot.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hobos/mission/scavenge_mission.h"

namespace hobos::mission {

struct ScavengeExperimentConfig {
  std::vector<int> team_sizes = {1, 2, 4, 8};
  std::vector<std::uint64_t> seeds = {1};
  ScavengeMissionConfig mission;  // robots and seed are set per run
  // Each mission's outputs go to out/robots<N>-seed<S> (none when empty).
  std::filesystem::path out;
};

struct ScavengeRunSummary {
  int robots = 0;
  std::uint64_t seed = 0;
  int found = 0, objects = 0;
  double all_found_s = -1.0;  // -1: not every object was found in time
  double sim_time_s = 0.0;
  double mean_error_m = 0.0, max_error_m = 0.0;  // over the objects found
  double distance_per_robot_m = 0.0;
  double first_run_s = 0.0;          // the longest robot's first run (vision)
  double localization_rmse_m = 0.0;  // mean over the robots
  double odometry_rmse_m = 0.0;
  double hmm_right = -1.0, naive_right = -1.0;  // share of all images; -1 without vision
  double deployment_imbalance = 0.0;
  double wall_time_s = 0.0;
  std::string end_reason;
};

using ScavengeExperimentProgress =
    std::function<void(const ScavengeRunSummary& finished, int done, int total)>;
// Within the mission running (0-based, of `missions`): what it reports (ScavengeProgressInfo).
using ScavengeMissionInExperimentProgress =
    std::function<void(int mission, int missions, const ScavengeProgressInfo& info)>;

// Runs every mission (team sizes x seeds) in turn. Throws InputError as the mission does.
[[nodiscard]] std::vector<ScavengeRunSummary> runScavengeExperiment(
    const sim::World& world, const ScavengeExperimentConfig& config,
    const ScavengeExperimentProgress& progress = {},
    const ScavengeMissionInExperimentProgress& mission_progress = {});

// The runs as CSV, one line each.
[[nodiscard]] std::string scavengeRunsCsv(const std::vector<ScavengeRunSummary>& runs);

// One row per team size: medians over the seeds, and the speed-up of the median time to find
// every object against the smallest team's (the ideal: the ratio of the team sizes).
[[nodiscard]] std::string scavengeTableMarkdown(const std::vector<ScavengeRunSummary>& runs);

}  // namespace hobos::mission
