#include "hobos/deploy/in_process_potts.h"

#include <cmath>
#include <cstddef>
#include <queue>
#include <random>

#include "hobos/core/error.h"

namespace hobos::deploy {
namespace {

struct InFlight {
  int arrival_round = 0;
  std::uint64_t order = 0;  // FIFO among messages of the same round
  int to = 0;
  std::vector<std::uint8_t> bytes;
  friend bool operator>(const InFlight& a, const InFlight& b) {
    return a.arrival_round != b.arrival_round ? a.arrival_round > b.arrival_round
                                              : a.order > b.order;
  }
};

}  // namespace

bool ExchangeChannel::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (min_delay_rounds < 0 || max_delay_rounds < min_delay_rounds)
    return fail("delays: 0 <= min_delay_rounds <= max_delay_rounds");
  if (!(loss >= 0.0 && loss < 1.0)) return fail("loss must be in [0, 1)");
  if (!(duplication >= 0.0 && duplication <= 1.0)) return fail("duplication must be in [0, 1]");
  if (outage_first_round < 0 || outage_rounds < 0) return fail("outage rounds must be >= 0");
  return true;
}

Partition fleetPartition(const std::vector<DistributedPottsNode>& nodes, int* ties) {
  Partition p;
  if (ties != nullptr) *ties = 0;
  if (nodes.empty()) return p;
  const int squares = nodes.front().plan().size();
  p.regions = static_cast<int>(nodes.size());
  p.label.assign(static_cast<std::size_t>(squares), kUnclaimed);
  std::vector<std::int64_t> best(static_cast<std::size_t>(squares), -1);
  for (const DistributedPottsNode& node : nodes)
    for (int q = 0; q < squares; ++q) {
      if (node.hold(q) == SquareHold::kNotHeld) continue;
      const auto v = static_cast<std::int64_t>(node.version(q));
      auto& b = best[static_cast<std::size_t>(q)];
      int& l = p.label[static_cast<std::size_t>(q)];
      if (v > b) {
        b = v;
        l = node.self();
      } else if (v == b) {
        l = kUnclaimed;
        if (ties != nullptr) ++*ties;
      }
    }
  return p;
}

InProcessPottsRun runInProcessPotts(const FloorPlan& plan, int agents,
                                    const DeploymentConfig& deployment,
                                    const DistributedPottsConfig& config,
                                    const ExchangeChannel& channel, int max_rounds,
                                    const PottsFleetObserver& observer) {
  std::string error;
  if (!channel.isValid(&error)) throw InputError("exchange channel: " + error);
  InProcessPottsRun run;
  run.start = startDeployment(plan, agents, deployment);
  std::vector<DistributedPottsNode> nodes;
  for (int k = 0; k < agents; ++k)
    nodes.emplace_back(run.start.region, run.start.grown, k, config, deployment.seed);
  const int plan_squares = run.start.region.size();

  std::mt19937_64 rng(channel.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<int> delay(channel.min_delay_rounds, channel.max_delay_rounds);
  std::priority_queue<InFlight, std::vector<InFlight>, std::greater<>> in_flight;
  std::uint64_t order = 0;
  int round = 0;
  auto send = [&](int from, const OutgoingPottsMessage& m) {
    const std::vector<std::uint8_t> bytes = encodePottsMessage(m.message);
    const bool outage = round >= channel.outage_first_round &&
                        round < channel.outage_first_round + channel.outage_rounds;
    const int copies = uniform(rng) < channel.duplication ? 2 : 1;
    for (int k = 0; k < agents; ++k) {
      if (k == from || (m.to != kEveryNode && m.to != k)) continue;
      for (int c = 0; c < copies; ++c) {
        ++run.messages_sent;
        run.bytes_sent += static_cast<std::int64_t>(bytes.size());
        if (outage || uniform(rng) < channel.loss) {
          ++run.messages_lost;
          continue;
        }
        in_flight.push({round + delay(rng), order++, k, bytes});
      }
    }
  };
  auto allAgreed = [&] {
    for (const DistributedPottsNode& n : nodes)
      if (!n.agreed() || n.agreedPartition().label != nodes.front().agreedPartition().label)
        return false;
    return true;
  };
  while (round < max_rounds && !allAgreed()) {
    ++round;
    while (!in_flight.empty() && in_flight.top().arrival_round <= round) {
      InFlight m = in_flight.top();
      in_flight.pop();
      DistributedPottsNode& node = nodes[static_cast<std::size_t>(m.to)];
      std::vector<OutgoingPottsMessage> replies;
      try {
        const PottsMessage message = decodePottsMessage(m.bytes, plan_squares);
        replies = node.receive(message);
        if (observer) observer(nodes, &message, m.to);
      } catch (const InputError&) {
        ++run.messages_rejected;
      }
      for (const OutgoingPottsMessage& r : replies) send(m.to, r);
    }
    for (int k = 0; k < agents; ++k)
      for (const OutgoingPottsMessage& m : nodes[static_cast<std::size_t>(k)].step()) send(k, m);
    if (observer) observer(nodes, nullptr, kEveryNode);
  }
  run.rounds = round;
  run.agreed = allAgreed();
  run.partition = run.agreed ? nodes.front().agreedPartition() : fleetPartition(nodes);
  for (const DistributedPottsNode& n : nodes) run.nodes.push_back(n.stats());
  return run;
}

}  // namespace hobos::deploy
