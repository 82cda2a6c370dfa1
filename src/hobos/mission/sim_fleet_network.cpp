#include "hobos/mission/sim_fleet_network.h"

#include <cassert>
#include <limits>

#include "hobos/sim/counter_rng.h"

namespace hobos::mission {

namespace {

// The simulator's radio as the transport's link model: links recomputed from the robots' true
// antenna positions (RadioModel::update), losses from its deterministic draws.
class SimRadioLinks final : public net::RadioLinks {
 public:
  explicit SimRadioLinks(const sim::RadioModel& model) : model_(model) {}
  [[nodiscard]] net::RadioHop hop(std::size_t from, std::size_t to) const override {
    const sim::RadioLink& link = model_.link(RobotId(from), RobotId(to));
    return {link.up, link.bandwidth_bps, link.latency_s};
  }
  [[nodiscard]] bool packetThrough(std::size_t from, std::size_t to,
                                   std::uint64_t index) const override {
    return model_.deliver(RobotId(from), RobotId(to), index);
  }

 private:
  const sim::RadioModel& model_;
};

// Groups of robots that reach each other, directly or through others, on the current links.
int connectedGroups(const sim::RadioModel& model) {
  const int n = model.robotCount();
  std::vector<int> group(std::size_t(n), -1);
  int groups = 0;
  for (int start = 0; start < n; ++start) {
    if (group[std::size_t(start)] >= 0) continue;
    std::vector<int> stack{start};
    group[std::size_t(start)] = groups;
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      for (int b = 0; b < n; ++b)
        if (group[std::size_t(b)] < 0 && model.connected(RobotId(a), RobotId(b))) {
          group[std::size_t(b)] = groups;
          stack.push_back(b);
        }
    }
    ++groups;
  }
  return groups;
}

// The simulated fleet's key, from the mission's seed (every robot holds it).
net::FleetAuthKey fleetKey(std::uint64_t seed) {
  std::array<std::uint8_t, net::FleetAuthKey::kBytes> bytes{};
  for (std::size_t k = 0; k < bytes.size(); ++k)
    bytes[k] = std::uint8_t(sim::counterBits(sim::streamKey(seed, 0x4B4559), k) & 0xFF);
  return net::FleetAuthKey::fromBytes(bytes);
}

}  // namespace

const char* toString(RadioMode mode) {
  switch (mode) {
    case RadioMode::kIdeal:
      return "ideal";
    case RadioMode::kRange:
      return "range";
    case RadioMode::kInProcess:
      return "in-process";
  }
  return "?";
}

SimFleetNetwork::SimFleetNetwork(const SimFleetNetworkConfig& config, std::int64_t step_ns)
    : config_(config), model_(config.radio_model, config.robots, config.seed, step_ns) {
  assert(config.radio != RadioMode::kInProcess);
  net::NetConfig net_config = config.net;
  net::RadioTransportConfig transport_config = config.radio_transport;
  if (config.radio == RadioMode::kIdeal) {
    links_ = std::make_unique<net::IdealRadioLinks>();
    net_config.tick_budget_bytes = std::numeric_limits<std::size_t>::max() / 2;  // no limit
    transport_config.broadcast_bandwidth_bps = std::numeric_limits<double>::infinity();
  } else {
    links_ = std::make_unique<SimRadioLinks>(model_);
  }
  net_config.fleet_robots.clear();
  for (int i = 0; i < config.robots; ++i) net_config.fleet_robots.push_back(RobotId(i));
  const net::FleetAuthKey key = fleetKey(config.seed);
  std::vector<net::HobosNetNode> nodes;
  for (int i = 0; i < config.robots; ++i)
    nodes.emplace_back(net_config, RobotId(i),
                       net::NetAddress{"robot" + std::to_string(i), net_config.tcp_port}, key);
  transport_ = std::make_unique<net::RadioTransport>(transport_config, std::move(nodes), *links_);
}

SimFleetNetwork::~SimFleetNetwork() = default;

void SimFleetNetwork::updateLinks(std::int64_t tick, const std::vector<Transform>& T_world_base,
                                  const sim::RayCaster& caster) {
  if (config_.radio != RadioMode::kRange) return;
  std::vector<Vec3d> antennas_world;
  for (const Transform& T : T_world_base)
    antennas_world.push_back(T * Vec3d(0, 0, config_.antenna_height_m));
  if (!model_.update(tick, antennas_world, caster)) return;
  const int groups = connectedGroups(model_);
  const std::size_t n = antennas_world.size();
  std::size_t up = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) up += model_.connected(RobotId(i), RobotId(j));
  ++samples_;
  links_up_sum_ += n > 1 ? double(up) / double(n * (n - 1) / 2) : 1.0;
  partitioned_samples_ += groups > 1;
  stats_.max_partitions = std::max(stats_.max_partitions, groups);
  stats_.links_up_fraction = links_up_sum_ / double(samples_);
  stats_.partitioned_fraction = double(partitioned_samples_) / double(samples_);
}

}  // namespace hobos::mission
