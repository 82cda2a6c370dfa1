#include "hobos/mission/explore_mission.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "hobos/core/error.h"
#include "hobos/explore/cell_status.h"
#include "hobos/explore/sensor_marking.h"
#include "hobos/io/world_file.h"
#include "hobos/manifold/patch_update.h"
#include "hobos/sim/counter_rng.h"
#include "hobos/sim/mesh_distance.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::mission {

namespace {

// Whether a point is inside a solid: behind the closest triangle (the mesh's outward
// winding; exact for the boxes of generated worlds, whose rooms wind inwards).
bool insideSolid(const sim::MeshDistance& distance, const sim::WorldMesh& mesh, const Vec3d& p) {
  const std::optional<sim::ClosestPoint> q = distance.closest(p);
  if (!q || q->distance_m <= 0.0) return false;
  const auto& t = mesh.triangles[q->triangle];
  const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
              c = mesh.vertices[t[2]].cast<double>();
  return (p - q->point_world).dot((b - a).cross(c - a)) < 0.0;
}

// Cells whose centre is inside a solid: never observable.
std::vector<char> solidCells(const explore::ExplorationGrid& grid, const sim::WorldMesh& mesh,
                             const sim::MeshDistance& distance) {
  std::vector<char> solid(grid.numCells(), 0);
  tbb::parallel_for(std::size_t{0}, grid.numCells(), [&](std::size_t id) {
    solid[id] = insideSolid(distance, mesh, grid.centerOf(grid.cellAt(explore::CellId(id))));
  });
  return solid;
}

std::vector<sim::RobotStart> randomStarts(const sim::World& world, const sim::RayCaster& caster,
                                          const sim::WorldMesh& mesh,
                                          const sim::MeshDistance& distance, int count,
                                          double radius_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Aabb& box = world.explore_box;
  std::uniform_real_distribution<double> ux(box.min.x() + 0.5, box.max.x() - 0.5);
  std::uniform_real_distribution<double> uy(box.min.y() + 0.5, box.max.y() - 0.5);
  std::uniform_real_distribution<double> uyaw(-M_PI, M_PI);
  std::vector<sim::RobotStart> starts;
  for (int tries = 0; tries < 100000 && int(starts.size()) < count; ++tries) {
    sim::RobotStart s;
    s.name = "robot" + std::to_string(starts.size());
    s.position_world = Vec3d(
        ux(rng), uy(rng),
        world.robot_starts.empty() ? box.min.z() : world.robot_starts.front().position_world.z());
    s.yaw_rad = uyaw(rng);
    if (!io::robotStartProblem(caster, mesh, s, radius_m + 0.3).empty()) continue;
    bool in_solid = false;  // e.g. inside a car made of several boxes
    for (const double h : {0.1, 0.3, 0.45})
      in_solid = in_solid || insideSolid(distance, mesh, s.position_world + Vec3d(0, 0, h));
    if (in_solid) continue;
    bool apart = true;
    for (const auto& o : starts) apart &= (o.position_world - s.position_world).norm() > 1.5;
    if (apart) starts.push_back(s);
  }
  if (int(starts.size()) < count)
    throw InputError("world '" + world.name + "': could not place " + std::to_string(count) +
                     " robots at random free starts in the box");
  return starts;
}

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
  const Aabb& box = world.explore_box;
  if (box.empty()) throw InputError("world '" + world.name + "' has no box to explore");
  const auto wall_start = std::chrono::steady_clock::now();
  const sim::WorldMesh seen_world = sim::meshWithObjects(world);
  const sim::RayCaster caster(seen_world);
  const sim::MeshDistance distance(seen_world);

  std::vector<sim::RobotStart> starts;
  if (config.random_starts) {
    starts = randomStarts(world, caster, seen_world, distance, config.robots,
                          config.robot.footprint_radius_m, config.seed);
  } else {
    if (int(world.robot_starts.size()) < config.robots)
      throw InputError("world '" + world.name + "' has " +
                       std::to_string(world.robot_starts.size()) + " robot starts, " +
                       std::to_string(config.robots) + " robots asked for");
    starts.assign(world.robot_starts.begin(), world.robot_starts.begin() + config.robots);
  }
  for (const sim::RobotStart& s : starts) {
    if (!box.contains(s.position_world))
      throw InputError("robot '" + s.name + "' starts outside the box to explore");
    if (const std::string problem =
            io::robotStartProblem(caster, seen_world, s, config.robot.footprint_radius_m);
        !problem.empty())
      throw InputError(problem);
  }

  struct Robot {
    sim::DiffDriveRobot body;
    sim::DriftingOdometry odometry;
    sim::DepthCamera camera;
    std::unique_ptr<agent::ExplorerAgent> agent;
  };
  const Transform T_robot_camera = robotFromCamera(config.robot.camera_height_m);
  agent::ExplorerAgentConfig agent_config = config.agent;
  agent_config.nbv.view_height_m = starts.front().position_world.z() + config.robot.camera_height_m;
  ExploreMissionResult result;
  result.world = world.name;
  result.strategy =
      config.agent.nbv.strategy == explore::ExploreStrategy::kNextBestView ? "nbv" : "nearest";
  std::vector<Robot> robots;
  for (int i = 0; i < config.robots; ++i) {
    const sim::RobotStart& s = starts[std::size_t(i)];
    const sim::Pose2d start{s.position_world.x(), s.position_world.y(), s.yaw_rad};
    sim::DiffDriveConfig body = config.robot;
    body.floor_z_m = s.position_world.z();
    sim::DepthCameraConfig camera = config.camera;
    camera.seed = config.seed * 7919 + std::uint64_t(i);
    robots.push_back(Robot{
        sim::DiffDriveRobot(body, start),
        sim::DriftingOdometry(
            config.map_with_true_poses ? sim::OdometryConfig::exact() : config.odometry,
            config.seed * 1000 + std::uint64_t(i), start),
        sim::DepthCamera(camera),
        std::make_unique<agent::ExplorerAgent>(RobotId(i), box, T_robot_camera, agent_config)});
    ExplorerRun run;
    run.name = s.name.empty() ? "robot" + std::to_string(i) : s.name;
    run.start = start;
    result.robots.push_back(std::move(run));
  }

  // Ground truth: the cells the cameras really saw (true poses), of the observable ones.
  explore::ExplorationGrid truth(robots.front().agent->grid().config());
  const std::vector<char> solid = solidCells(truth, seen_world, distance);
  result.box_cells = truth.numCells();
  result.observable_cells =
      result.box_cells - std::size_t(std::count(solid.begin(), solid.end(), 1));
  const auto coverage = [&](double time_s) {
    CoverageSample s;
    s.time_s = time_s;
    std::size_t explored = 0, seen = 0;
    for (std::size_t id = 0; id < truth.numCells(); ++id) {
      bool any = false;
      for (const Robot& r : robots)
        any = any || (r.agent->grid().status(explore::CellId(id)) & explore::kExploredBit);
      explored += any;
      seen += !solid[id] && truth.isExplored(truth.cellAt(explore::CellId(id)));
    }
    s.grid = double(explored) / double(result.box_cells);
    s.truth = result.observable_cells ? double(seen) / double(result.observable_cells) : 0.0;
    return s;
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
      antennas_world[i] = robots[i].body.T_world_base() * Vec3d(0, 0, config.antenna_height_m);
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
  std::set<PatchKey> patches_sent;
  const auto recordPatchUpdate = [&](const agent::ExplorerAgent& a, const agent::AgentMessage& m) {
    PatchTraffic& traffic = result.patches;
    ++traffic.updates;
    traffic.update_bytes += m.payload.size();
    const PatchKey key = manifold::decodePatchUpdateKey(m.payload, "own patch update");
    const bool later = !patches_sent.insert(key).second;
    if (!later) ++traffic.patches;
    const manifold::Patch* patch = a.map().privateMap().find(key);
    if (patch == nullptr) return;
    // A block: its index (3 x i32) and its voxels (f32 distance, f32 weight), as the codec
    // writes them before compression (tsdf/delta_codec.h).
    const std::size_t raw_bytes =
        patch->tsdf.numBlocks() *
        (3 * sizeof(std::int32_t) + tsdf::kVoxelsPerBlock * 2 * sizeof(float));
    const std::size_t whole_bytes =
        config.measure_whole_patches
            ? manifold::encodePatchUpdate(manifold::makePatchUpdate(*patch, 0)).size()
            : 0;
    traffic.raw_bytes += raw_bytes;
    traffic.whole_bytes += whole_bytes;
    if (later) {
      ++traffic.later_updates;
      traffic.later_update_bytes += m.payload.size();
      traffic.later_raw_bytes += raw_bytes;
      traffic.later_whole_bytes += whole_bytes;
    }
  };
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
      r.agent->onOdometry(now, r.odometry.estimate(), r.body.config().floor_z_m);
    }
    if (depth_rate.due(clock.tick())) {
      tbb::parallel_for(std::size_t{0}, robots.size(), [&](std::size_t i) {
        Robot& r = robots[i];
        const Transform T_world_camera =
            sim::toTransform(r.body.pose(), r.body.config().floor_z_m) * T_robot_camera;
        depths[i] = r.camera.render(caster, T_world_camera, clock.tick());
        r.agent->onDepth(now, depths[i], r.camera.intrinsics());
      });
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const Robot& r = robots[i];
        explore::markVisible(
            truth, depths[i], r.camera.intrinsics(),
            sim::toTransform(r.body.pose(), r.body.config().floor_z_m) * T_robot_camera,
            config.agent.visible);
      }
    }
    bool all_done = true;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& r = robots[i];
      ExplorerRun& run = result.robots[i];
      const double z = r.body.config().floor_z_m;
      run.true_trajectory.push_back({now, r.body.T_world_base()});
      run.estimated_trajectory.push_back({now, r.odometry.T_world_robot(z)});
      run.planning_trajectory.push_back({now, sim::toTransform(r.agent->pose(), z)});
      const std::size_t views_before = r.agent->nbvLog().size();
      const sim::Velocity command = run.collided ? sim::Velocity{} : r.agent->step(now);
      for (std::size_t k = views_before; k < r.agent->nbvLog().size(); ++k)
        run.nbv_times_s.push_back(r.agent->nbvLog()[k].result.total_time_s);
      for (agent::AgentMessage& m : r.agent->takeOutbox()) {
        if (m.kind == agent::MessageKind::kPatch) recordPatchUpdate(*r.agent, m);
        if (network) network->agent_links[i].publish(m, network->transport->node(i));
        in_flight.push_back(std::move(m));
      }
      all_done = all_done && (r.agent->done() || run.collided);
      const sim::StepResult step = r.body.step(dt, command, caster);
      r.odometry.update(step.delta);
      run.distance_m += step.distance_m;
      run.collided = run.collided || step.collided;
    }
    if (network) {
      // The HOBOS paper's state update (general info) to the fleet, then every node's tick:
      // discovery, store-carry-forward, positions, fleet data (on ideal links all of it
      // arrives now, for the next step).
      if (network->state_rate.due(clock.tick()))
        for (std::size_t i = 0; i < robots.size(); ++i) {
          const sim::Pose2d estimate = robots[i].odometry.estimate();
          const Vec3d position(estimate.x_m, estimate.y_m, robots[i].body.config().floor_z_m);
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
  result.merged_map = mapAccuracy(result.merged_mesh, seen_world, {}, 0.0);
  return result;
}

}  // namespace hobos::mission
