#pragma once
// Stentz's D* (1994, the planner of the HOBOS paper): a search from the goal whose states are
// NEW, OPEN or CLOSED, with path cost estimates h and keys k. The OPEN list is sorted by k;
// PROCESS-STATE expands RAISE states (k < h, carrying cost increases) and LOWER states (k == h,
// carrying cost reductions); MODIFY-COST puts the ends of changed arcs back on OPEN. The path
// follows the backpointers from the start to the goal.

#include <cstdint>
#include <queue>
#include <vector>

#include "hobos/plan/grid_planner.h"

namespace hobos::plan {

class DStar final : public GridPlanner {
 public:
  explicit DStar(GridMap map) : GridPlanner(std::move(map)) {}

  bool plan(Cell start, Cell goal) override;
  void updateCell(const CellChange& change) override;
  bool replan() override;
  void moveStart(Cell start) override { start_ = start; }

  // States expanded by PROCESS-STATE since plan().
  [[nodiscard]] long expansions() const { return expansions_; }

 private:
  enum class Tag : std::uint8_t { kNew, kOpen, kClosed };
  struct Entry {
    double k;
    int index;
    friend bool operator>(const Entry& a, const Entry& b) { return a.k > b.k; }
  };

  void insert(int x, double h_new);
  // MIN-STATE after dropping stale entries; -1 when OPEN is empty.
  int minState();
  // GET-KMIN: -1 when OPEN is empty.
  double kMin();
  double processState();
  void modifyCost(int x);
  // Processes until the start's cost is final (or OPEN is empty).
  void run();
  void extractPath();

  bool planned_ = false;
  int start_index_ = -1;
  int goal_index_ = -1;
  long expansions_ = 0;
  std::vector<Tag> tag_;
  std::vector<double> h_;
  std::vector<double> k_;
  std::vector<int> b_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
};

}  // namespace hobos::plan
