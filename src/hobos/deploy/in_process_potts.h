#pragma once
// The distributed Potts model (distributed_potts.h) with every node in one process: an
// exchanger carries the nodes' messages, as bytes (potts_messages.h), with delays, losses,
// duplicates and outages drawn from a seed, round by round. For tests and benchmarks; robots
// run it over HOBOSnet (mission/distributed_deployment.h).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hobos/deploy/deployment.h"
#include "hobos/deploy/distributed_potts.h"

namespace hobos::deploy {

// How messages travel between the nodes. A message sent in round r arrives in round
// r + delay, delay uniform in [min_delay_rounds, max_delay_rounds] (so messages overtake each
// other), before the nodes' steps of that round; delay 0 arrives within the round.
struct ExchangeChannel {
  int min_delay_rounds = 1;
  int max_delay_rounds = 1;
  double loss = 0.0;         // each copy is lost with this probability
  double duplication = 0.0;  // a message gets a second copy (its own delay) with this one
  // Every message sent in rounds [outage_first_round, + outage_rounds) is lost.
  int outage_first_round = 0;
  int outage_rounds = 0;
  std::uint64_t seed = 1;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct InProcessPottsRun {
  Deployment start;                // placement and growth (equalized = grown; potts unused)
  Partition partition;             // what the nodes agreed on (node 0's), or the fleet's at the end
  bool agreed = false;             // every node agreed, on the same partition
  int rounds = 0;                  // until every node agreed (or max_rounds)
  std::int64_t messages_sent = 0;  // copies handed to the channel, duplicates included
  std::int64_t bytes_sent = 0;
  std::int64_t messages_lost = 0;
  std::int64_t messages_rejected = 0;  // refused by a node (InputError): never expected
  std::vector<DistributedPottsStats> nodes;
};

// Called after every delivery of a message (`delivered`, to node `to`) and after every
// round's steps (`delivered` null, `to` kEveryNode).
using PottsFleetObserver = std::function<void(const std::vector<DistributedPottsNode>& nodes,
                                              const PottsMessage* delivered, int to)>;

// Deploys `agents` agents: the start of deployAgents for deployment.seed, then the nodes
// (seeded with deployment.seed) until they all agree or max_rounds. deployment.potts is not
// used (config.potts is). Throws InputError as startDeployment does and for invalid configs.
[[nodiscard]] InProcessPottsRun runInProcessPotts(const FloorPlan& plan, int agents,
                                                  const DeploymentConfig& deployment,
                                                  const DistributedPottsConfig& config,
                                                  const ExchangeChannel& channel,
                                                  int max_rounds = 100000,
                                                  const PottsFleetObserver& observer = {});

// The fleet's partition now: each square to the node holding its highest version (on a tie,
// which the protocol never makes, or no holder: kUnclaimed). `ties` counts the ties.
[[nodiscard]] Partition fleetPartition(const std::vector<DistributedPottsNode>& nodes,
                                       int* ties = nullptr);

}  // namespace hobos::deploy
