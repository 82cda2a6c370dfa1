#pragma once
// Whether taking one square out of a 4-connected region leaves it in one piece, shared by the
// centralized and the distributed Potts samplers. First the 8 squares around it: if its
// 4-neighbours in the region are joined through that ring, the region stays whole; otherwise
// a breadth-first search inside the region (without the square) from one of them must reach
// the others. Also the pieces the region falls into when it does not stay whole.

#include <algorithm>
#include <array>
#include <vector>

#include "hobos/deploy/floor_plan.h"

namespace hobos::deploy {

class RegionCutCheck {
 public:
  // `in_region(square)`: whether a free square belongs to the region; `square` does.
  template <typename InRegion>
  [[nodiscard]] bool removalKeepsConnected(const FloorPlan& plan, int square,
                                           InRegion&& in_region) {
    static constexpr std::array<int, 8> kRingDx = {0, 1, 1, 1, 0, -1, -1, -1};
    static constexpr std::array<int, 8> kRingDy = {-1, -1, 0, 1, 1, 1, 0, -1};
    const int x = plan.xOf(square), y = plan.yOf(square);
    std::array<bool, 8> in{};
    int in_count = 0;
    for (std::size_t k = 0; k < 8; ++k) {
      const int qx = x + kRingDx[k], qy = y + kRingDy[k];
      in[k] = plan.isFree(qx, qy) && in_region(plan.index(qx, qy));
      in_count += in[k] ? 1 : 0;
    }
    if (in_count == 8) return true;
    // Runs of consecutive ring squares in the region that hold a 4-neighbour (even k).
    int runs_with_neighbour = 0;
    const auto start = std::size_t(std::find(in.begin(), in.end(), false) - in.begin());
    bool in_run = false, run_has_neighbour = false;
    for (std::size_t step = 1; step <= 8; ++step) {
      const std::size_t k = (start + step) % 8;
      if (in[k]) {
        in_run = true;
        run_has_neighbour = run_has_neighbour || k % 2 == 0;
      } else if (in_run) {
        runs_with_neighbour += run_has_neighbour ? 1 : 0;
        in_run = run_has_neighbour = false;
      }
    }
    if (runs_with_neighbour <= 1) return true;
    // The exact check inside the region.
    if (mark_.size() < std::size_t(plan.size())) mark_.assign(std::size_t(plan.size()), 0);
    std::vector<int> targets;
    plan.forEachFreeNeighbour(square, [&](int n) {
      if (in_region(n)) targets.push_back(n);
    });
    ++stamp_;
    mark_[std::size_t(square)] = stamp_;
    queue_.assign(1, targets.front());
    mark_[std::size_t(targets.front())] = stamp_;
    std::size_t reached = 1;
    for (std::size_t head = 0; head < queue_.size() && reached < targets.size(); ++head)
      plan.forEachFreeNeighbour(queue_[head], [&](int n) {
        if (mark_[std::size_t(n)] == stamp_ || !in_region(n)) return;
        mark_[std::size_t(n)] = stamp_;
        queue_.push_back(n);
        if (std::find(targets.begin(), targets.end(), n) != targets.end()) ++reached;
      });
    return reached == targets.size();
  }

  // The pieces a region falls into without `square`, as lists of squares, the largest first
  // (ties: the piece of the square's first 4-neighbour in the plan's order comes first).
  template <typename InRegion>
  [[nodiscard]] std::vector<std::vector<int>> piecesWithout(const FloorPlan& plan, int square,
                                                            InRegion&& in_region) {
    if (mark_.size() < std::size_t(plan.size())) mark_.assign(std::size_t(plan.size()), 0);
    ++stamp_;
    mark_[std::size_t(square)] = stamp_;
    std::vector<std::vector<int>> pieces;
    plan.forEachFreeNeighbour(square, [&](int start) {
      if (mark_[std::size_t(start)] == stamp_ || !in_region(start)) return;
      std::vector<int>& piece = pieces.emplace_back(1, start);
      mark_[std::size_t(start)] = stamp_;
      for (std::size_t head = 0; head < piece.size(); ++head)
        plan.forEachFreeNeighbour(piece[head], [&](int n) {
          if (mark_[std::size_t(n)] == stamp_ || !in_region(n)) return;
          mark_[std::size_t(n)] = stamp_;
          piece.push_back(n);
        });
    });
    std::stable_sort(pieces.begin(), pieces.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
    return pieces;
  }

 private:
  std::vector<unsigned> mark_;
  unsigned stamp_ = 0;
  std::vector<int> queue_;
};

}  // namespace hobos::deploy
