#include "hobos/deploy/connectivity.h"

#include <cstddef>

namespace hobos::deploy {
namespace {

// Labels with `id` every square reachable from `seed` through squares with `same(square)`.
template <typename Same>
void flood(const FloorPlan& plan, int seed, int id, std::vector<int>& mark, Same&& same,
           std::vector<int>& queue) {
  queue.clear();
  queue.push_back(seed);
  mark[static_cast<std::size_t>(seed)] = id;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    plan.forEachFreeNeighbour(queue[head], [&](int n) {
      if (mark[static_cast<std::size_t>(n)] != kUnclaimed || !same(n)) return;
      mark[static_cast<std::size_t>(n)] = id;
      queue.push_back(n);
    });
  }
}

}  // namespace

FreeSpaceParts findFreeSpaceParts(const FloorPlan& plan) {
  FreeSpaceParts parts;
  parts.part_of.assign(static_cast<std::size_t>(plan.size()), kUnclaimed);
  std::vector<int> queue;
  for (int s = 0; s < plan.size(); ++s) {
    if (!plan.isFree(s) || parts.part_of[static_cast<std::size_t>(s)] != kUnclaimed) continue;
    const int id = static_cast<int>(parts.size.size());
    flood(
        plan, s, id, parts.part_of, [](int) { return true; }, queue);
    parts.size.push_back(static_cast<int>(queue.size()));
  }
  return parts;
}

FloorPlan keepOnlyPart(const FloorPlan& plan, const FreeSpaceParts& parts, int part) {
  FloorPlan kept(plan.width(), plan.height(), false);
  for (int s = 0; s < plan.size(); ++s)
    if (parts.part_of[static_cast<std::size_t>(s)] == part)
      kept.setFree(plan.xOf(s), plan.yOf(s), true);
  return kept;
}

std::vector<int> countRegionPieces(const FloorPlan& plan, const Partition& partition) {
  std::vector<int> pieces(static_cast<std::size_t>(partition.regions), 0);
  std::vector<int> mark(static_cast<std::size_t>(plan.size()), kUnclaimed);
  std::vector<int> queue;
  for (int s = 0; s < plan.size(); ++s) {
    const int l = partition.label[static_cast<std::size_t>(s)];
    if (!plan.isFree(s) || l < 0 || l >= partition.regions) continue;
    if (mark[static_cast<std::size_t>(s)] != kUnclaimed) continue;
    flood(
        plan, s, l, mark, [&](int n) { return partition.label[static_cast<std::size_t>(n)] == l; },
        queue);
    ++pieces[static_cast<std::size_t>(l)];
  }
  return pieces;
}

}  // namespace hobos::deploy
