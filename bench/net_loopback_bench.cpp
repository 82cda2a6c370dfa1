// net_loopback_bench: HOBOSnet on real sockets, every node in this process on loopback (one
// io_context, one thread). Each node publishes a fleet item every --item-period seconds and
// its position at 10 Hz; reported: item deliveries, latency from publication to delivery
// (wall clock), traffic, and the process's memory per node over time (every --rss-every
// seconds, beside the fleet data a node holds), to show it steady once publishing stops.
//
//   net_loopback_bench --nodes 20 --seconds 60
//   net_loopback_bench --nodes 20 --seconds 180 --publish-seconds 50 --rss-every 30

#include <CLI/CLI.hpp>
#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hobos/net/transport/asio_transport.h"

namespace {

using namespace hobos;
using namespace hobos::net;
using Clock = std::chrono::steady_clock;

long residentKiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("HOBOSnet on loopback sockets");
  std::size_t nodes = 20, item_bytes = 20'000;
  double seconds = 60.0, item_period_s = 5.0, publish_seconds = -1.0, rss_every_s = 10.0;
  app.add_option("--nodes", nodes, "nodes in this process");
  app.add_option("--seconds", seconds, "wall-clock run time");
  app.add_option("--item-period", item_period_s, "one item per node every (s)");
  app.add_option("--item-bytes", item_bytes, "bytes of each item");
  app.add_option("--publish-seconds", publish_seconds,
                 "publish items until then (default: --seconds minus 10)");
  app.add_option("--rss-every", rss_every_s, "sample the memory every (s)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (publish_seconds < 0.0) publish_seconds = seconds - 10.0;  // the last items have 10 s

  boost::asio::io_context io;
  NetConfig config;
  config.udp_port = 0;
  config.tcp_port = 0;
  for (std::size_t i = 0; i < nodes; ++i) config.fleet_robots.push_back(RobotId(i + 1));
  const FleetAuthKey key = FleetAuthKey::fromHex(std::string(64, '3'));
  const auto start = Clock::now();
  auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::map<FleetItemKey, double> published_s;
  std::vector<double> latencies_s;
  std::size_t deliveries = 0;
  std::vector<std::size_t> items_held(nodes, 0);  // own and received
  std::vector<std::unique_ptr<AsioTransport>> fleet;
  const long rss_before = residentKiB();
  for (std::size_t i = 0; i < nodes; ++i) {
    AsioTransportConfig transport;
    transport.bind_host = "127.0.0.1";
    transport.advertised_host = "127.0.0.1";
    fleet.push_back(std::make_unique<AsioTransport>(
        io, config, RobotId(i + 1), key, transport, [&, i](const NetAction& action) {
          if (const auto* item = std::get_if<DeliverFleetItem>(&action)) {
            ++deliveries;
            ++items_held[i];
            latencies_s.push_back(now_s() - published_s.at(item->key));
          }
        }));
  }
  std::vector<boost::asio::ip::udp::endpoint> everyone;
  for (const auto& node : fleet)
    everyone.emplace_back(boost::asio::ip::make_address("127.0.0.1"), node->udpPort());
  for (const auto& node : fleet) {
    node->setDiscoveryTargets(everyone);
    node->start();
  }

  std::uint32_t next_item = 1;
  double next_item_s = 1.0, next_position_s = 0.0, next_rss_s = rss_every_s;
  struct MemorySample {
    double t_s;
    double items_held_per_node;
    long rss_kib;
  };
  std::vector<MemorySample> memory;
  while (now_s() < seconds) {
    io.run_for(std::chrono::milliseconds(5));
    const double t = now_s();
    if (t >= next_rss_s || t >= seconds) {
      next_rss_s += rss_every_s;
      std::size_t held = 0;
      for (const std::size_t n : items_held) held += n;
      memory.push_back({t, double(held) / double(nodes), residentKiB() - rss_before});
    }
    if (t >= next_position_s) {
      next_position_s += 0.1;
      for (auto& node : fleet)
        node->post([](HobosNetNode& n, double) {
          n.setPosition(std::vector<std::uint8_t>(48, 1));
          return std::vector<NetAction>{};
        });
    }
    if (t >= next_item_s && t < publish_seconds) {
      next_item_s += item_period_s;
      for (std::size_t i = 0; i < nodes; ++i) {
        published_s[{RobotId(i + 1), next_item, 1}] = t;
        ++items_held[i];
        fleet[i]->post([item = next_item, bytes = item_bytes](HobosNetNode& n, double) {
          n.publishFleetItem(item, 1, std::vector<std::uint8_t>(bytes, 7));
          return std::vector<NetAction>{};
        });
      }
      ++next_item;
    }
  }
  if (memory.empty() || memory.back().t_s < seconds - 1.0) {  // and at the end
    std::size_t held = 0;
    for (const std::size_t n : items_held) held += n;
    memory.push_back({now_s(), double(held) / double(nodes), residentKiB() - rss_before});
  }
  std::uint64_t bytes = 0, frames = 0, dropped = 0;
  for (const auto& node : fleet) {
    bytes += node->node().stats().bytes_sent;
    frames += node->node().stats().frames_sent;
    dropped +=
        node->node().stats().droppedTotal() - node->node().stats().dropped(FrameDrop::kOwnFrame);
  }
  const std::size_t expected = published_s.size() * (nodes - 1);
  std::printf(
      "| nodes | items delivered | latency p50 / p90 / p99 (ms) | MB sent / node / min |"
      " frames / node / min | bad frames | RSS / node (MiB) |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
  const double minutes = seconds / 60.0;
  std::printf("| %zu | %.1f%% (%zu / %zu) | %.1f / %.1f / %.1f | %.2f | %.0f | %llu | %.2f |\n",
              nodes, 100.0 * double(deliveries) / double(expected), deliveries, expected,
              1e3 * percentile(latencies_s, 0.5), 1e3 * percentile(latencies_s, 0.9),
              1e3 * percentile(latencies_s, 0.99), double(bytes) / 1e6 / double(nodes) / minutes,
              double(frames) / double(nodes) / minutes, static_cast<unsigned long long>(dropped),
              double(residentKiB() - rss_before) / 1024.0 / double(nodes));

  // The memory over time: the fleet data held (payload bytes) and the rest (tables, queues,
  // sockets' buffers, allocator slack), per node.
  std::printf(
      "\n| time (s) | items held / node | RSS / node (MiB) | fleet data / node (MiB) |"
      " rest / node (MiB) |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (const MemorySample& sample : memory) {
    const double rss_mib = double(sample.rss_kib) / 1024.0 / double(nodes);
    const double data_mib = sample.items_held_per_node * double(item_bytes) / (1024.0 * 1024.0);
    std::printf("| %.0f | %.1f | %.2f | %.2f | %.2f |\n", sample.t_s, sample.items_held_per_node,
                rss_mib, data_mib, rss_mib - data_mib);
  }
  return 0;
}
