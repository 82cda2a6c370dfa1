#pragma once
// One-to-many Lazy-PRM* (paper 000 Section V-C, Algorithm 2): feasibility, length and path
// from one start to every candidate goal, over one persistent OMPL LazyPRMstar roadmap in
// the position space (x, y at a fixed height, or x, y, z as an option).
//
// Handling of OMPL's limits:
//  - One goal per query: planToGoals() loops over the goals; each goal gets a fresh
//    ProblemDefinition after LazyPRM::clearQuery(), which keeps the roadmap (vertices,
//    edges and their lazily found validity), so later goals reuse what the first grew.
//  - Edges found invalid are removed from the roadmap for good: the roadmap is only valid
//    for the validity function it was built with. Whenever that function changes (unknown
//    space became free, other robots moved), the roadmap is cleared and regrown: call
//    setValidityChecker(), setOtherRobots() or markSpaceChanged(); all three clear it.
//  - Determinism: OMPL's sampler seeds come from one process-wide RNG. Call
//    ompl::RNG::setSeed() once, before the first planner is created (tests do; the library
//    never touches the global seed).
//  - Never hangs: every solve runs under a time-based termination condition, and the
//    roadmap size is capped (see max_roadmap_vertices) since OMPL's inner search does not
//    poll the condition; an invalid start makes every goal unreachable and an invalid goal is
//    unreachable, both without calling the planner.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hobos/core/types.h"

namespace hobos::plan {

struct LazyPrmConfig {
  Vec3d bounds_min_m = Vec3d(-5.0, -5.0, 0.0);
  Vec3d bounds_max_m = Vec3d(5.0, 5.0, 2.0);
  bool use_3d = false;                   // plan x, y, z; otherwise x, y at `plane_height_m`
  double plane_height_m = 0.3;           // z of every state in 2-D mode
  double check_resolution_m = 0.02;      // spacing of validity checks along an edge
  double robot_obstacle_radius_m = 0.6;  // other robots block a disc (ball in 3-D) this big
  double goal_tolerance_m = 1e-6;        // a goal is reached at this distance
  bool simplify = true;                  // also report the path after OMPL's shortcutting
  // The roadmap stops growing at this many milestones. LazyPRM's search (A*, then lazy
  // edge checks, repeated) does not poll the termination condition, so its time grows with
  // the roadmap; the cap keeps a query near its budget, notably for unreachable goals.
  int max_roadmap_vertices = 1500;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// Time budget of one planToGoals() call (paper: 1 s for the first goal, 1 ms for each
// further one).
struct PlanBudget {
  double first_goal_s = 1.0;
  double per_goal_s = 1e-3;
};

struct GoalResult {
  bool reachable = false;
  double length_m = 0.0;               // of `path` (infinity when unreachable)
  double simplified_length_m = 0.0;    // of `simplified_path` (infinity when unreachable)
  std::vector<Vec3d> path;             // raw roadmap path, start first, goal last
  std::vector<Vec3d> simplified_path;  // after shortcutting (== path if simplify is off)
  double solve_time_s = 0.0;
};

struct MultiGoalResult {
  bool start_valid = false;
  std::vector<GoalResult> goals;  // one per goal, in the order given
  double total_time_s = 0.0;
};

using PositionValidityFn = std::function<bool(const Vec3d&)>;

class LazyPrmMulti {
 public:
  // `validity` answers whether a position is free (the query layer's collision check or an
  // exploration grid). Throws std::invalid_argument on an invalid config or empty function.
  LazyPrmMulti(const LazyPrmConfig& config, PositionValidityFn validity);
  ~LazyPrmMulti();
  LazyPrmMulti(LazyPrmMulti&&) noexcept;
  LazyPrmMulti& operator=(LazyPrmMulti&&) noexcept;
  LazyPrmMulti(const LazyPrmMulti&) = delete;
  LazyPrmMulti& operator=(const LazyPrmMulti&) = delete;

  // Plans from `start` to each goal in turn on the shared roadmap. The first goal that is
  // attempted by the planner gets budget.first_goal_s (while the roadmap grows), each
  // further one budget.per_goal_s.
  MultiGoalResult planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                              const PlanBudget& budget = PlanBudget{});

  // Replaces the validity function; clears the roadmap.
  void setValidityChecker(PositionValidityFn validity);
  // Replaces the other robots' positions (obstacles); clears the roadmap.
  void setOtherRobots(std::vector<Vec3d> positions);
  // The space behind the validity function changed (e.g. unknown became free): clears the
  // roadmap so edges once found invalid can be used again.
  void markSpaceChanged();

  // Whether a position is free: inside the bounds, valid for the function, and clear of
  // other robots. In 2-D mode z is replaced by the plane height.
  [[nodiscard]] bool isFree(const Vec3d& p) const;
  [[nodiscard]] std::size_t roadmapVertexCount() const;
  [[nodiscard]] const LazyPrmConfig& config() const { return config_; }

 private:
  struct Impl;
  LazyPrmConfig config_;
  std::unique_ptr<Impl> impl_;
};

[[nodiscard]] double polylineLength(const std::vector<Vec3d>& path);

}  // namespace hobos::plan
