#include "hobos/mission/distributed_deployment.h"

#include <cmath>
#include <type_traits>
#include <variant>

#include "hobos/agent/fleet_link.h"
#include "hobos/core/error.h"
#include "hobos/deploy/in_process_potts.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::mission {

bool DistributedDeploymentConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(step_s > 0.0) || !(round_period_s >= step_s))
    return fail("times: 0 < step_s <= round_period_s");
  if (!(max_time_s > 0.0)) return fail("max_time_s must be > 0");
  return potts.isValid(error);
}

DistributedDeploymentResult runDistributedDeployment(const deploy::FloorPlan& plan, int robots,
                                                     const deploy::DeploymentConfig& deployment,
                                                     const DistributedDeploymentConfig& config,
                                                     const SimFleetNetworkConfig& network,
                                                     const std::vector<Transform>& T_world_base,
                                                     const sim::RayCaster* caster) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("distributed deployment: " + error);
  if (network.radio == RadioMode::kInProcess)
    throw InputError("distributed deployment: the radio must be ideal or range");
  if (network.radio == RadioMode::kRange &&
      (caster == nullptr || T_world_base.size() != static_cast<std::size_t>(robots)))
    throw InputError("distributed deployment: a range radio needs the world and every pose");
  DistributedDeploymentResult result;
  // Every robot computes this alike from the shared plan and seed.
  result.start = deploy::startDeployment(plan, robots, deployment);
  const deploy::FloorPlan& region = result.start.region;
  std::vector<deploy::DistributedPottsNode> nodes;
  for (int k = 0; k < robots; ++k)
    nodes.emplace_back(region, result.start.grown, k, config.potts, deployment.seed);

  SimFleetNetworkConfig network_config = network;
  network_config.robots = robots;
  network_config.seed = deployment.seed;
  sim::SimClock clock(sim::SimClockConfig{std::int64_t(std::llround(config.step_s * 1e9))});
  SimFleetNetwork fleet(network_config, clock.step_ns());
  net::RadioTransport& transport = fleet.transport();
  const sim::Rate round_rate = clock.rate(1.0 / config.round_period_s);

  std::vector<std::uint32_t> state_versions(nodes.size(), 0);  // of each robot's item
  // A node's messages onto its robot's HOBOSnet node.
  auto dispatch = [&](std::size_t i, const std::vector<deploy::OutgoingPottsMessage>& out,
                      double now_s) {
    for (const deploy::OutgoingPottsMessage& m : out) {
      std::vector<std::uint8_t> bytes = deploy::encodePottsMessage(m.message);
      if (m.to == deploy::kEveryNode) {
        // A state, new or sent again: a new version of the robot's item each time. (Sending a
        // state again under its old version would be no news to HOBOSnet; in long runs some
        // versions never reached every peer, and the last one must.)
        const std::size_t size = bytes.size();
        if (transport.node(i).publishFleetItem(agent::kDeploymentItem, ++state_versions[i],
                                               std::move(bytes))) {
          ++result.states_published;
          result.potts_bytes += size;
        }
      } else {
        ++result.offers_and_replies;
        result.potts_bytes += bytes.size();
        transport.handle(i, transport.node(i).sendPayload(RobotId(m.to), std::move(bytes), now_s),
                         now_s);
      }
    }
  };
  auto allAgreed = [&] {
    for (const deploy::DistributedPottsNode& n : nodes)
      if (!n.agreed() || n.agreedPartition().label != nodes.front().agreedPartition().label)
        return false;
    return true;
  };

  transport.tick(clock.now_s());
  while (true) {
    const double now = clock.now_s();
    if (caster != nullptr) fleet.updateLinks(clock.tick(), T_world_base, *caster);
    transport.advanceTo(now);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      for (const net::NetAction& action : transport.takeDelivered(i)) {
        const std::vector<std::uint8_t>* bytes = nullptr;
        RobotId origin = 0;
        bool state = false;
        if (const auto* p = std::get_if<net::DeliverPayload>(&action)) {
          bytes = &p->payload;
          origin = p->source;
        } else if (const auto* f = std::get_if<net::DeliverFleetItem>(&action);
                   f != nullptr && f->key.item == agent::kDeploymentItem) {
          bytes = &f->payload;
          origin = f->key.origin;
          state = true;
        }
        if (bytes == nullptr) continue;
        try {
          const deploy::PottsMessage message = deploy::decodePottsMessage(*bytes, region.size());
          // A state must be its origin's; an offer or reply must come from the other party.
          const bool from_origin =
              state ? std::holds_alternative<deploy::RegionState>(message) &&
                          std::get<deploy::RegionState>(message).region == int(origin)
                    : std::visit(
                          [&](const auto& m) {
                            using M = std::decay_t<decltype(m)>;
                            if constexpr (std::is_same_v<M, deploy::SquareOffer>)
                              return m.giver == int(origin);
                            else if constexpr (std::is_same_v<M, deploy::OfferReply>)
                              return m.taker == int(origin);
                            else
                              return false;
                          },
                          message);
          if (!from_origin) throw InputError("a deployment message not from its sender");
          dispatch(i, nodes[i].receive(message), now);
        } catch (const InputError&) {
          ++result.messages_rejected;
        }
      }
    if (round_rate.due(clock.tick()))
      for (std::size_t i = 0; i < nodes.size(); ++i) dispatch(i, nodes[i].step(), now);
    transport.tick(now);
    if (allAgreed() || now >= config.max_time_s) break;
    clock.advance();
  }
  result.sim_time_s = clock.now_s();
  result.agreed = allAgreed();
  result.rounds = nodes.front().rounds();
  result.partition =
      result.agreed ? nodes.front().agreedPartition() : deploy::fleetPartition(nodes);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    result.frames_sent += transport.traffic(i).frames_sent;
    result.bytes_sent += transport.traffic(i).bytes_sent;
    result.robots.push_back(nodes[i].stats());
    result.network.push_back(transport.node(i).stats());
    result.held.push_back(nodes[i].agreed() ? nodes[i].agreedPartition() : deploy::Partition{});
  }
  return result;
}

}  // namespace hobos::mission
