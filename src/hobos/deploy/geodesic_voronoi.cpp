#include "hobos/deploy/geodesic_voronoi.h"

#include <cstddef>
#include <cstdint>
#include <limits>

#include "hobos/core/error.h"

namespace hobos::deploy {

bool VoronoiConfig::isValid(std::string* error) const {
  if (max_iterations >= 0) return true;
  if (error != nullptr) *error = "max_iterations must be >= 0";
  return false;
}

Partition assignNearestGenerator(const FloorPlan& plan, const std::vector<int>& generators) {
  Partition partition;
  partition.regions = static_cast<int>(generators.size());
  partition.label.assign(static_cast<std::size_t>(plan.size()), kUnclaimed);
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(plan.freeCount()));
  for (std::size_t k = 0; k < generators.size(); ++k) {
    partition.label[static_cast<std::size_t>(generators[k])] = static_cast<int>(k);
    queue.push_back(generators[k]);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int l = partition.label[static_cast<std::size_t>(queue[head])];
    plan.forEachFreeNeighbour(queue[head], [&](int n) {
      if (partition.label[static_cast<std::size_t>(n)] != kUnclaimed) return;
      partition.label[static_cast<std::size_t>(n)] = l;
      queue.push_back(n);
    });
  }
  return partition;
}

int geodesicCentroid(const FloorPlan& plan, const Partition& partition, int region) {
  std::vector<int> squares;
  for (int s = 0; s < plan.size(); ++s)
    if (partition.label[static_cast<std::size_t>(s)] == region) squares.push_back(s);
  if (squares.empty()) return -1;
  std::vector<int> distance(static_cast<std::size_t>(plan.size()), -1);
  std::vector<int> queue;
  queue.reserve(squares.size());
  int best = -1;
  auto best_cost = std::numeric_limits<std::int64_t>::max();
  for (const int source : squares) {
    // Breadth-first search inside the region; stop early once the cost exceeds the best.
    queue.assign(1, source);
    distance[static_cast<std::size_t>(source)] = 0;
    std::int64_t cost = 0;
    for (std::size_t head = 0; head < queue.size() && cost < best_cost; ++head) {
      const int d = distance[static_cast<std::size_t>(queue[head])];
      cost += static_cast<std::int64_t>(d) * d;
      plan.forEachFreeNeighbour(queue[head], [&](int n) {
        if (distance[static_cast<std::size_t>(n)] >= 0 ||
            partition.label[static_cast<std::size_t>(n)] != region)
          return;
        distance[static_cast<std::size_t>(n)] = d + 1;
        queue.push_back(n);
      });
    }
    for (const int s : queue) distance[static_cast<std::size_t>(s)] = -1;
    if (cost < best_cost && queue.size() == squares.size()) {
      best_cost = cost;
      best = source;
    }
  }
  return best;
}

VoronoiResult geodesicVoronoi(const FloorPlan& plan, std::vector<int> generators,
                              const VoronoiConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("Voronoi config: " + error);
  if (generators.empty()) throw InputError("Voronoi: needs at least one generator");
  std::vector<std::uint8_t> used(static_cast<std::size_t>(plan.size()), 0);
  for (const int g : generators) {
    if (g < 0 || g >= plan.size() || !plan.isFree(g))
      throw InputError("Voronoi: generator square " + std::to_string(g) + " is not free");
    if (used[static_cast<std::size_t>(g)]++ != 0)
      throw InputError("Voronoi: generator square " + std::to_string(g) + " is given twice");
  }
  VoronoiResult result;
  result.partition = assignNearestGenerator(plan, generators);
  while (result.iterations < config.max_iterations) {
    bool moved = false;
    for (std::size_t k = 0; k < generators.size(); ++k) {
      // Each region holds its generator, so its centroid exists.
      const int centroid = geodesicCentroid(plan, result.partition, static_cast<int>(k));
      moved = moved || centroid != generators[k];
      generators[k] = centroid;
    }
    ++result.iterations;
    if (!moved) {
      result.converged = true;
      break;
    }
    result.partition = assignNearestGenerator(plan, generators);
  }
  result.generators = std::move(generators);
  return result;
}

}  // namespace hobos::deploy
