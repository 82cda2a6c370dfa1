#include "hobos/plan/grid_path_planner.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hobos/plan/dstar.h"
#include "hobos/plan/dstar_lite.h"
#include "hobos/plan/grid_astar.h"

namespace hobos::plan {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kMaxCells = 1e8;

}  // namespace

bool GridPathPlannerConfig::isValid(std::string* error) const {
  if (!space.isValid(error)) return false;
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (space.use_3d) return fail("grid planners are 2-D (use_3d must be false)");
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return fail("resolution_m must be positive");
  }
  const Vec3d extent = space.bounds_max_m - space.bounds_min_m;
  if (std::ceil(extent.x() / resolution_m) * std::ceil(extent.y() / resolution_m) > kMaxCells) {
    return fail("the grid would have more than 1e8 cells");
  }
  return true;
}

std::unique_ptr<GridPlanner> makeGridPlanner(GridAlgorithm algorithm, GridMap map) {
  switch (algorithm) {
    case GridAlgorithm::kDStarLite:
      return std::make_unique<DStarLite>(std::move(map));
    case GridAlgorithm::kDStar:
      return std::make_unique<DStar>(std::move(map));
    case GridAlgorithm::kAStar:
      break;
  }
  return std::make_unique<GridAStar>(std::move(map));
}

GridPathPlanner::GridPathPlanner(const GridPathPlannerConfig& config, PositionValidityFn validity)
    : config_(config), free_(config.space, std::move(validity)) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument("GridPathPlannerConfig: " + error);
  const Vec3d extent = config.space.bounds_max_m - config.space.bounds_min_m;
  grid_ =
      GridMap(static_cast<int>(std::ceil(extent.x() / config.resolution_m)),
              static_cast<int>(std::ceil(extent.y() / config.resolution_m)), CellState::kOccupied);
  grid_.setGeometry(config.resolution_m, config.space.bounds_min_m.x(),
                    config.space.bounds_min_m.y());
}

GridPathPlanner::~GridPathPlanner() = default;

std::string GridPathPlanner::name() const {
  switch (config_.algorithm) {
    case GridAlgorithm::kDStarLite:
      return "grid-dstar-lite";
    case GridAlgorithm::kDStar:
      return "grid-dstar";
    case GridAlgorithm::kAStar:
      break;
  }
  return "grid-astar";
}

void GridPathPlanner::rasterize() {
  const double r = config_.resolution_m;
  for (int y = 0; y < grid_.height(); ++y) {
    for (int x = 0; x < grid_.width(); ++x) {
      const Vec3d centre(config_.space.bounds_min_m.x() + (x + 0.5) * r,
                         config_.space.bounds_min_m.y() + (y + 0.5) * r, 0.0);
      const CellState state = free_.isFree(centre) ? CellState::kFree : CellState::kOccupied;
      if (grid_.state({x, y}) == state) continue;
      grid_.set({x, y}, state);
      if (kept_) pending_.push_back({{x, y}, state, kFreeCost});
    }
  }
  dirty_ = false;
}

std::unique_ptr<GridPlanner> GridPathPlanner::makePlanner() const {
  return makeGridPlanner(config_.algorithm, grid_);
}

MultiGoalResult GridPathPlanner::planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                                             const PlanBudget& /*budget*/) {
  const auto t0 = Clock::now();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MultiGoalResult result;
  result.goals.resize(goals.size());
  for (GoalResult& g : result.goals) g.length_m = g.simplified_length_m = kInf;
  result.start_valid = free_.isFree(start);
  if (!result.start_valid) return result;
  if (dirty_) rasterize();
  if (goals.size() != 1) kept_.reset();  // only a single followed goal is repaired
  const std::optional<Cell> start_cell = grid_.cellAt(start.x(), start.y());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const auto tg = i == 0 ? t0 : Clock::now();  // the first goal includes sampling the grid
    GoalResult& out = result.goals[i];
    const std::optional<Cell> goal_cell =
        free_.isFree(goals[i]) ? grid_.cellAt(goals[i].x(), goals[i].y()) : std::nullopt;
    if (!start_cell || !goal_cell) continue;
    std::unique_ptr<GridPlanner> planner;
    bool found = false;
    if (kept_ && goals.size() == 1 && kept_->goal() == *goal_cell) {
      planner = std::move(kept_);  // repair the plan being followed
      for (const CellChange& change : pending_) planner->updateCell(change);
      planner->moveStart(*start_cell);
      found = planner->replan();
      ++repairs_;
    } else {
      planner = makePlanner();
      found = planner->plan(*start_cell, *goal_cell);
    }
    pending_.clear();
    if (found) {
      out.reachable = true;
      const double r = config_.resolution_m;
      out.path.push_back(free_.project(start));
      for (std::size_t k = 1; k + 1 < planner->path().size(); ++k) {
        const Cell c = planner->path()[k];
        out.path.push_back(
            free_.project(Vec3d(config_.space.bounds_min_m.x() + (c.x + 0.5) * r,
                                config_.space.bounds_min_m.y() + (c.y + 0.5) * r, 0.0)));
      }
      out.path.push_back(free_.project(goals[i]));
      out.length_m = polylineLength(out.path);
      out.simplified_path = out.path;
      out.simplified_length_m = out.length_m;
    }
    if (goals.size() == 1 && config_.algorithm != GridAlgorithm::kAStar) kept_ = std::move(planner);
    out.solve_time_s = secondsSince(tg);
  }
  result.total_time_s = secondsSince(t0);
  return result;
}

void GridPathPlanner::setValidityChecker(PositionValidityFn validity) {
  free_.setValidity(std::move(validity));
  dirty_ = true;
}

void GridPathPlanner::setOtherRobots(std::vector<Vec3d> positions) {
  free_.setOtherRobots(std::move(positions));
  dirty_ = true;
}

void GridPathPlanner::markSpaceChanged() { dirty_ = true; }

bool GridPathPlanner::isFree(const Vec3d& p_world) const { return free_.isFree(p_world); }

}  // namespace hobos::plan
