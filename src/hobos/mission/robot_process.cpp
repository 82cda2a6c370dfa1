#include "hobos/mission/robot_process.h"

#include <algorithm>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <future>
#include <mutex>
#include <thread>

#include "hobos/agent/explorer_agent.h"
#include "hobos/agent/fleet_link.h"
#include "hobos/core/error.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/patch_traffic.h"
#include "hobos/net/transport/asio_transport.h"
#include "hobos/net/transport/frame_stream.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::mission {

namespace {

// HOBOSnet on sockets, run by its own thread; the agent's link is shared with it under a lock.
class RobotNetwork {
 public:
  RobotNetwork(RobotId id, const FleetConfig& config, const RobotWelcome& welcome)
      : link_(id, welcome.incarnation) {
    net::NetConfig net = config.mission.net;
    net.udp_port = config.udpPortOf(id);
    net.tcp_port = config.tcpPortOf(id);
    net.incarnation = welcome.incarnation;
    net.fleet_robots.clear();
    for (int j = 0; j < welcome.robots; ++j) net.fleet_robots.push_back(RobotId(j));
    net::AsioTransportConfig transport;
    transport.bind_host = config.net_host;
    transport.advertised_host = config.net_host;
    if (!config.broadcast_discovery)
      for (int j = 0; j < welcome.robots; ++j)
        if (RobotId(j) != id)
          transport.discovery_targets.emplace_back(boost::asio::ip::make_address(config.net_host),
                                                   config.udpPortOf(RobotId(j)));
    // The node runs on the simulated clock, ticked at each step as in the in-process mission.
    transport.clock = [this] { return now_s_.load(); };
    transport.tick_period_s = 0.0;
    transport_ = std::make_unique<net::AsioTransport>(
        io_, net, id, config.fleet_key, std::move(transport), [this](const net::NetAction& a) {
          const std::lock_guard lock(mutex_);
          link_.receive(a, now_s_.load());
        });
    transport_->start();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~RobotNetwork() {
    io_.stop();
    thread_.join();
  }

  void setTime(double now_s) { now_s_.store(now_s); }
  void publish(agent::AgentMessage message) {
    transport_->post([this, m = std::move(message)](net::HobosNetNode& node, double) {
      const std::lock_guard lock(mutex_);
      link_.publish(m, node);
      return std::vector<net::NetAction>{};
    });
  }
  // The HOBOS paper's state update: general info to the fleet.
  void broadcastState(const Vec3d& position_world) {
    transport_->post([position_world](net::HobosNetNode& node, double now_s) {
      return node.broadcastState({position_world, now_s}, now_s);
    });
  }
  void tick() { transport_->tick(); }
  [[nodiscard]] std::vector<agent::AgentMessage> takeReceived() {
    const std::lock_guard lock(mutex_);
    return link_.takeReceived();
  }
  // The node's and the link's counters, read on the network's thread.
  void stats(net::NetStats& node, agent::FleetLinkStats& link, std::uint64_t& waiting) {
    std::promise<void> read;
    transport_->post([&](net::HobosNetNode& n, double) {
      node = n.stats();
      const std::lock_guard lock(mutex_);
      link = link_.stats();
      waiting = link_.versionsWaiting();
      read.set_value();
      return std::vector<net::NetAction>{};
    });
    read.get_future().wait();
  }

 private:
  boost::asio::io_context io_;
  std::atomic<double> now_s_{0.0};
  std::mutex mutex_;
  agent::FleetLink link_;
  std::unique_ptr<net::AsioTransport> transport_;
  std::thread thread_;
};

}  // namespace

RobotReport runRobotProcess(RobotId id, const FleetConfig& config,
                            const std::function<void(const std::string&)>& log) {
  const auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  const std::string server = config.server_host + ":" + std::to_string(config.server_port);
  net::FrameStream stream =
      net::FrameStream::connect(config.server_host, config.server_port, config.connect_timeout_s);
  stream.send(encode(RobotHello{id}));
  const auto first = stream.receive(config.connect_timeout_s);
  if (!first) throw InputError("the sim server at " + server + " sent no welcome");
  const RobotWelcome welcome = decodeWelcome(*first, "the sim server at " + server);
  say("robot " + std::to_string(id) + " joined world '" + welcome.world + "' (incarnation " +
      std::to_string(welcome.incarnation) + ")");

  agent::ExplorerAgentConfig agent_config = config.mission.agent;
  agent_config.nbv.view_height_m = welcome.view_height_m;
  agent_config.first_patch_id = welcome.incarnation * kPatchIdsPerIncarnation;
  agent::ExplorerAgent agent(id, welcome.box_world, robotFromCamera(welcome.camera_height_m),
                             agent_config);
  RobotNetwork network(id, config, welcome);
  const sim::Rate state_rate(1.0 / config.mission.state_period_s, welcome.step_ns);
  PatchTrafficMeter patch_traffic(config.mission.measure_whole_patches);
  RobotReport report;
  while (true) {
    const auto frame = stream.receive(config.step_timeout_s);
    if (!frame)
      throw InputError("the sim server at " + server + " sent no step for " +
                       std::to_string(int(config.step_timeout_s)) + " s");
    const SimStep step = decodeStep(*frame, "the sim server at " + server);
    const double now = step.time_s;
    network.setTime(now);
    if (step.end) break;
    std::vector<agent::AgentMessage> received = network.takeReceived();
    std::stable_sort(received.begin(), received.end(),
                     [](const agent::AgentMessage& a, const agent::AgentMessage& b) {
                       return a.sender < b.sender;
                     });
    for (const agent::AgentMessage& m : received) agent.onMessage(m);
    agent.onOdometry(now, step.odometry, welcome.floor_z_m);
    if (step.depth) agent.onDepth(now, *step.depth, welcome.intrinsics);
    RobotCommand command;
    command.tick = step.tick;
    command.command = agent.step(now);
    command.planning_pose = agent.pose();
    command.done = agent.done();
    for (agent::AgentMessage& m : agent.takeOutbox()) {
      patch_traffic.record(agent, m);
      ++report.messages[std::size_t(m.kind)];
      report.message_bytes += m.payload.size();
      network.publish(std::move(m));
    }
    if (state_rate.due(step.tick))
      network.broadcastState(Vec3d(step.odometry.x_m, step.odometry.y_m, welcome.floor_z_m));
    network.tick();
    if (step.want_grid) {
      const explore::ExplorationGrid& grid = agent.grid();
      command.explored_bits.assign((grid.numCells() + 7) / 8, 0);
      for (std::size_t c = 0; c < grid.numCells(); ++c)
        if (grid.status(explore::CellId(c)) & explore::kExploredBit)
          command.explored_bits[c / 8] |= std::uint8_t(1u << (c % 8));
    }
    stream.send(encode(command));
  }

  // The end: what the robot knows of itself.
  for (const auto& [key, patch] : agent.map().privateMap().patches())
    manifold::appendMesh(report.own_mesh, manifold::worldMesh(*patch));
  report.map_mesh = agent.map().mesh();
  for (const auto& [key, patch] : agent.map().publicMap().patches())
    report.public_patches.push_back(key);
  report.alignments = agent.alignments();
  if (agent.config().align_patches)
    for (const auto& [time_s, T_world_robot] : agent.correctedTrajectory())
      report.corrected_trajectory.push_back({time_s, T_world_robot});
  for (const agent::NbvRecord& r : agent.nbvLog()) {
    report.nbv_times_s.push_back(r.result.total_time_s);
    (r.result.found ? report.views_planned : report.views_failed)++;
  }
  report.done_reason = agent.doneReason();
  report.dropped_messages = agent.droppedMessages();
  report.patches = patch_traffic.traffic();
  network.stats(report.node, report.link, report.versions_waiting);
  stream.send(encode(report));
  say("robot " + std::to_string(id) +
      " sent its report: " + std::to_string(agent.map().privateMap().patches().size()) +
      " own patches, " + std::to_string(report.public_patches.size()) + " public");
  return report;
}

}  // namespace hobos::mission
