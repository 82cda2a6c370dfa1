#include "hobos/deploy/region_growing.h"

#include <cassert>
#include <cstddef>
#include <vector>

namespace hobos::deploy {

Partition growRegions(const FloorPlan& plan, std::span<const int> agent_squares) {
  Partition partition;
  partition.regions = static_cast<int>(agent_squares.size());
  partition.label.assign(static_cast<std::size_t>(plan.size()), kUnclaimed);
  // Each agent's breadth-first candidates: neighbours of its squares, unclaimed when pushed.
  std::vector<std::vector<int>> candidates(agent_squares.size());
  std::vector<std::size_t> head(agent_squares.size(), 0);
  auto claim = [&](std::size_t agent, int square) {
    partition.label[static_cast<std::size_t>(square)] = static_cast<int>(agent);
    plan.forEachFreeNeighbour(square, [&](int n) {
      if (partition.label[static_cast<std::size_t>(n)] == kUnclaimed)
        candidates[agent].push_back(n);
    });
  };
  for (std::size_t k = 0; k < agent_squares.size(); ++k) {
    assert(plan.isFree(agent_squares[k]));
    assert(partition.label[static_cast<std::size_t>(agent_squares[k])] == kUnclaimed);
    claim(k, agent_squares[k]);
  }
  bool any_grew = true;
  while (any_grew) {
    any_grew = false;
    for (std::size_t k = 0; k < agent_squares.size(); ++k) {
      std::vector<int>& queue = candidates[k];
      while (head[k] < queue.size() &&
             partition.label[static_cast<std::size_t>(queue[head[k]])] != kUnclaimed)
        ++head[k];
      if (head[k] == queue.size()) continue;
      claim(k, queue[head[k]++]);
      any_grew = true;
    }
  }
  return partition;
}

}  // namespace hobos::deploy
