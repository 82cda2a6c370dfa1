#pragma once
// Agents' starting squares, "by sampling uniformly among the space" (HOBOS paper, "Optimal
// Deployment"): distinct free squares, each set of them equally likely.

#include <random>
#include <vector>

#include "hobos/deploy/floor_plan.h"

namespace hobos::deploy {

// `agents` distinct free squares drawn uniformly without replacement (a partial Fisher-Yates
// shuffle of the free squares in index order), so a seed gives the same squares. Throws
// InputError for fewer than one agent or more agents than free squares.
[[nodiscard]] std::vector<int> sampleAgentSquares(const FloorPlan& plan, int agents,
                                                  std::mt19937_64& rng);

}  // namespace hobos::deploy
