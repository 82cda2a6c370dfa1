#include "hobos/sim/radio.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "hobos/sim/counter_rng.h"

namespace hobos::sim {

bool RadioConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!std::isfinite(tx_power_dbm)) return fail("radio tx_power_dbm must be finite");
  if (!std::isfinite(reference_loss_db)) return fail("radio reference_loss_db must be finite");
  if (!(reference_distance_m > 0.0)) return fail("radio reference_distance_m must be > 0");
  if (!(path_loss_exponent > 0.0)) return fail("radio path_loss_exponent must be > 0");
  if (!(surface_loss_db >= 0.0)) return fail("radio surface_loss_db must be >= 0");
  if (max_crossings < 0) return fail("radio max_crossings must be >= 0");
  if (!std::isfinite(sensitivity_dbm)) return fail("radio sensitivity_dbm must be finite");
  if (!(loss_floor >= 0.0 && loss_floor < 1.0)) return fail("radio loss_floor must be in [0, 1)");
  if (!(loss_scale_db > 0.0)) return fail("radio loss_scale_db must be > 0");
  if (!(mac_efficiency > 0.0 && mac_efficiency <= 1.0))
    return fail("radio mac_efficiency must be in (0, 1]");
  if (!(base_latency_s >= 0.0)) return fail("radio base_latency_s must be >= 0");
  if (rate_tiers.empty()) return fail("radio rate_tiers must not be empty");
  if (rate_tiers.front().min_margin_db != 0.0)
    return fail("radio rate_tiers must start at margin 0 (the slowest rate at the sensitivity)");
  for (std::size_t i = 0; i < rate_tiers.size(); ++i) {
    if (!(rate_tiers[i].rate_mbps > 0.0)) return fail("radio rate_tiers rates must be > 0");
    if (i > 0 && !(rate_tiers[i].min_margin_db > rate_tiers[i - 1].min_margin_db))
      return fail("radio rate_tiers must have increasing margins");
  }
  if (!(update_hz > 0.0)) return fail("radio update_hz must be > 0");
  return true;
}

bool RadioLink::deliver(std::uint64_t stream, std::uint64_t packet_index) const {
  if (!up) return false;
  return counterUniform(stream, packet_index) >= loss_probability;
}

double RadioLink::transferTime_s(std::size_t bytes) const {
  if (!up || !(bandwidth_bps > 0.0)) return std::numeric_limits<double>::infinity();
  return latency_s + 8.0 * double(bytes) / bandwidth_bps;
}

RadioLink linkBudget(const RadioConfig& config, double distance_m, int crossings) {
  RadioLink link;
  link.distance_m = distance_m;
  link.crossings = crossings;
  const double d = std::max(distance_m, config.reference_distance_m);
  const double path_loss_db =
      config.reference_loss_db +
      10.0 * config.path_loss_exponent * std::log10(d / config.reference_distance_m);
  link.rx_power_dbm = config.tx_power_dbm - path_loss_db - crossings * config.surface_loss_db;
  link.margin_db = link.rx_power_dbm - config.sensitivity_dbm;
  link.up = link.margin_db >= 0.0;
  if (!link.up) return link;
  link.loss_probability = config.loss_floor + (1.0 - config.loss_floor) *
                                                  std::exp(-link.margin_db / config.loss_scale_db);
  for (const RateTier& tier : config.rate_tiers)
    if (tier.min_margin_db <= link.margin_db) link.rate_mbps = tier.rate_mbps;
  link.bandwidth_bps = link.rate_mbps * 1e6 * config.mac_efficiency;
  link.latency_s = config.base_latency_s / std::max(1.0 - link.loss_probability, 1e-9);
  return link;
}

RadioLink linkBetween(const RadioConfig& config, const Vec3d& a_world, const Vec3d& b_world,
                      const RayCaster& world) {
  const int crossings = world.countCrossings(a_world, b_world, config.max_crossings);
  return linkBudget(config, (b_world - a_world).norm(), crossings);
}

RadioModel::RadioModel(const RadioConfig& config, int robot_count, std::uint64_t seed,
                       std::int64_t clock_step_ns)
    : config_(config),
      robot_count_(robot_count),
      seed_(seed),
      schedule_(config.update_hz, clock_step_ns),
      links_(std::size_t(robot_count) * std::size_t(robot_count)) {
  assert(config.isValid());
  assert(robot_count >= 0);
}

bool RadioModel::update(std::int64_t tick, const std::vector<Vec3d>& antennas_world,
                        const RayCaster& world) {
  if (computed_ && !schedule_.due(tick)) return false;
  recompute(antennas_world, world);
  return true;
}

void RadioModel::recompute(const std::vector<Vec3d>& antennas_world, const RayCaster& world) {
  assert(int(antennas_world.size()) == robot_count_);
  const auto n = std::size_t(robot_count_);
  for (std::size_t i = 0; i < n; ++i) {
    links_[i * n + i] = linkBudget(config_, 0.0, 0);
    for (std::size_t j = i + 1; j < n; ++j) {
      // Always cast from the lower index, so the link does not depend on the direction.
      const RadioLink link = sim::linkBetween(config_, antennas_world[i], antennas_world[j], world);
      links_[i * n + j] = link;
      links_[j * n + i] = link;
    }
  }
  computed_ = true;
}

const RadioLink& RadioModel::link(RobotId a, RobotId b) const {
  assert(int(a) < robot_count_ && int(b) < robot_count_);
  return links_[std::size_t(a) * std::size_t(robot_count_) + b];
}

bool RadioModel::deliver(RobotId from, RobotId to, std::uint64_t packet_index) const {
  return link(from, to).deliver(streamKey(seed_, from, to), packet_index);
}

}  // namespace hobos::sim
