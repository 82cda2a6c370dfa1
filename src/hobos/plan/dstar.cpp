#include "hobos/plan/dstar.h"

#include <algorithm>

namespace hobos::plan {

void DStar::insert(int x, double h_new) {
  const size_t i = static_cast<size_t>(x);
  switch (tag_[i]) {
    case Tag::kNew:
      k_[i] = h_new;
      break;
    case Tag::kOpen:
      k_[i] = std::min(k_[i], h_new);
      break;
    case Tag::kClosed:
      k_[i] = std::min(h_[i], h_new);
      break;
  }
  h_[i] = h_new;
  tag_[i] = Tag::kOpen;
  open_.push({k_[i], x});
}

int DStar::minState() {
  while (!open_.empty()) {
    const Entry& top = open_.top();
    const size_t i = static_cast<size_t>(top.index);
    if (tag_[i] == Tag::kOpen && k_[i] == top.k) return top.index;
    open_.pop();
  }
  return -1;
}

double DStar::kMin() {
  const int x = minState();
  return x < 0 ? -1.0 : k_[static_cast<size_t>(x)];
}

double DStar::processState() {
  const int x = minState();
  if (x < 0) return -1.0;
  const size_t xi = static_cast<size_t>(x);
  const double k_old = k_[xi];
  open_.pop();  // DELETE(X)
  tag_[xi] = Tag::kClosed;
  ++expansions_;
  const Cell cx = map_.cell(x);
  auto neighbour = [&](int k, Cell* cy) {
    *cy = Cell{cx.x + kNeighbourDx[k], cx.y + kNeighbourDy[k]};
    return map_.index(*cy);
  };
  Cell cy;
  if (k_old < h_[xi]) {  // RAISE: try to lower h(X) through neighbours already optimal
    for (int k = 0; k < 8; ++k) {
      const int y = neighbour(k, &cy);
      if (y < 0) continue;
      const size_t yi = static_cast<size_t>(y);
      const double via = h_[yi] + map_.arcCost(cy, cx);
      if (tag_[yi] != Tag::kNew && h_[yi] <= k_old && h_[xi] > via) {
        b_[xi] = y;
        h_[xi] = via;
      }
    }
  }
  if (k_old == h_[xi]) {  // LOWER
    for (int k = 0; k < 8; ++k) {
      const int y = neighbour(k, &cy);
      if (y < 0) continue;
      const size_t yi = static_cast<size_t>(y);
      const double via = h_[xi] + map_.arcCost(cx, cy);
      if (tag_[yi] == Tag::kNew || (b_[yi] == x && h_[yi] != via) ||
          (b_[yi] != x && h_[yi] > via)) {
        b_[yi] = x;
        insert(y, via);
      }
    }
  } else {  // RAISE still: propagate the increase
    for (int k = 0; k < 8; ++k) {
      const int y = neighbour(k, &cy);
      if (y < 0) continue;
      const size_t yi = static_cast<size_t>(y);
      const double via = h_[xi] + map_.arcCost(cx, cy);
      if (tag_[yi] == Tag::kNew || (b_[yi] == x && h_[yi] != via)) {
        b_[yi] = x;
        insert(y, via);
      } else if (b_[yi] != x && h_[yi] > via) {
        insert(x, h_[xi]);
      } else if (b_[yi] != x && h_[xi] > h_[yi] + map_.arcCost(cy, cx) &&
                 tag_[yi] == Tag::kClosed && h_[yi] > k_old) {
        insert(y, h_[yi]);
      }
    }
  }
  return kMin();
}

void DStar::modifyCost(int x) {
  if (tag_[static_cast<size_t>(x)] == Tag::kClosed) insert(x, h_[static_cast<size_t>(x)]);
}

bool DStar::plan(Cell start, Cell goal) {
  start_ = start;
  goal_ = goal;
  planned_ = false;
  clearPath();
  if (!map_.inBounds(start) || !map_.inBounds(goal)) return false;
  const size_t n = static_cast<size_t>(map_.size());
  tag_.assign(n, Tag::kNew);
  h_.assign(n, kInfiniteCost);
  k_.assign(n, kInfiniteCost);
  b_.assign(n, -1);
  open_ = {};
  expansions_ = 0;
  start_index_ = map_.index(start);
  goal_index_ = map_.index(goal);
  planned_ = true;
  if (map_.traversable(goal_)) insert(goal_index_, 0.0);
  run();
  extractPath();
  return hasPath();
}

void DStar::updateCell(const CellChange& change) {
  std::vector<Cell> changed;
  if (!map_.set(change.cell, change.state, change.cost, &changed) || !planned_) return;
  // MODIFY-COST for every arc that can change: the costs are read from the map, so putting
  // its closed ends back on OPEN suffices.
  map_.forEachArcEndAround(changed, [&](int i) { modifyCost(i); });
  // A goal that was an obstacle at plan() time was never seeded.
  const size_t gi = static_cast<size_t>(goal_index_);
  if (tag_[gi] == Tag::kNew && map_.traversable(goal_)) insert(goal_index_, 0.0);
}

bool DStar::replan() {
  clearPath();
  if (!planned_) return false;
  const int s = map_.index(start_);
  if (s < 0) return false;
  start_index_ = s;
  run();
  extractPath();
  return hasPath();
}

void DStar::run() {
  const size_t si = static_cast<size_t>(start_index_);
  for (double k_min = kMin(); k_min >= 0.0;) {
    if (tag_[si] != Tag::kNew && tag_[si] != Tag::kOpen && k_min >= h_[si]) break;
    k_min = processState();
  }
}

void DStar::extractPath() {
  clearPath();
  const size_t si = static_cast<size_t>(start_index_);
  if (tag_[si] == Tag::kNew || !(h_[si] < kInfiniteCost)) return;
  int x = start_index_;
  path_.push_back(map_.cell(x));
  for (int steps = 0; x != goal_index_; ++steps) {
    const int next = b_[static_cast<size_t>(x)];
    if (steps >= map_.size() || next < 0 ||
        !(map_.arcCost(map_.cell(x), map_.cell(next)) < kInfiniteCost)) {
      path_.clear();
      return;
    }
    x = next;
    path_.push_back(map_.cell(x));
  }
  cost_ = h_[si];
}

}  // namespace hobos::plan
