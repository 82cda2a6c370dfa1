#pragma once
// D* Lite (Koenig & Likhachev 2002, the optimized version with the key modifier km): searches
// from the goal to the start, so that after cells change, or the robot moves, only the affected
// part of the search is repaired.

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

#include "hobos/plan/grid_planner.h"

namespace hobos::plan {

class DStarLite final : public GridPlanner {
 public:
  explicit DStarLite(GridMap map) : GridPlanner(std::move(map)) {}

  bool plan(Cell start, Cell goal) override;
  void updateCell(const CellChange& change) override;
  bool replan() override;
  void moveStart(Cell start) override { start_ = start; }

  // Vertices expanded since plan() (all searches and repairs).
  [[nodiscard]] long expansions() const { return expansions_; }

 private:
  struct Key {
    double k1;
    double k2;
    // First components equal up to rounding count as equal: along an optimal path g + h is
    // the same in exact arithmetic, and a rounding error that orders a raised state after
    // the start would stop a repair early with a stale path.
    friend bool operator<(const Key& a, const Key& b) {
      const double eps = 1e-9 * std::max(1.0, std::abs(b.k1));
      return a.k1 < b.k1 - eps || (a.k1 <= b.k1 + eps && a.k2 < b.k2);
    }
    friend bool operator==(const Key&, const Key&) = default;
  };
  struct Entry {
    Key key;
    int index;
    friend bool operator>(const Entry& a, const Entry& b) { return b.key < a.key; }
  };

  [[nodiscard]] double h(int a, int b) const;
  [[nodiscard]] Key calculateKey(int s) const;
  [[nodiscard]] double bestSuccessor(int s, int* best) const;
  void updateVertex(int u);
  // Drops stale heap entries; returns false when the queue is empty.
  bool cleanTop();
  void computeShortestPath();
  void extractPath();

  bool planned_ = false;
  int start_index_ = -1;
  int goal_index_ = -1;
  int last_index_ = -1;
  double km_ = 0.0;
  long expansions_ = 0;
  std::vector<double> g_;
  std::vector<double> rhs_;
  std::vector<char> in_queue_;
  std::vector<Key> queued_key_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue_;
  std::vector<int> pending_;  // cells whose incident arcs changed
  std::vector<unsigned> pending_stamp_;
  unsigned stamp_ = 1;
};

}  // namespace hobos::plan
