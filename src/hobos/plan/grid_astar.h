#pragma once
// Plain A* on a GridMap (octile heuristic): the baseline the incremental planners are measured
// against. replan() plans from scratch.

#include "hobos/plan/grid_planner.h"

namespace hobos::plan {

class GridAStar final : public GridPlanner {
 public:
  explicit GridAStar(GridMap map) : GridPlanner(std::move(map)) {}

  bool plan(Cell start, Cell goal) override;
  void updateCell(const CellChange& change) override;
  bool replan() override;
  void moveStart(Cell start) override { start_ = start; }

  // Cells expanded by the last search.
  [[nodiscard]] int expansions() const { return expansions_; }

 private:
  bool planned_ = false;
  int expansions_ = 0;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<char> closed_;
};

}  // namespace hobos::plan
