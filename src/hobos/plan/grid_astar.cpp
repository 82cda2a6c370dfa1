#include "hobos/plan/grid_astar.h"

#include <algorithm>
#include <functional>
#include <queue>

namespace hobos::plan {

bool GridAStar::plan(Cell start, Cell goal) {
  start_ = start;
  goal_ = goal;
  planned_ = true;
  return replan();
}

void GridAStar::updateCell(const CellChange& change) {
  map_.set(change.cell, change.state, change.cost);
}

bool GridAStar::replan() {
  clearPath();
  expansions_ = 0;
  if (!planned_ || !map_.traversable(start_) || !map_.traversable(goal_)) return false;
  const size_t n = static_cast<size_t>(map_.size());
  g_.assign(n, kInfiniteCost);
  parent_.assign(n, -1);
  closed_.assign(n, 0);
  using Entry = std::pair<double, int>;  // (f, index)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int s = map_.index(start_);
  const int t = map_.index(goal_);
  g_[static_cast<size_t>(s)] = 0.0;
  open.push({octileDistance(start_, goal_), s});
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed_[static_cast<size_t>(u)]) continue;
    closed_[static_cast<size_t>(u)] = 1;
    ++expansions_;
    if (u == t) break;
    const Cell cu = map_.cell(u);
    const double gu = g_[static_cast<size_t>(u)];
    for (int k = 0; k < 8; ++k) {
      const Cell cv{cu.x + kNeighbourDx[k], cu.y + kNeighbourDy[k]};
      const int v = map_.index(cv);
      if (v < 0 || closed_[static_cast<size_t>(v)]) continue;
      const double gv = gu + map_.arcCost(cu, cv);
      if (gv < g_[static_cast<size_t>(v)]) {
        g_[static_cast<size_t>(v)] = gv;
        parent_[static_cast<size_t>(v)] = u;
        open.push({gv + octileDistance(cv, goal_), v});
      }
    }
  }
  if (!closed_[static_cast<size_t>(t)]) return false;
  for (int v = t; v >= 0; v = parent_[static_cast<size_t>(v)]) path_.push_back(map_.cell(v));
  std::reverse(path_.begin(), path_.end());
  cost_ = g_[static_cast<size_t>(t)];
  return true;
}

}  // namespace hobos::plan
