#include "hobos/deploy/deployment.h"

#include <algorithm>
#include <random>

#include "hobos/core/error.h"
#include "hobos/deploy/agent_placement.h"
#include "hobos/deploy/connectivity.h"
#include "hobos/deploy/region_growing.h"

namespace hobos::deploy {

FloorPlan deploymentRegion(const FloorPlan& plan, int agents, DisconnectedFreeSpace disconnected) {
  if (plan.size() == 0) throw InputError("deployment: the floor plan is empty");
  if (plan.freeCount() == 0) throw InputError("deployment: the floor plan has no free square");
  if (agents < 1)
    throw InputError("deployment: needs at least one agent, got " + std::to_string(agents));
  if (agents > plan.freeCount())
    throw InputError("deployment: " + std::to_string(agents) + " agents but only " +
                     std::to_string(plan.freeCount()) + " free squares");
  const FreeSpaceParts parts = findFreeSpaceParts(plan);
  if (parts.size.size() == 1) return plan;
  const auto largest =
      static_cast<int>(std::max_element(parts.size.begin(), parts.size.end()) - parts.size.begin());
  const std::string what = "deployment: the free space is in " + std::to_string(parts.size.size()) +
                           " disconnected parts, the largest of " +
                           std::to_string(parts.size[static_cast<std::size_t>(largest)]) +
                           " squares";
  if (disconnected == DisconnectedFreeSpace::kReject)
    throw InputError(what + " (connect them, or deploy over the largest part)");
  if (parts.size[static_cast<std::size_t>(largest)] < agents)
    throw InputError(what + ", fewer than the " + std::to_string(agents) + " agents");
  return keepOnlyPart(plan, parts, largest);
}

namespace {

// Placement and growth on `rng` (seeded with config.seed), which the Potts model then goes on
// drawing from.
Deployment startWith(const FloorPlan& plan, int agents, const DeploymentConfig& config,
                     std::mt19937_64& rng) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("deployment config: " + error);
  Deployment d;
  d.region = deploymentRegion(plan, agents, config.disconnected);
  d.unreachable_free_squares = plan.freeCount() - d.region.freeCount();
  d.agent_squares = sampleAgentSquares(d.region, agents, rng);
  d.grown = growRegions(d.region, d.agent_squares);
  d.equalized = d.grown;
  return d;
}

}  // namespace

Deployment startDeployment(const FloorPlan& plan, int agents, const DeploymentConfig& config) {
  std::mt19937_64 rng(config.seed);
  return startWith(plan, agents, config, rng);
}

Deployment deployAgents(const FloorPlan& plan, int agents, const DeploymentConfig& config,
                        const PottsFlipObserver& observer) {
  std::mt19937_64 rng(config.seed);
  Deployment d = startWith(plan, agents, config, rng);
  d.potts = equalizeAreas(d.region, d.equalized, config.potts, rng, observer);
  return d;
}

}  // namespace hobos::deploy
