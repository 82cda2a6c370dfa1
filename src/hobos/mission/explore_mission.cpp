#include "hobos/mission/explore_mission.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "hobos/core/error.h"
#include "hobos/explore/cell_status.h"
#include "hobos/explore/grid_merge.h"
#include "hobos/mission/explore_scene.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::mission {

namespace {}  // namespace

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
                                       const ExploreProgress& progress,
                                       const ExploreObserver& observer) {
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
  std::unique_ptr<SimFleetNetwork> network;
  std::vector<agent::FleetLink> agent_links;
  if (config.radio != RadioMode::kInProcess) {
    network = std::make_unique<SimFleetNetwork>(
        SimFleetNetworkConfig{config.radio, config.robots, config.seed, config.radio_model,
                              config.net, config.radio_transport, config.antenna_height_m},
        clock.step_ns());
    for (int i = 0; i < config.robots; ++i) agent_links.emplace_back(RobotId(i));
  }
  const sim::Rate state_rate = clock.rate(1.0 / config.state_period_s);
  const auto updateRadio = [&] {
    std::vector<Transform> bases;
    for (const Robot& r : robots) bases.push_back(r.sim.body.T_world_base());
    network->updateLinks(clock.tick(), bases, caster);
  };
  if (network) {
    // The robots find each other (the first discovery turn) before the first step.
    updateRadio();
    network->transport().tick(clock.now_s());
  }
  PatchTrafficMeter patch_traffic(config.measure_whole_patches);
  // The fleet's coverage now, and each robot's own grid and traffic.
  const auto sampleCoverage = [&] {
    result.coverage.push_back(coverage(clock.now_s()));
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const explore::ExplorationGrid& grid = robots[i].agent->grid();
      RobotSample sample{clock.now_s(), double(grid.numExplored()) / double(grid.numCells())};
      if (network) {
        sample.bytes_sent = network->transport().node(i).stats().bytes_sent;
        sample.bytes_received = network->transport().traffic(i).bytes_received;
      }
      result.robots[i].samples.push_back(sample);
    }
  };
  if (observer) observer(result);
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
      network->transport().advanceTo(now);
      for (std::size_t i = 0; i < robots.size(); ++i) {
        agent::FleetLink& link = agent_links[i];
        for (const net::NetAction& action : network->transport().takeDelivered(i))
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
        if (network) agent_links[i].publish(m, network->transport().node(i));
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
      if (state_rate.due(clock.tick()))
        for (std::size_t i = 0; i < robots.size(); ++i) {
          const sim::Pose2d estimate = robots[i].sim.odometry.estimate();
          const Vec3d position(estimate.x_m, estimate.y_m, robots[i].sim.body.config().floor_z_m);
          network->transport().handle(
              i, network->transport().node(i).broadcastState({position, now}, now), now);
        }
      network->transport().tick(now);
    }
    clock.advance();
    if (coverage_rate.due(clock.tick()) || all_done) {
      sampleCoverage();
      const CoverageSample& last = result.coverage.back();
      if (progress) progress(last.time_s, config.stop_on_truth ? last.truth : last.grid);
      if (observer) observer(result);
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
      // The coverage and traffic at the end, when the last sample was earlier.
      if (result.coverage.empty() || result.coverage.back().time_s < clock.now_s()) {
        sampleCoverage();
        if (observer) observer(result);
      }
      break;
    }
  }
  result.patches = patch_traffic.traffic();
  // The fleet's frontier: the border cells of the union of the robots' grids.
  explore::ExplorationGrid fleet_grid = robots.front().agent->grid();
  for (std::size_t i = 1; i < robots.size(); ++i)
    explore::mergeGrid(fleet_grid, robots[i].agent->grid());
  result.grid_cell_m = fleet_grid.cellSize();
  for (const explore::CellId id : fleet_grid.borderCells())
    result.frontier_world.push_back(fleet_grid.centerOf(fleet_grid.cellAt(id)));
  if (network) {
    result.links_up_fraction = network->linkStats().links_up_fraction;
    result.partitioned_fraction = network->linkStats().partitioned_fraction;
    result.max_partitions = network->linkStats().max_partitions;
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
          NetworkRun{network->transport().node(i).stats(), network->transport().traffic(i),
                     agent_links[i].stats(), agent_links[i].versionsWaiting()};
    for (const agent::NbvRecord& r : a.nbvLog()) {
      (r.result.found ? run.views_planned : run.views_failed)++;
      if (r.result.found)
        run.planned_views.push_back(
            {r.time_s, r.result.view.position_world, r.result.view.yaw_rad, r.result.view.score});
    }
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
