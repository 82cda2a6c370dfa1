#pragma once
// The map alignment experiments of paper 000 (Section V-B): the same mission (same seed, so
// the same motion, depth and odometry) is run without and with Algorithm 1, and the two are
// compared against the world's ground truth: the end-point drift of each robot's estimated
// trajectory against that of its trajectory corrected by the patch alignments, and the
// accuracy of the merged maps. Figs. 4 and 5: one robot drives a closed route twice. Fig. 8:
// two robots in their own frames, co-localized by a landmark on the way, sharing patches.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hobos/mission/sim_mission.h"

namespace hobos::mission {

struct AlignExperimentConfig {
  SimMissionConfig mission;  // route, laps (2), odometry, map; align_patches is set per run
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  // Where each seed's two missions are written (writeSimOutputs), if not empty:
  // <out>/seed-<n>/odometry and <out>/seed-<n>/aligned.
  std::filesystem::path out;
};

struct AlignRunSummary {
  std::uint64_t seed = 0;
  // Per robot: the estimated trajectory's errors, and those of the corrected one.
  std::vector<TrajectoryError> odometry, corrected;
  std::vector<double> colocalized_at_s;                   // with start_in_own_frames (-1: never)
  MapAccuracy map_odometry, map_aligned;                  // merged maps
  std::size_t patches_odometry = 0, patches_aligned = 0;  // left in the maps
  AlignmentSummary alignment;                             // over all robots
  double wall_odometry_s = 0.0, wall_aligned_s = 0.0;     // simulation loops
};

using AlignExperimentProgress =
    std::function<void(const AlignRunSummary& run, int done, int total)>;
// Within the mission running (0-based, of `missions`: two per seed, without and with
// alignment): its simulated time and the share of the route driven.
using AlignMissionProgress =
    std::function<void(int mission, int missions, double sim_time_s, double route_done)>;

// Throws InputError for an invalid mission (see runSimMission).
[[nodiscard]] std::vector<AlignRunSummary> runAlignExperiment(
    const sim::World& world, const AlignExperimentConfig& config,
    const AlignExperimentProgress& progress = {},
    const AlignMissionProgress& mission_progress = {});

// One row per seed and the medians, as a Markdown table.
[[nodiscard]] std::string alignTableMarkdown(const std::vector<AlignRunSummary>& runs);
// One line per seed, with a header.
[[nodiscard]] std::string alignRunsCsv(const std::vector<AlignRunSummary>& runs);

}  // namespace hobos::mission
