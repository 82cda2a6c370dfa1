#include "hobos/deploy/agent_placement.h"

#include <string>
#include <utility>

#include "hobos/core/error.h"

namespace hobos::deploy {

std::vector<int> sampleAgentSquares(const FloorPlan& plan, int agents, std::mt19937_64& rng) {
  if (agents < 1)
    throw InputError("deployment: needs at least one agent, got " + std::to_string(agents));
  if (agents > plan.freeCount())
    throw InputError("deployment: " + std::to_string(agents) + " agents but only " +
                     std::to_string(plan.freeCount()) + " free squares");
  std::vector<int> free_squares;
  free_squares.reserve(static_cast<std::size_t>(plan.freeCount()));
  for (int s = 0; s < plan.size(); ++s)
    if (plan.isFree(s)) free_squares.push_back(s);
  const auto n = free_squares.size();
  for (std::size_t k = 0; k < static_cast<std::size_t>(agents); ++k) {
    std::uniform_int_distribution<std::size_t> pick(k, n - 1);
    std::swap(free_squares[k], free_squares[pick(rng)]);
  }
  free_squares.resize(static_cast<std::size_t>(agents));
  return free_squares;
}

}  // namespace hobos::deploy
