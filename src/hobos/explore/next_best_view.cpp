#include "hobos/explore/next_best_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_set>

#include "hobos/core/error.h"
#include "hobos/explore/cell_status.h"

namespace hobos::explore {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

bool NbvConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(beta_per_m >= 0.0) || !std::isfinite(beta_per_m)) return fail("beta must be >= 0");
  if (yaws < 1 || yaws > 360) return fail("yaws must be in [1, 360]");
  if (!std::isfinite(plane_height_m) || !std::isfinite(view_height_m))
    return fail("plane_height_m and view_height_m must be finite");
  if (!(candidate_spacing_m >= 0.0) || !std::isfinite(candidate_spacing_m))
    return fail("candidate_spacing_m must be >= 0");
  if (!(min_distance_m >= 0.0) || !std::isfinite(min_distance_m))
    return fail("min_distance_m must be >= 0");
  if (!(blacklist_radius_m >= 0.0) || !std::isfinite(blacklist_radius_m))
    return fail("blacklist_radius_m must be >= 0");
  if (!(budget.first_goal_s >= 0.0) || !(budget.per_goal_s >= 0.0))
    return fail("the planning budget must be >= 0");
  return true;
}

double yawTowardsUnexplored(const ExplorationGrid& grid, const Vec3i& cell) {
  const std::uint32_t status = grid.status(cell);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < kNumNeighbours; ++k) {
    if ((status & borderBit(k)) == 0) continue;
    sum += Eigen::Vector2d(kNeighbourOffsets[static_cast<std::size_t>(k)][0],
                           kNeighbourOffsets[static_cast<std::size_t>(k)][1]);
  }
  return sum.norm() > 1e-9 ? std::atan2(sum.y(), sum.x()) : 0.0;
}

std::vector<Vec3d> frontierCandidates(const ExplorationGrid& grid, const NbvConfig& config) {
  std::vector<Vec3d> out;
  std::unordered_set<std::int64_t> taken;
  const double spacing = config.candidate_spacing_m > 0.0 ? config.candidate_spacing_m : 0.0;
  // The baseline's frontier is 2-D, as explore_lite's costmap: the layer of the plane.
  const std::optional<Vec3i> plane = grid.cellOf(
      Vec3d(grid.origin_world().x(), grid.origin_world().y(), config.plane_height_m));
  const bool planar = config.strategy == ExploreStrategy::kNearestFrontier;
  for (const CellId id : grid.borderCells()) {
    const Vec3i cell = grid.cellAt(id);
    if (planar && (!plane || cell.z() != plane->z())) continue;
    const Vec3d c = grid.centerOf(cell);
    const Vec3d p(c.x(), c.y(), config.plane_height_m);
    if (spacing > 0.0) {
      const auto sx = static_cast<std::int64_t>(std::floor(p.x() / spacing));
      const auto sy = static_cast<std::int64_t>(std::floor(p.y() / spacing));
      if (!taken.insert((sx << 32) ^ (sy & 0xFFFFFFFF)).second) continue;
    }
    out.push_back(p);
  }
  return out;
}

NbvResult computeNextBestView(const ExplorationGrid& grid, RobotId robot,
                              const Vec3d& position_world, const SensorFrustum& frustum,
                              plan::PathPlanner& planner, const NbvConfig& config,
                              std::span<const Vec3d> blacklist_world) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("NBV config: " + error);
  const auto t0 = Clock::now();
  NbvResult result;
  result.frontier_cells = grid.numBorder();
  const Vec3d start(position_world.x(), position_world.y(), config.plane_height_m);
  std::vector<Vec3d> goals;
  const auto blacklisted = [&](const Vec3d& g) {
    return std::any_of(blacklist_world.begin(), blacklist_world.end(), [&](const Vec3d& b) {
      return (g - b).head<2>().norm() < config.blacklist_radius_m;
    });
  };
  for (const Vec3d& g : frontierCandidates(grid, config)) {
    if ((g - start).head<2>().norm() >= config.min_distance_m && !blacklisted(g))
      goals.push_back(g);
  }
  result.candidates = goals.size();
  if (goals.empty()) {
    result.why_not = grid.numBorder() == 0 ? "no frontier left" : "no frontier away from the robot";
    result.total_time_s = secondsSince(t0);
    return result;
  }
  const plan::MultiGoalResult plans = planner.planToGoals(start, goals, config.budget);
  result.plan_time_s = plans.total_time_s;
  if (!plans.start_valid) {
    result.why_not = "the robot's position is not free explored space";
    result.total_time_s = secondsSince(t0);
    return result;
  }
  const auto tu = Clock::now();
  std::size_t best_goal = goals.size();
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const plan::GoalResult& plan = plans.goals[i];
    if (!plan.reachable) continue;
    ++result.reachable;
    NbvView view;
    view.position_world = goals[i];
    view.cost_m = plan.length_m;
    if (config.strategy == ExploreStrategy::kNearestFrontier) {
      // The shortest path wins; face the unexplored side of the frontier cell.
      if (best_goal < goals.size() && view.cost_m >= result.view.cost_m) continue;
      const std::optional<Vec3i> cell = grid.cellOf(goals[i]);
      view.yaw_rad = cell ? yawTowardsUnexplored(grid, *cell) : 0.0;
      view.score = -view.cost_m;
      result.view = view;
      best_goal = i;
      continue;
    }
    const Vec3d eye(goals[i].x(), goals[i].y(), config.view_height_m);
    for (int k = 0; k < config.yaws; ++k) {
      view.yaw_rad = 2.0 * std::numbers::pi * k / config.yaws;
      view.utility_cells =
          countUnexploredVisible(grid, eye, view.yaw_rad, frustum, robot, config.utility_mode);
      ++result.views_evaluated;
      if (view.utility_cells < config.min_utility_cells) continue;
      // Eq. (5): J = U exp(-beta C).
      view.score = double(view.utility_cells) * std::exp(-config.beta_per_m * view.cost_m);
      if (best_goal < goals.size() && view.score <= result.view.score) continue;
      result.view = view;
      best_goal = i;
    }
  }
  result.utility_time_s = secondsSince(tu);
  if (best_goal < goals.size()) {
    result.found = true;
    result.path_world = plans.goals[best_goal].path;
  } else {
    result.why_not = result.reachable == 0 ? "no reachable frontier"
                                           : "no reachable view sees enough unexplored cells";
  }
  result.total_time_s = secondsSince(t0);
  return result;
}

}  // namespace hobos::explore
