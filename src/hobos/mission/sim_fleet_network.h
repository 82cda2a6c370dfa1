#pragma once
// HOBOSnet for a simulated fleet: one node per robot (node i is robot i) on a simulated
// radio, on the simulation clock: ideal links, or the simulator's link model (range, walls,
// bandwidth, latency, loss) with the links recomputed from the robots' true antenna
// positions. Missions (exploration, the scavenger hunt) hand their robots' messages to it.

#include <cstdint>
#include <memory>
#include <vector>

#include "hobos/net/net_config.h"
#include "hobos/net/transport/radio_transport.h"
#include "hobos/sim/radio.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::mission {

// How the robots' messages travel.
enum class RadioMode : std::uint8_t {
  // HOBOSnet over links that are always up, without bandwidth limit, delay or loss: every
  // message reaches every robot at the step it was sent, through the whole protocol.
  kIdeal,
  // HOBOSnet over the simulator's radio (sim/radio.h): range, walls, bandwidth, latency, loss.
  kRange,
  // No network: each message handed to every other agent at the next step (the reference
  // that kIdeal must reproduce).
  kInProcess,
};

[[nodiscard]] const char* toString(RadioMode mode);

struct SimFleetNetworkConfig {
  RadioMode radio = RadioMode::kIdeal;  // kIdeal or kRange
  int robots = 1;
  std::uint64_t seed = 1;        // the fleet key and the radio's draws
  sim::RadioConfig radio_model;  // kRange: the link budget (defaults: sim/radio.h)
  // Every node's protocol (fleet_robots is set to the robots; kIdeal lifts the tick budget,
  // the links having no bandwidth limit).
  net::NetConfig net;
  net::RadioTransportConfig radio_transport;  // broadcast bandwidth: kRange's slowest rate
  double antenna_height_m = 0.5;              // above the floor
};

// How the links were over a mission (kRange), sampled at each radio update.
struct RadioLinkStats {
  double links_up_fraction = 1.0;     // mean share of robot pairs whose link is up
  double partitioned_fraction = 0.0;  // share of the samples in which some robots could not
                                      // reach each other even through others
  int max_partitions = 1;             // the most groups the fleet was cut into
};

class SimFleetNetwork {
 public:
  // config.radio must not be kInProcess (asserted).
  SimFleetNetwork(const SimFleetNetworkConfig& config, std::int64_t step_ns);
  ~SimFleetNetwork();
  SimFleetNetwork(const SimFleetNetwork&) = delete;
  SimFleetNetwork& operator=(const SimFleetNetwork&) = delete;

  [[nodiscard]] net::RadioTransport& transport() { return *transport_; }
  // kRange: the links from the robots' bases (T_world_base) at this tick, when the radio
  // model's update is due; nothing with ideal links.
  void updateLinks(std::int64_t tick, const std::vector<Transform>& T_world_base,
                   const sim::RayCaster& caster);
  [[nodiscard]] const RadioLinkStats& linkStats() const { return stats_; }

 private:
  SimFleetNetworkConfig config_;
  sim::RadioModel model_;
  std::unique_ptr<net::RadioLinks> links_;
  std::unique_ptr<net::RadioTransport> transport_;
  std::size_t samples_ = 0, partitioned_samples_ = 0;
  double links_up_sum_ = 0.0;
  RadioLinkStats stats_;
};

}  // namespace hobos::mission
