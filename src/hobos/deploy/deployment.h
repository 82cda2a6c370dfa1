#pragma once
// The whole deployment of the HOBOS paper ("Optimal Deployment"): agents placed by uniform
// sampling of the free squares, regions grown from them until every square is claimed, then
// area equalization by the Potts model (potts_equalizer.h).

#include <cstdint>
#include <string>
#include <vector>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"
#include "hobos/deploy/potts_equalizer.h"

namespace hobos::deploy {

// What to do when the free space is in several disconnected parts (the paper's maps are one
// part; it says nothing of others): deploy over the largest part only (the others cannot be
// reached from it), or refuse the plan.
enum class DisconnectedFreeSpace : std::uint8_t { kLargestPart, kReject };

struct DeploymentConfig {
  std::uint64_t seed = 1;  // of the std::mt19937_64 for placement and the Gibbs sampler
  DisconnectedFreeSpace disconnected = DisconnectedFreeSpace::kLargestPart;
  PottsConfig potts;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const { return potts.isValid(error); }
};

struct Deployment {
  FloorPlan region;  // the squares deployed over: the plan's (largest) connected free part
  int unreachable_free_squares = 0;  // free squares of the plan outside `region`
  std::vector<int> agent_squares;    // agent k's starting square (region k)
  Partition grown;                   // after region growing
  Partition equalized;               // after the Potts model
  PottsStats potts;
};

// The connected free part to deploy over. Throws InputError for an empty plan, a plan with no
// free square, fewer than one agent, more agents than the part's squares, or (kReject) a free
// space in several parts.
[[nodiscard]] FloorPlan deploymentRegion(const FloorPlan& plan, int agents,
                                         DisconnectedFreeSpace disconnected);

// The deployment's start, before the Potts model: the agents placed and their regions grown
// (`equalized` is the grown start, `potts` empty), exactly as deployAgents makes them for the
// same seed. Every robot of a distributed deployment (distributed_potts.h) computes it alike
// from the shared plan and seed. Throws InputError as deployAgents does.
[[nodiscard]] Deployment startDeployment(const FloorPlan& plan, int agents,
                                         const DeploymentConfig& config = {});

// Deploys `agents` agents; deterministic for a seed. Throws InputError as deploymentRegion
// does and for an invalid config.
[[nodiscard]] Deployment deployAgents(const FloorPlan& plan, int agents,
                                      const DeploymentConfig& config = {},
                                      const PottsFlipObserver& observer = {});

}  // namespace hobos::deploy
