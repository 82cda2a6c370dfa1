#include "hobos/plan/dstar_lite.h"

#include <algorithm>
#include <cmath>

namespace hobos::plan {

double DStarLite::h(int a, int b) const { return octileDistance(map_.cell(a), map_.cell(b)); }

DStarLite::Key DStarLite::calculateKey(int s) const {
  const double m = std::min(g_[static_cast<size_t>(s)], rhs_[static_cast<size_t>(s)]);
  return {m + h(start_index_, s) + km_, m};
}

double DStarLite::bestSuccessor(int s, int* best) const {
  const Cell cs = map_.cell(s);
  double value = kInfiniteCost;
  if (best != nullptr) *best = -1;
  for (int k = 0; k < 8; ++k) {
    const Cell cn{cs.x + kNeighbourDx[k], cs.y + kNeighbourDy[k]};
    const int n = map_.index(cn);
    if (n < 0) continue;
    const double v = map_.arcCost(cs, cn) + g_[static_cast<size_t>(n)];
    if (v < value) {
      value = v;
      if (best != nullptr) *best = n;
    }
  }
  return value;
}

void DStarLite::updateVertex(int u) {
  const size_t i = static_cast<size_t>(u);
  if (g_[i] != rhs_[i]) {
    const Key key = calculateKey(u);
    if (!in_queue_[i] || !(queued_key_[i] == key)) {
      in_queue_[i] = 1;
      queued_key_[i] = key;
      queue_.push({key, u});
    }
  } else {
    in_queue_[i] = 0;  // its heap entries become stale
  }
}

bool DStarLite::cleanTop() {
  while (!queue_.empty()) {
    const Entry& top = queue_.top();
    const size_t i = static_cast<size_t>(top.index);
    if (in_queue_[i] && queued_key_[i] == top.key) return true;
    queue_.pop();
  }
  return false;
}

bool DStarLite::plan(Cell start, Cell goal) {
  start_ = start;
  goal_ = goal;
  planned_ = false;
  clearPath();
  if (!map_.inBounds(start) || !map_.inBounds(goal)) return false;
  const size_t n = static_cast<size_t>(map_.size());
  g_.assign(n, kInfiniteCost);
  rhs_.assign(n, kInfiniteCost);
  in_queue_.assign(n, 0);
  queued_key_.assign(n, Key{kInfiniteCost, kInfiniteCost});
  pending_stamp_.assign(n, 0);
  stamp_ = 1;
  pending_.clear();
  queue_ = {};
  km_ = 0.0;
  expansions_ = 0;
  start_index_ = last_index_ = map_.index(start);
  goal_index_ = map_.index(goal);
  rhs_[static_cast<size_t>(goal_index_)] = 0.0;
  updateVertex(goal_index_);
  planned_ = true;
  computeShortestPath();
  extractPath();
  return hasPath();
}

void DStarLite::updateCell(const CellChange& change) {
  std::vector<Cell> changed;
  if (!map_.set(change.cell, change.state, change.cost, &changed) || !planned_) return;
  map_.forEachArcEndAround(changed, [&](int i) {
    if (pending_stamp_[static_cast<size_t>(i)] == stamp_) return;
    pending_stamp_[static_cast<size_t>(i)] = stamp_;
    pending_.push_back(i);
  });
}

bool DStarLite::replan() {
  clearPath();
  if (!planned_) return false;
  const int s = map_.index(start_);
  if (s < 0) {
    return false;  // the changes stay pending until the start is valid
  }
  start_index_ = s;
  km_ += h(last_index_, start_index_);
  last_index_ = start_index_;
  for (const int u : pending_) {
    if (u != goal_index_) rhs_[static_cast<size_t>(u)] = bestSuccessor(u, nullptr);
    updateVertex(u);
  }
  pending_.clear();
  if (++stamp_ == 0) {
    std::fill(pending_stamp_.begin(), pending_stamp_.end(), 0u);
    stamp_ = 1;
  }
  computeShortestPath();
  extractPath();
  return hasPath();
}

void DStarLite::computeShortestPath() {
  const size_t si = static_cast<size_t>(start_index_);
  while (cleanTop()) {
    const Key k_old = queue_.top().key;
    if (!(k_old < calculateKey(start_index_)) && !(rhs_[si] > g_[si])) break;
    const int u = queue_.top().index;
    const size_t ui = static_cast<size_t>(u);
    const Key k_new = calculateKey(u);
    ++expansions_;
    if (k_old < k_new) {
      queue_.pop();
      queued_key_[ui] = k_new;
      queue_.push({k_new, u});
      continue;
    }
    queue_.pop();
    in_queue_[ui] = 0;
    const Cell cu = map_.cell(u);
    if (g_[ui] > rhs_[ui]) {
      g_[ui] = rhs_[ui];
      for (int k = 0; k < 8; ++k) {
        const Cell cp{cu.x + kNeighbourDx[k], cu.y + kNeighbourDy[k]};
        const int p = map_.index(cp);
        if (p < 0 || p == goal_index_) continue;
        const double via = map_.arcCost(cp, cu) + g_[ui];
        if (via < rhs_[static_cast<size_t>(p)]) {
          rhs_[static_cast<size_t>(p)] = via;
          updateVertex(p);
        }
      }
    } else {
      const double g_old = g_[ui];
      g_[ui] = kInfiniteCost;
      for (int k = 0; k <= 8; ++k) {
        const Cell cp = k < 8 ? Cell{cu.x + kNeighbourDx[k], cu.y + kNeighbourDy[k]} : cu;
        const int p = map_.index(cp);
        if (p < 0) continue;
        const size_t pi = static_cast<size_t>(p);
        if (p != goal_index_ && (p == u || rhs_[pi] == map_.arcCost(cp, cu) + g_old)) {
          rhs_[pi] = bestSuccessor(p, nullptr);
        }
        updateVertex(p);
      }
    }
  }
}

void DStarLite::extractPath() {
  clearPath();
  const size_t si = static_cast<size_t>(start_index_);
  if (!(rhs_[si] < kInfiniteCost) || !map_.traversable(start_) || !map_.traversable(goal_)) {
    return;
  }
  int s = start_index_;
  path_.push_back(map_.cell(s));
  for (int steps = 0; s != goal_index_; ++steps) {
    int next = -1;
    if (steps >= map_.size() || !(bestSuccessor(s, &next) < kInfiniteCost)) {
      path_.clear();
      return;
    }
    s = next;
    path_.push_back(map_.cell(s));
  }
  cost_ = rhs_[si];
}

}  // namespace hobos::plan
