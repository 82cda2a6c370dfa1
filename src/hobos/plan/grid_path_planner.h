#pragma once
// The grid planners (A*, D* Lite, D*) behind the PathPlanner interface: the validity function
// is sampled at the centres of a 2-D grid of `resolution_m` cells at the plane height, and
// each goal is planned on that grid. A single goal asked again (the path being followed)
// is repaired incrementally by D* Lite and D* after markSpaceChanged() or a moved start,
// which is what they are for; A* plans from scratch every time.
//
// The grid searches do not poll the clock: a goal costs one search of the grid (about 1 ms
// on 150 x 110 cells), whatever the budget.

#include <memory>

#include "hobos/plan/free_space.h"
#include "hobos/plan/grid_planner.h"

namespace hobos::plan {

enum class GridAlgorithm : std::uint8_t { kAStar, kDStarLite, kDStar };

struct GridPathPlannerConfig {
  LazyPrmConfig space;  // bounds (x, y), plane height, robot radius; must be 2-D
  double resolution_m = 0.1;
  GridAlgorithm algorithm = GridAlgorithm::kAStar;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

class GridPathPlanner final : public PathPlanner {
 public:
  // Throws std::invalid_argument on an invalid config or an empty function.
  GridPathPlanner(const GridPathPlannerConfig& config, PositionValidityFn validity);
  ~GridPathPlanner() override;
  GridPathPlanner(const GridPathPlanner&) = delete;
  GridPathPlanner& operator=(const GridPathPlanner&) = delete;

  [[nodiscard]] std::string name() const override;
  MultiGoalResult planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                              const PlanBudget& budget = PlanBudget{}) override;
  void setValidityChecker(PositionValidityFn validity) override;
  void setOtherRobots(std::vector<Vec3d> positions) override;
  void markSpaceChanged() override;
  [[nodiscard]] bool isFree(const Vec3d& p_world) const override;

  // Searches that repaired a plan instead of planning from scratch (D* Lite, D*).
  [[nodiscard]] int repairs() const { return repairs_; }

 private:
  [[nodiscard]] std::unique_ptr<GridPlanner> makePlanner() const;
  void rasterize();

  GridPathPlannerConfig config_;
  FreeSpace free_;
  GridMap grid_;
  bool dirty_ = true;
  std::vector<CellChange> pending_;    // grid changes the kept planner has not seen
  std::unique_ptr<GridPlanner> kept_;  // the last single-goal planner, for repairs
  int repairs_ = 0;
};

[[nodiscard]] std::unique_ptr<GridPlanner> makeGridPlanner(GridAlgorithm algorithm, GridMap map);

}  // namespace hobos::plan
