#pragma once
// Common interface of the grid planners (A*, D* Lite, D*), so that the agent can swap them.
// A planner owns its GridMap; changes go through updateCell() (which records them) and are
// repaired by replan().

#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "hobos/plan/grid_map.h"

namespace hobos::plan {

// A cell's new state (and cost, for free cells).
struct CellChange {
  Cell cell;
  CellState state = CellState::kFree;
  double cost = kFreeCost;
};

class GridPlanner {
 public:
  explicit GridPlanner(GridMap map) : map_(std::move(map)) {}
  virtual ~GridPlanner() = default;
  GridPlanner(const GridPlanner&) = delete;
  GridPlanner& operator=(const GridPlanner&) = delete;

  // Plans from start to goal from scratch. Returns whether a path exists; out-of-range cells,
  // a start or goal in an obstacle, or an unreachable goal give no path.
  virtual bool plan(Cell start, Cell goal) = 0;
  // Changes one cell of the map (invalid changes are ignored); takes effect at replan().
  virtual void updateCell(const CellChange& change) = 0;
  // Repairs the plan after updateCell() and moveStart(). False when there is no path (or no
  // plan() yet).
  virtual bool replan() = 0;
  // The robot is now at `start` (takes effect at replan()).
  virtual void moveStart(Cell start) = 0;

  // Applies the changes and repairs.
  bool update(std::span<const CellChange> changes) {
    for (const CellChange& change : changes) updateCell(change);
    return replan();
  }

  // Cost of the current path; infinite when there is none.
  [[nodiscard]] double cost() const { return cost_; }
  [[nodiscard]] bool hasPath() const { return cost_ < kInfiniteCost; }
  // Cells from start to goal, both included; empty when there is no path.
  [[nodiscard]] const std::vector<Cell>& path() const { return path_; }
  [[nodiscard]] const GridMap& map() const { return map_; }
  [[nodiscard]] Cell start() const { return start_; }
  [[nodiscard]] Cell goal() const { return goal_; }

 protected:
  void clearPath() {
    path_.clear();
    cost_ = kInfiniteCost;
  }

  GridMap map_;
  Cell start_;
  Cell goal_;
  std::vector<Cell> path_;
  double cost_ = kInfiniteCost;
};

}  // namespace hobos::plan
