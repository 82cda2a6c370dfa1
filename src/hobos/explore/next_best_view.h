#pragma once
// The next-best view of paper 000, Algorithm 2: from the frontier (the grid's border cells),
// plan from the robot to every candidate with one one-to-many query, evaluate the utility U
// of 8 yaws at each reachable candidate, and choose the view that maximizes Eq. (5),
// J = U exp(-beta C), with C the path length. The nearest-frontier baseline (as explore_lite
// does) takes the reachable candidate with the shortest path instead, ignoring U and the
// intentions, on a 2-D frontier (the border cells of the plane's layer, like explore_lite's
// costmap).
//
// The planner's validity function is the caller's (the agent's: explored, not occupied, at
// the robot's height), as are the other robots in it.

#include <span>
#include <string>
#include <vector>

#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/sensor_frustum.h"
#include "hobos/explore/view_utility.h"
#include "hobos/plan/path_planner.h"

namespace hobos::explore {

enum class ExploreStrategy : std::uint8_t { kNextBestView, kNearestFrontier };

struct NbvConfig {
  ExploreStrategy strategy = ExploreStrategy::kNextBestView;
  double beta_per_m = 0.25;  // Eq. (5)'s weighting of the path length
  int yaws = 8;              // candidate orientations per frontier position (paper: 8)
  ViewMode utility_mode = ViewMode::kFrustum;
  // Ground robots plan in 2-D at this height ("2D at the current altitude").
  double plane_height_m = 0.3;
  double view_height_m = 0.45;  // the sensor's height: views are evaluated from it
  // Frontier cells are thinned to one candidate per square of this side (the first border
  // cell in it, in id order), which bounds the planning and utility work; 0 keeps them all.
  double candidate_spacing_m = 0.4;
  // Candidates closer than this to the robot are skipped: a view reached without moving
  // changes nothing in the frustum model.
  double min_distance_m = 0.3;
  std::size_t min_utility_cells = 4;  // views that would see fewer new cells are not taken
  double blacklist_radius_m = 0.5;
  plan::PlanBudget budget;  // paper: 1 s for the first goal, 1 ms for the others
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct NbvView {
  Vec3d position_world = Vec3d::Zero();  // at the plane height (where the robot goes)
  double yaw_rad = 0.0;
  std::size_t utility_cells = 0;  // U
  double cost_m = 0.0;            // C
  double score = 0.0;             // J
};

struct NbvResult {
  bool found = false;
  std::string why_not;             // when not found: what was missing
  NbvView view;                    // the chosen view
  std::vector<Vec3d> path_world;   // from the robot to the view (the planner's path)
  std::size_t frontier_cells = 0;  // border cells of the grid
  std::size_t candidates = 0;      // after thinning, sent to the planner
  std::size_t reachable = 0;
  std::size_t views_evaluated = 0;
  double plan_time_s = 0.0;
  double utility_time_s = 0.0;
  double total_time_s = 0.0;
};

// Algorithm 2 for robot `robot` at `position_world`; the planner is asked once for all the
// candidates. Candidates within config.blacklist_radius_m of a `blacklist_world` position
// (views that were reached without progress, as explore_lite blacklists its goals) are
// skipped. Throws InputError for an invalid config.
[[nodiscard]] NbvResult computeNextBestView(const ExplorationGrid& grid, RobotId robot,
                                            const Vec3d& position_world,
                                            const SensorFrustum& frustum,
                                            plan::PathPlanner& planner, const NbvConfig& config,
                                            std::span<const Vec3d> blacklist_world = {});

// The frontier candidates of the grid at the plane height, thinned as the config says (for
// the baseline, from the plane's layer only).
[[nodiscard]] std::vector<Vec3d> frontierCandidates(const ExplorationGrid& grid,
                                                    const NbvConfig& config);

// The yaw that faces the unexplored neighbours of a border cell (the mean of their
// horizontal directions); 0 when they are straight above or below.
[[nodiscard]] double yawTowardsUnexplored(const ExplorationGrid& grid, const Vec3i& cell);

}  // namespace hobos::explore
