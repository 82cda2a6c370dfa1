#pragma once
// The radio between robots (paper 000: 5 GHz Wi-Fi; paper 002: 802.11 cards, robots often out
// of reach of each other, hence HOBOSnet's delay tolerance). Per pair of robots, a link is
// up or down from a log-distance path loss and the walls between the antennas, found by
// ray casting; an up link has a bandwidth (rate tiers like Wi-Fi's), a latency and a packet
// loss probability that rises near the sensitivity. Packet losses are drawn from a
// counter-based generator: deliver(packet) is a pure function of the seed, the pair and the
// packet's index, so a mission replays exactly whatever order packets are asked about.
//
// The link budget:
//   PL(d)  = PL(d0) + 10 n log10(max(d, d0) / d0)                 log-distance path loss
//   P_rx   = P_tx - PL(d) - crossings * surface_loss_db            received power (dBm)
//   margin = P_rx - sensitivity_dbm;  up  <=>  margin >= 0
//   p_loss = p_floor + (1 - p_floor) exp(-margin / loss_scale_db)   (1 when down)
//   rate   = the fastest tier whose min margin <= margin;  bandwidth = rate * mac_efficiency
//   latency = base_latency_s / (1 - p_loss)        (link-layer retries: 1 / (1 - p) tries)
// Walls: RayCaster::countCrossings counts the surfaces the antenna-to-antenna segment
// crosses. Each crossing costs surface_loss_db, so a solid wall (two faces) costs twice that
// and a single-sided panel once; the count needs no assumption on how a mesh closes its
// walls. Defaults: 20 dBm, 46.7 dB at 1 m (free space at 5.2 GHz), exponent 3 (indoor),
// 6 dB per surface (12 dB per wall), -88 dBm: about 110 m in line of sight, 44 m through one
// wall, 18 m through two, 7 m through three.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/core/types.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::sim {

struct RateTier {
  double min_margin_db = 0.0;  // above the sensitivity
  double rate_mbps = 0.0;      // PHY rate
};

struct RadioConfig {
  double tx_power_dbm = 20.0;
  double reference_loss_db = 46.7;    // PL(d0): free space at 1 m, 5.2 GHz
  double reference_distance_m = 1.0;  // d0
  double path_loss_exponent = 3.0;    // n: 2 in free space, 2.7-3.5 indoors
  double surface_loss_db = 6.0;       // per surface crossed (a solid wall has two)
  int max_crossings = 32;             // crossings counted at most (the link is long dead)
  double sensitivity_dbm = -88.0;     // below it nothing is received
  double loss_floor = 0.001;          // p_floor: loss with a strong signal
  double loss_scale_db = 2.0;         // p_loss falls e-fold per this margin
  double mac_efficiency = 0.6;        // goodput / PHY rate
  double base_latency_s = 0.002;      // one-way latency of a strong link
  // 802.11a rates, their margins being the standard's sensitivity steps above 6 Mb/s.
  std::vector<RateTier> rate_tiers = {{0, 6},  {1, 9},   {3, 12},  {5, 18},
                                      {8, 24}, {12, 36}, {16, 48}, {17, 54}};
  double update_hz = 5.0;  // RadioModel: how often the link matrix is recomputed

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct RadioLink {
  bool up = false;
  double distance_m = 0.0;
  int crossings = 0;  // surfaces between the antennas
  double rx_power_dbm = -std::numeric_limits<double>::infinity();
  double margin_db = -std::numeric_limits<double>::infinity();  // P_rx - sensitivity
  double rate_mbps = 0.0;                                       // PHY rate of the tier
  double bandwidth_bps = 0.0;                                   // goodput, bits per second
  double latency_s = std::numeric_limits<double>::infinity();
  double loss_probability = 1.0;

  // Whether packet `packet_index` of the stream `stream` gets through (false when down).
  [[nodiscard]] bool deliver(std::uint64_t stream, std::uint64_t packet_index) const;
  // Time from sending a message of `bytes` to its arrival, ignoring losses (inf when down).
  [[nodiscard]] double transferTime_s(std::size_t bytes) const;
};

// The link for a distance and a number of crossed surfaces (no geometry involved).
[[nodiscard]] RadioLink linkBudget(const RadioConfig& config, double distance_m, int crossings);
// The link between two antennas in the world.
[[nodiscard]] RadioLink linkBetween(const RadioConfig& config, const Vec3d& a_world,
                                    const Vec3d& b_world, const RayCaster& world);

// The links of N robots, recomputed at update_hz on the simulation clock. Links are
// symmetric; packet losses are drawn per direction.
class RadioModel {
 public:
  RadioModel(const RadioConfig& config, int robot_count, std::uint64_t seed,
             std::int64_t clock_step_ns);

  // Recomputes every link if the schedule is due at `tick` (always on the first call);
  // returns whether it did. antennas_world[i] is robot i's antenna position.
  bool update(std::int64_t tick, const std::vector<Vec3d>& antennas_world, const RayCaster& world);
  // Recomputes every link now.
  void recompute(const std::vector<Vec3d>& antennas_world, const RayCaster& world);

  [[nodiscard]] RadioLink linkBetween(const Vec3d& a_world, const Vec3d& b_world,
                                      const RayCaster& world) const {
    return sim::linkBetween(config_, a_world, b_world, world);
  }
  [[nodiscard]] const RadioLink& link(RobotId a, RobotId b) const;
  [[nodiscard]] bool connected(RobotId a, RobotId b) const { return link(a, b).up; }
  // Whether the packet-th message from `from` to `to` is delivered, on the current links.
  [[nodiscard]] bool deliver(RobotId from, RobotId to, std::uint64_t packet_index) const;
  [[nodiscard]] int robotCount() const { return robot_count_; }
  [[nodiscard]] const RadioConfig& config() const { return config_; }

 private:
  RadioConfig config_;
  int robot_count_;
  std::uint64_t seed_;
  Rate schedule_;
  bool computed_ = false;
  std::vector<RadioLink> links_;  // robot_count_ x robot_count_, row-major, symmetric
};

}  // namespace hobos::sim
