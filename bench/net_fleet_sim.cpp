// net_fleet_sim: HOBOSnet in a sparse mobile fleet, in process and on a fake clock. Robots
// walk between random waypoints in a square; two robots hear each other within a radio
// range. Each robot publishes a fleet item (a patch delta) every few seconds, its position
// at control rate and its general info every 5 s. Reported per setting: how many
// (item, robot) pairs were delivered by the end, delivery latency percentiles, duplicates,
// and bytes sent per robot per minute. Runs the paper's two-hop limit against epidemic
// spreading (fleet_max_hops 0).
//
//   net_fleet_sim --robots 5,10 --range 40 --duration 600 --seed 1

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "net/test_network.h"

namespace {

using namespace hobos;
using namespace hobos::net;

struct Walker {
  Eigen::Vector2d position, waypoint;
};

struct Result {
  std::size_t pairs = 0, delivered = 0;
  std::size_t delivered_twice = 0;  // to the application: must stay 0
  std::size_t wire_duplicates = 0;  // items received that were held already
  std::vector<double> latencies_s;
  double bytes_per_robot_per_min = 0.0, frames_per_robot_per_min = 0.0;
};

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, std::size_t(p * double(values.size())))];
}

Result simulate(std::size_t robots, std::uint32_t max_hops, double range_m, double side_m,
                double duration_s, double item_period_s, std::size_t item_bytes, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(0.0, side_m);
  std::vector<Walker> walkers(robots);
  for (auto& w : walkers) {
    w.position = {coordinate(rng), coordinate(rng)};
    w.waypoint = {coordinate(rng), coordinate(rng)};
  }
  NetConfig config;
  config.fleet_max_hops = max_hops;
  for (std::size_t i = 0; i < robots; ++i) config.fleet_robots.push_back(RobotId(i + 1));
  testing::TestNetwork net(robots, config, [&](std::size_t a, std::size_t b, double) {
    return (walkers[a].position - walkers[b].position).norm() <= range_m;
  });
  net.setApplication(testing::positionsAndState(net, 5.0));

  const double dt_s = 0.1, speed_mps = 1.0;
  std::map<FleetItemKey, double> created_s;
  std::vector<std::size_t> seen(robots, 0);
  std::map<std::pair<FleetItemKey, std::size_t>, double> first_delivery_s;
  Result result;
  std::uint32_t next_item = 1;
  const auto steps = static_cast<long>(duration_s / dt_s);
  for (long k = 0; k <= steps; ++k) {
    const double t = double(k) * dt_s;
    for (auto& w : walkers) {  // random waypoint motion
      const Eigen::Vector2d to = w.waypoint - w.position;
      if (to.norm() < speed_mps * dt_s) {
        w.waypoint = {coordinate(rng), coordinate(rng)};
      } else {
        w.position += to.normalized() * speed_mps * dt_s;
      }
    }
    // Items are made until 80% of the run, so that the last ones have time to spread.
    if (k % static_cast<long>(item_period_s / dt_s) == 0 && t < 0.8 * duration_s) {
      for (std::size_t i = 0; i < robots; ++i) {
        net.node(i).publishFleetItem(next_item, 1, std::vector<std::uint8_t>(item_bytes, 0x11));
        created_s[{RobotId(i + 1), next_item, 1}] = t;
      }
      ++next_item;
    }
    net.tick(t);
    for (std::size_t i = 0; i < robots; ++i) {
      const auto& items = net.inbox(i).items;
      for (; seen[i] < items.size(); ++seen[i]) {
        const auto key = std::make_pair(items[seen[i]].key, i);
        if (!first_delivery_s.emplace(key, t).second) ++result.delivered_twice;
      }
    }
  }
  result.pairs = created_s.size() * (robots - 1);
  result.delivered = first_delivery_s.size();
  for (const auto& [key, t] : first_delivery_s)
    result.latencies_s.push_back(t - created_s[key.first]);
  std::uint64_t bytes = 0, frames = 0;
  for (std::size_t i = 0; i < robots; ++i) {
    bytes += net.node(i).stats().bytes_sent;
    frames += net.node(i).stats().frames_sent;
    result.wire_duplicates += net.node(i).stats().fleet_duplicates;
  }
  const double minutes = duration_s / 60.0;
  result.bytes_per_robot_per_min = double(bytes) / double(robots) / minutes;
  result.frames_per_robot_per_min = double(frames) / double(robots) / minutes;
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("HOBOSnet in a sparse mobile fleet (in process, fake clock)");
  std::vector<std::size_t> robot_counts{5, 10};
  double range_m = 40.0, side_m = 200.0, duration_s = 600.0, item_period_s = 10.0;
  std::size_t item_bytes = 20'000;
  unsigned seed = 1;
  app.add_option("--robots", robot_counts, "fleet sizes")->delimiter(',');
  app.add_option("--range", range_m, "radio range (m)");
  app.add_option("--side", side_m, "side of the square (m)");
  app.add_option("--duration", duration_s, "simulated time (s)");
  app.add_option("--item-period", item_period_s, "one item per robot every (s)");
  app.add_option("--item-bytes", item_bytes, "bytes of each item");
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);

  std::printf(
      "| robots | fleet_max_hops | delivered | latency p50 / p90 (s) | items received again |"
      " delivered twice | kB sent / robot / min | frames / robot / min |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const std::size_t robots : robot_counts) {
    for (const std::uint32_t hops : {2u, 0u}) {
      const Result r =
          simulate(robots, hops, range_m, side_m, duration_s, item_period_s, item_bytes, seed);
      std::printf("| %zu | %s | %.1f%% (%zu / %zu) | %.1f / %.1f | %zu | %zu | %.0f | %.0f |\n",
                  robots, hops == 0 ? "0 (epidemic)" : "2 (paper)",
                  100.0 * double(r.delivered) / double(r.pairs), r.delivered, r.pairs,
                  percentile(r.latencies_s, 0.5), percentile(r.latencies_s, 0.9), r.wire_duplicates,
                  r.delivered_twice, r.bytes_per_robot_per_min / 1000.0,
                  r.frames_per_robot_per_min);
    }
  }
  return 0;
}
