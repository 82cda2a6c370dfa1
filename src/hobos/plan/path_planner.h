#pragma once
// What the agent asks of a position-space planner (paper 000 Algorithm 2: one start, many
// goals), so it can swap HOBOS's Lazy-PRM*, OMPL's LazyPRMstar and the grid planners (A*,
// D* Lite, D*). Validity comes from outside (the query layer's collision check or the
// exploration grid); other robots' positions are obstacles.

#include <functional>
#include <string>
#include <vector>

#include "hobos/core/types.h"

namespace hobos::plan {

using PositionValidityFn = std::function<bool(const Vec3d&)>;

// Time budget of one planToGoals() call (paper: 1 s for the first goal, while the roadmap is
// built, then 1 ms for each further one).
struct PlanBudget {
  double first_goal_s = 1.0;
  double per_goal_s = 1e-3;
};

struct GoalResult {
  bool reachable = false;
  bool budget_exhausted = false;       // gave up when the goal's budget ran out
  double length_m = 0.0;               // of `path` (infinity when unreachable)
  double simplified_length_m = 0.0;    // of `simplified_path` (infinity when unreachable)
  std::vector<Vec3d> path;             // start first, goal last
  std::vector<Vec3d> simplified_path;  // after shortcutting (== path if that is off)
  double solve_time_s = 0.0;
};

struct MultiGoalResult {
  bool start_valid = false;
  std::vector<GoalResult> goals;  // one per goal, in the order given
  double total_time_s = 0.0;
};

class PathPlanner {
 public:
  virtual ~PathPlanner() = default;

  [[nodiscard]] virtual std::string name() const = 0;
  // Plans from `start` to each goal (all positions in the world frame; in 2-D mode z is
  // replaced by the plane height). An invalid start makes every goal unreachable and an
  // invalid goal is unreachable, both without searching.
  virtual MultiGoalResult planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                                      const PlanBudget& budget = PlanBudget{}) = 0;
  // Replaces the validity function (throws std::invalid_argument when empty).
  virtual void setValidityChecker(PositionValidityFn validity) = 0;
  // Replaces the other robots' positions.
  virtual void setOtherRobots(std::vector<Vec3d> positions) = 0;
  // The space behind the validity function changed (unknown became free, obstacles moved):
  // what was found invalid before is checked again.
  virtual void markSpaceChanged() = 0;
  // Whether a position is free for this planner (bounds, validity, other robots).
  [[nodiscard]] virtual bool isFree(const Vec3d& p_world) const = 0;
};

[[nodiscard]] double polylineLength(const std::vector<Vec3d>& path);

}  // namespace hobos::plan
