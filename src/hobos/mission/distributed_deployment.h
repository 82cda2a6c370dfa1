#pragma once
// The distributed deployment (deploy/distributed_potts.h) between simulated robots over
// HOBOSnet (sim_fleet_network.h), the robots standing at their starts, on the simulation
// clock. Every robot computes the same start from the shared floor plan and seed, then runs
// its node: offers and replies are HOBOSnet payloads for one robot (two-hop multicopy,
// resent until received); region states are fleet items of item id agent::kDeploymentItem,
// one version per state (offered to every peer in reach, passed on within the hop limit).
// It ends when every robot holds the same final partition, or at max_time_s.

#include <cstdint>
#include <string>
#include <vector>

#include "hobos/core/types.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/distributed_potts.h"
#include "hobos/mission/sim_fleet_network.h"
#include "hobos/net/net_stats.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::mission {

struct DistributedDeploymentConfig {
  double step_s = 0.05;         // the simulation clock's step (radio updates, deliveries)
  double round_period_s = 0.1;  // each robot's node makes one round (a sweep) this often
  double max_time_s = 900.0;    // of simulated time
  deploy::DistributedPottsConfig potts;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct DistributedDeploymentResult {
  deploy::Deployment start;             // placement and growth, as every robot computed it
  deploy::Partition partition;          // what the robots agreed on (robot 0's)
  std::vector<deploy::Partition> held;  // per robot: the final partition it holds (or none)
  bool agreed = false;                  // every robot holds the same final partition
  double sim_time_s = 0.0;              // until then (or max_time_s)
  int rounds = 0;                       // node rounds of robot 0
  std::uint64_t frames_sent = 0, bytes_sent = 0;  // by the robots' radios, all frames
  std::uint64_t offers_and_replies = 0, states_published = 0;
  std::uint64_t potts_bytes = 0;        // encoded messages handed to HOBOSnet
  std::uint64_t messages_rejected = 0;  // delivered but refused (InputError): never expected
  std::vector<deploy::DistributedPottsStats> robots;
  std::vector<net::NetStats> network;  // per robot's HOBOSnet node
};

// Deploys `robots` robots on `plan` (deployment.seed: the start and the Gibbs draws;
// deployment.potts is not used, config.potts is). network.robots and network.seed are set
// here (to robots and deployment.seed). T_world_base: the robots' poses (their antennas for
// RadioMode::kRange, which needs `caster`; kIdeal ignores both). Throws InputError for
// invalid configs, a kRange radio without a caster or poses, and as
// deploy::startDeployment does.
[[nodiscard]] DistributedDeploymentResult runDistributedDeployment(
    const deploy::FloorPlan& plan, int robots, const deploy::DeploymentConfig& deployment,
    const DistributedDeploymentConfig& config, const SimFleetNetworkConfig& network,
    const std::vector<Transform>& T_world_base = {}, const sim::RayCaster* caster = nullptr);

}  // namespace hobos::mission
