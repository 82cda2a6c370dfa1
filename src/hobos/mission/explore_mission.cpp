#include "hobos/mission/explore_mission.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "hobos/core/error.h"
#include "hobos/explore/cell_status.h"
#include "hobos/mission/explore_scene.h"
#include "hobos/sim/counter_rng.h"
#include "hobos/sim/sim_clock.h"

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

// HOBOSnet for the mission's robots: node i is robot i, on the radio of `mode`.
struct FleetNetwork {
  sim::RadioModel model;
  std::unique_ptr<net::RadioLinks> links;
  std::unique_ptr<net::RadioTransport> transport;
  std::vector<agent::FleetLink> agent_links;
  sim::Rate state_rate;
};

std::unique_ptr<FleetNetwork> makeFleetNetwork(const ExploreMissionConfig& config,
                                               const sim::SimClock& clock) {
  auto network = std::make_unique<FleetNetwork>(
      FleetNetwork{sim::RadioModel(config.radio_model, config.robots, config.seed, clock.step_ns()),
                   nullptr,
                   nullptr,
                   {},
                   clock.rate(1.0 / config.state_period_s)});
  net::NetConfig net_config = config.net;
  net::RadioTransportConfig transport_config = config.radio_transport;
  if (config.radio == RadioMode::kIdeal) {
    network->links = std::make_unique<net::IdealRadioLinks>();
    net_config.tick_budget_bytes = std::numeric_limits<std::size_t>::max() / 2;  // no limit
    transport_config.broadcast_bandwidth_bps = std::numeric_limits<double>::infinity();
  } else {
    network->links = std::make_unique<SimRadioLinks>(network->model);
  }
  net_config.fleet_robots.clear();
  for (int i = 0; i < config.robots; ++i) net_config.fleet_robots.push_back(RobotId(i));
  const net::FleetAuthKey key = fleetKey(config.seed);
  std::vector<net::HobosNetNode> nodes;
  for (int i = 0; i < config.robots; ++i) {
    nodes.emplace_back(net_config, RobotId(i),
                       net::NetAddress{"robot" + std::to_string(i), net_config.tcp_port}, key);
    network->agent_links.emplace_back(RobotId(i));
  }
  network->transport =
      std::make_unique<net::RadioTransport>(transport_config, std::move(nodes), *network->links);
  return network;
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

bool ExploreMissionConfig::isValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  std::string inner;
  if (robots < 1) return fail("at least one robot");
  if (!agent.isValid(&inner)) return fail("agent: " + inner);
  if (!(depth_hz > 0.0) || !(control_hz >= depth_hz)) return fail("rates: 0 < depth <= control");
  if (!(stop_coverage > 0.0 && stop_coverage <= 1.0)) return fail("stop_coverage in (0, 1]");
  if (!(max_time_s > 0.0)) return fail("max_time_s must be > 0");
  if (!(coverage_period_s > 0.0)) return fail("coverage_period_s must be > 0");
  if (!camera.isValid(&inner)) return fail("camera: " + inner);
  if (!robot.isValid(&inner)) return fail("robot: " + inner);
  if (!odometry.isValid(&inner)) return fail("odometry: " + inner);
  if (radio != RadioMode::kInProcess) {
    if (!radio_model.isValid(&inner)) return fail(inner);
    if (!net.isValid(&inner)) return fail(inner);
    if (!radio_transport.isValid(&inner)) return fail(inner);
    if (!(state_period_s > 0.0) || !std::isfinite(state_period_s))
      return fail("state_period_s must be > 0");
    if (!std::isfinite(antenna_height_m)) return fail("antenna_height_m must be finite");
  }
  return true;
}

ExploreMissionResult runExploreMission(const sim::World& world, const ExploreMissionConfig& config,
                                       const ExploreProgress& progress) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("invalid exploration mission: " + error);
  const auto wall_start = std::chrono::steady_clock::now();
  ExploreScene scene(world, config);
  const sim::RayCaster& caster = scene.caster();

  struct Robot {
    SimulatedExplorer sim;
    std::unique_ptr<agent::ExplorerAgent> agent;
  };
  const Transform T_robot_camera = robotFromCamera(config.robot.camera_height_m);
  agent::ExplorerAgentConfig agent_config = config.agent;
  agent_config.nbv.view_height_m =
      scene.starts().front().position_world.z() + config.robot.camera_height_m;
  ExploreMissionResult result;
  result.world = world.name;
  result.strategy =
      config.agent.nbv.strategy == explore::ExploreStrategy::kNextBestView ? "nbv" : "nearest";
  std::vector<Robot> robots;
  for (int i = 0; i < config.robots; ++i) {
    const sim::RobotStart& s = scene.starts()[std::size_t(i)];
    robots.push_back(Robot{makeSimulatedExplorer(config, s, i),
                           std::make_unique<agent::ExplorerAgent>(RobotId(i), world.explore_box,
                                                                  T_robot_camera, agent_config)});
    ExplorerRun run;
    run.name = s.name.empty() ? "robot" + std::to_string(i) : s.name;
    run.start = robots.back().sim.body.pose();
    result.robots.push_back(std::move(run));
  }
  result.box_cells = scene.boxCells();
  result.observable_cells = scene.observableCells();
  const auto coverage = [&](double time_s) {
    return scene.coverage(time_s, [&](explore::CellId id) {
      for (const Robot& r : robots)
        if (r.agent->grid().status(id) & explore::kExploredBit) return true;
      return false;
    });
  };

  sim::SimClock clock(sim::SimClockConfig{std::int64_t(std::llround(1e9 / config.control_hz))});
  sim::Rate depth_rate = clock.rate(config.depth_hz);
  sim::Rate coverage_rate = clock.rate(1.0 / config.coverage_period_s);
  const double dt = clock.step_s();
  std::vector<agent::AgentMessage> in_flight;
  std::vector<DepthImage> depths(robots.size());
  result.radio = config.radio;
  const std::unique_ptr<FleetNetwork> network =
      config.radio == RadioMode::kInProcess ? nullptr : makeFleetNetwork(config, clock);
  std::vector<Vec3d> antennas_world(robots.size());
  std::size_t radio_samples = 0, partitioned_samples = 0;
  double links_up_sum = 0.0;
  const auto updateRadio = [&] {
    if (config.radio != RadioMode::kRange) return;
    for (std::size_t i = 0; i < robots.size(); ++i)
      antennas_world[i] = robots[i].sim.body.T_world_base() * Vec3d(0, 0, config.antenna_height_m);
    if (!network->model.update(clock.tick(), antennas_world, caster)) return;
    const int groups = connectedGroups(network->model);
    const std::size_t n = robots.size();
    std::size_t up = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        up += network->model.connected(RobotId(i), RobotId(j));
    ++radio_samples;
    links_up_sum += n > 1 ? double(up) / double(n * (n - 1) / 2) : 1.0;
    partitioned_samples += groups > 1;
    result.max_partitions = std::max(result.max_partitions, groups);
  };
  if (network) {
    // The robots find each other (the first discovery turn) before the first step.
    updateRadio();
    network->transport->tick(clock.now_s());
  }
  PatchTrafficMeter patch_traffic(config.measure_whole_patches);
  while (true) {
    const double now = clock.now_s();
    // What was sent during the last step, counted once.
    for (const agent::AgentMessage& m : in_flight) {
      ++result.messages[std::size_t(m.kind)];
      result.message_bytes += m.payload.size();
    }
    if (!network) {
      // In process: everything, to everyone.
      for (const agent::AgentMessage& m : in_flight)
        for (Robot& r : robots) r.agent->onMessage(m);
    } else {
      // Over HOBOSnet: what reached each robot by now.
      updateRadio();
      network->transport->advanceTo(now);
      for (std::size_t i = 0; i < robots.size(); ++i) {
        agent::FleetLink& link = network->agent_links[i];
        for (const net::NetAction& action : network->transport->takeDelivered(i))
          link.receive(action, now);
        std::vector<agent::AgentMessage> received = link.takeReceived();
        // In the order the in-process link hands them (by sender; each sender's in order).
        std::stable_sort(received.begin(), received.end(),
                         [](const agent::AgentMessage& a, const agent::AgentMessage& b) {
                           return a.sender < b.sender;
                         });
        for (const agent::AgentMessage& m : received) robots[i].agent->onMessage(m);
      }
    }
    in_flight.clear();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& r = robots[i];
      r.agent->onOdometry(now, r.sim.odometry.estimate(), r.sim.body.config().floor_z_m);
    }
    if (depth_rate.due(clock.tick())) {
      tbb::parallel_for(std::size_t{0}, robots.size(), [&](std::size_t i) {
        Robot& r = robots[i];
        const Transform T_world_camera =
            sim::toTransform(r.sim.body.pose(), r.sim.body.config().floor_z_m) * T_robot_camera;
        depths[i] = r.sim.camera.render(caster, T_world_camera, clock.tick());
        r.agent->onDepth(now, depths[i], r.sim.camera.intrinsics());
      });
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const Robot& r = robots[i];
        scene.markSeen(depths[i], r.sim.camera.intrinsics(),
                       sim::toTransform(r.sim.body.pose(), r.sim.floorZ()) * T_robot_camera);
      }
    }
    bool all_done = true;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& r = robots[i];
      ExplorerRun& run = result.robots[i];
      const double z = r.sim.body.config().floor_z_m;
      run.true_trajectory.push_back({now, r.sim.body.T_world_base()});
      run.estimated_trajectory.push_back({now, r.sim.odometry.T_world_robot(z)});
      run.planning_trajectory.push_back({now, sim::toTransform(r.agent->pose(), z)});
      const std::size_t views_before = r.agent->nbvLog().size();
      const sim::Velocity command = run.collided ? sim::Velocity{} : r.agent->step(now);
      for (std::size_t k = views_before; k < r.agent->nbvLog().size(); ++k)
        run.nbv_times_s.push_back(r.agent->nbvLog()[k].result.total_time_s);
      for (agent::AgentMessage& m : r.agent->takeOutbox()) {
        patch_traffic.record(*r.agent, m);
        if (network) network->agent_links[i].publish(m, network->transport->node(i));
        in_flight.push_back(std::move(m));
      }
      all_done = all_done && (r.agent->done() || run.collided);
      const sim::StepResult step = r.sim.body.step(dt, command, caster);
      r.sim.odometry.update(step.delta);
      run.distance_m += step.distance_m;
      run.collided = run.collided || step.collided;
    }
    if (network) {
      // The HOBOS paper's state update (general info) to the fleet, then every node's tick:
      // discovery, store-carry-forward, positions, fleet data (on ideal links all of it
      // arrives now, for the next step).
      if (network->state_rate.due(clock.tick()))
        for (std::size_t i = 0; i < robots.size(); ++i) {
          const sim::Pose2d estimate = robots[i].sim.odometry.estimate();
          const Vec3d position(estimate.x_m, estimate.y_m, robots[i].sim.body.config().floor_z_m);
          network->transport->handle(
              i, network->transport->node(i).broadcastState({position, now}, now), now);
        }
      network->transport->tick(now);
    }
    clock.advance();
    if (coverage_rate.due(clock.tick()) || all_done) {
      result.coverage.push_back(coverage(clock.now_s()));
      const CoverageSample& last = result.coverage.back();
      if (progress) progress(last.time_s, config.stop_on_truth ? last.truth : last.grid);
      if ((config.stop_on_truth ? last.truth : last.grid) >= config.stop_coverage) {
        result.stop_time_s = last.time_s;
        result.end_reason = std::string(config.stop_on_truth ? "ground-truth" : "grid") +
                            " coverage reached " +
                            std::to_string(int(std::lround(100.0 * config.stop_coverage))) + "%";
        break;
      }
    }
    if (all_done) {
      result.end_reason = "every robot stopped exploring";
      break;
    }
    if (clock.now_s() >= config.max_time_s) {
      result.end_reason = "time limit reached";
      break;
    }
  }
  result.patches = patch_traffic.traffic();
  if (radio_samples > 0) {
    result.links_up_fraction = links_up_sum / double(radio_samples);
    result.partitioned_fraction = double(partitioned_samples) / double(radio_samples);
  }
  result.sim_time_s = clock.now_s();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    ExplorerRun& run = result.robots[i];
    const agent::ExplorerAgent& a = *robots[i].agent;
    run.done_reason = a.doneReason();
    run.dropped_messages = a.droppedMessages();
    if (network)
      run.network =
          NetworkRun{network->transport->node(i).stats(), network->transport->traffic(i),
                     network->agent_links[i].stats(), network->agent_links[i].versionsWaiting()};
    for (const agent::NbvRecord& r : a.nbvLog())
      (r.result.found ? run.views_planned : run.views_failed)++;
    run.mesh = a.map().mesh();
    run.alignments = a.alignments();
    if (a.config().align_patches)
      for (const auto& [time_s, T_world_robot] : a.correctedTrajectory())
        run.corrected_trajectory.push_back({time_s, T_world_robot});
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    // The merged map: every robot's own patches once, in its colour.
    const agent::ExplorerAgent& a = *robots[i].agent;
    for (const auto& [key, patch] : a.map().privateMap().patches())
      manifold::appendMesh(result.merged_mesh, manifold::worldMesh(*patch));
  }
  result.merged_map = scene.accuracy(result.merged_mesh);
  return result;
}

}  // namespace hobos::mission
