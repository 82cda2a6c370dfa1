#pragma once
// The real HOBOSnet transport: a HobosNetNode on Boost.Asio sockets, UDP broadcast for
// discovery and TCP for everything directed (HOBOS paper, "Node Discovery": "a UDP
// broadcast"; "State Update": "directed TCP messages"). It runs on the caller's io_context
// (one thread); the node's time is the transport clock's, its actions are carried out here
// and deliveries handed to the application callback. Frames that cannot be sent are dropped:
// the protocol's resends and TTLs recover, as on a radio.

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hobos/net/hobosnet_node.h"

namespace hobos::net {

struct AsioTransportConfig {
  std::string bind_host = "0.0.0.0";
  // The address peers reach this node at, carried in its discovery (must be set).
  std::string advertised_host;
  // Where discovery datagrams go: the broadcast address on NetConfig::udp_port by default;
  // a list of unicast endpoints where broadcast is not available (e.g. loopback tests).
  std::vector<boost::asio::ip::udp::endpoint> discovery_targets;
  // How often the node is ticked (wall time); 0: only when the owner calls tick() (e.g. at
  // each step of a simulated clock).
  double tick_period_s = 0.1;
  // The node's time: seconds since the transport was built by default; a robot process of a
  // simulated fleet gives the simulated clock its sim server shares (called on the
  // io_context's thread).
  std::function<double()> clock;
  // Frames waiting for one peer at most; more are dropped (that peer is slower than the rest).
  std::size_t max_pending_frames_per_peer = 256;
};

class AsioTransport {
 public:
  using Deliver = std::function<void(const NetAction&)>;  // Deliver* actions only

  // Binds UDP on config.udp_port and TCP on config.tcp_port (0 for any free port), then
  // builds the node advertising advertised_host and the bound TCP port. Throws InputError
  // for an invalid config and boost::system::system_error when a port cannot be bound.
  AsioTransport(boost::asio::io_context& io, const NetConfig& config, RobotId self,
                const FleetAuthKey& key, AsioTransportConfig transport, Deliver deliver);
  ~AsioTransport();
  AsioTransport(const AsioTransport&) = delete;
  AsioTransport& operator=(const AsioTransport&) = delete;

  // Replaces config.discovery_targets (before start; e.g. once every node's port is bound).
  void setDiscoveryTargets(std::vector<boost::asio::ip::udp::endpoint> targets);
  // Starts receiving and ticking.
  void start();
  // Closes the sockets; pending handlers finish without touching the node.
  void stop();

  // Runs `request` on the node (in the io_context's thread) and carries out its actions,
  // e.g. [](HobosNetNode& n, double t) { return n.sendPayload(2, bytes, t); }.
  void post(std::function<std::vector<NetAction>(HobosNetNode&, double now_s)> request);

  // Ticks the node now (in the io_context's thread): discovery, queues, positions, fleet data.
  void tick();

  [[nodiscard]] std::uint16_t udpPort() const;
  [[nodiscard]] std::uint16_t tcpPort() const;
  // The node, for inspection from the io_context's thread only.
  [[nodiscard]] const HobosNetNode& node() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace hobos::net
