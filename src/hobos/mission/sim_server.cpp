#include "hobos/mission/sim_server.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <optional>

#include "hobos/core/error.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/explore_scene.h"
#include "hobos/net/transport/frame_stream.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::mission {

namespace {

using WallClock = std::chrono::steady_clock;

// One robot process as the server sees it.
struct Client {
  std::optional<net::FrameStream> stream;
  std::uint32_t connections = 0;
  sim::Velocity command;
  bool done = false;
  std::vector<std::uint8_t> explored_bits;  // its grid's explored cells, last sent
};

std::string robotName(std::size_t i) { return "robot " + std::to_string(i); }

}  // namespace

FleetMissionResult runSimServer(const sim::World& world, const FleetConfig& config,
                                const SimServerEvents& events) {
  const ExploreMissionConfig& mission = config.mission;
  std::string error;
  if (!mission.isValid(&error)) throw InputError("invalid exploration mission: " + error);
  const auto log = [&](const std::string& line) {
    if (events.log) events.log(line);
  };
  const auto wall_start = WallClock::now();
  ExploreScene scene(world, mission);
  const std::size_t n = std::size_t(mission.robots);
  std::vector<SimulatedExplorer> robots;
  FleetMissionResult fleet;
  ExploreMissionResult& result = fleet.mission;
  result.world = world.name;
  result.strategy =
      mission.agent.nbv.strategy == explore::ExploreStrategy::kNextBestView ? "nbv" : "nearest";
  result.box_cells = scene.boxCells();
  result.observable_cells = scene.observableCells();
  for (std::size_t i = 0; i < n; ++i) {
    const sim::RobotStart& s = scene.starts()[i];
    robots.push_back(makeSimulatedExplorer(mission, s, int(i)));
    ExplorerRun run;
    run.name = s.name.empty() ? "robot" + std::to_string(i) : s.name;
    run.start = robots.back().body.pose();
    result.robots.push_back(std::move(run));
  }
  const Transform T_robot_camera = robotFromCamera(mission.robot.camera_height_m);
  const std::size_t grid_bytes = (scene.boxCells() + 7) / 8;
  sim::SimClock clock(sim::SimClockConfig{std::int64_t(std::llround(1e9 / mission.control_hz))});
  sim::Rate depth_rate = clock.rate(mission.depth_hz);
  sim::Rate coverage_rate = clock.rate(1.0 / mission.coverage_period_s);

  std::vector<Client> clients(n);
  const auto drop = [&](std::size_t i, const std::string& why) {
    clients[i].stream.reset();
    log(robotName(i) + " lost: " + why);
  };
  const auto welcome = [&](std::size_t i) {
    RobotWelcome w;
    w.world = world.name;
    w.robots = mission.robots;
    w.incarnation = clients[i].connections;
    w.box_world = world.explore_box;
    w.odometry = robots[i].odometry.estimate();
    w.floor_z_m = robots[i].floorZ();
    w.camera_height_m = mission.robot.camera_height_m;
    w.view_height_m = scene.starts().front().position_world.z() + mission.robot.camera_height_m;
    w.intrinsics = robots[i].camera.intrinsics();
    w.step_ns = clock.step_ns();
    return encode(w);
  };
  net::FrameListener listener(config.server_host, config.server_port);
  // Robots that connected (each says hello with its id first), waiting at most timeout_s.
  const auto acceptRobots = [&](double timeout_s) {
    while (std::optional<net::FrameStream> stream = listener.accept(timeout_s)) {
      timeout_s = 0.0;
      const std::string peer = stream->peer();
      try {
        const std::optional<std::vector<std::uint8_t>> hello =
            stream->receive(config.connect_timeout_s);
        if (!hello) throw InputError("said no hello");
        const RobotHello h = decodeHello(*hello, peer);
        if (h.robot >= n)
          throw InputError("robot id " + std::to_string(h.robot) + ", the fleet has " +
                           std::to_string(n) + " robots");
        if (clients[h.robot].stream) throw InputError(robotName(h.robot) + " is connected");
        stream->send(welcome(h.robot));
        clients[h.robot].stream = std::move(stream);
        clients[h.robot].done = false;
        clients[h.robot].command = {};
        log(robotName(h.robot) + " connected from " + peer + " (incarnation " +
            std::to_string(clients[h.robot].connections) + ")");
        ++clients[h.robot].connections;
      } catch (const std::exception& e) {
        log("refused " + peer + ": " + e.what());
      }
    }
  };
  const auto connected = [&] {
    std::size_t count = 0;
    for (const Client& c : clients) count += c.stream.has_value();
    return count;
  };
  log("sim server for world '" + world.name + "' on " + config.server_host + ":" +
      std::to_string(listener.port()) + ", waiting for " + std::to_string(n) + " robots");
  const auto deadline =
      WallClock::now() + std::chrono::duration_cast<WallClock::duration>(
                             std::chrono::duration<double>(config.connect_timeout_s));
  while (connected() < n && WallClock::now() < deadline)
    acceptRobots(std::chrono::duration<double>(deadline - WallClock::now()).count());
  if (connected() < n) {
    std::string missing;
    for (std::size_t i = 0; i < n; ++i)
      if (!clients[i].stream) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    throw InputError("robots " + missing + " did not connect to the sim server on " +
                     config.server_host + ":" + std::to_string(listener.port()) + " within " +
                     std::to_string(int(config.connect_timeout_s)) + " s");
  }

  const double dt = clock.step_s();
  std::vector<std::optional<DepthImage>> depths(n);
  const auto coverage = [&](double time_s) {
    return scene.coverage(time_s, [&](explore::CellId id) {
      for (const Client& c : clients)
        if (!c.explored_bits.empty() && (c.explored_bits[id / 8] >> (id % 8) & 1)) return true;
      return false;
    });
  };
  while (true) {
    const double now = clock.now_s();
    acceptRobots(0.0);
    const bool depth_due = depth_rate.due(clock.tick());
    const bool grid_due = coverage_rate.due(clock.tick() + 1);
    if (depth_due) {
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        depths[i].reset();
        if (!clients[i].stream) return;
        const Transform T_world_camera =
            sim::toTransform(robots[i].body.pose(), robots[i].floorZ()) * T_robot_camera;
        depths[i] = robots[i].camera.render(scene.caster(), T_world_camera, clock.tick());
      });
      for (std::size_t i = 0; i < n; ++i)
        if (depths[i])
          scene.markSeen(
              *depths[i], robots[i].camera.intrinsics(),
              sim::toTransform(robots[i].body.pose(), robots[i].floorZ()) * T_robot_camera);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!clients[i].stream) continue;
      SimStep step;
      step.tick = clock.tick();
      step.time_s = now;
      step.odometry = robots[i].odometry.estimate();
      if (depth_due) step.depth = std::move(depths[i]);
      step.want_grid = grid_due;
      try {
        clients[i].stream->send(encode(step));
      } catch (const net::ConnectionClosed& e) {
        drop(i, e.what());
      }
    }
    bool all_done = true;
    for (std::size_t i = 0; i < n; ++i) {
      Client& c = clients[i];
      ExplorerRun& run = result.robots[i];
      SimulatedExplorer& r = robots[i];
      if (c.stream) {
        try {
          const auto frame = c.stream->receive(config.step_timeout_s);
          if (!frame)
            throw InputError("answered no step for " + std::to_string(int(config.step_timeout_s)) +
                             " s");
          RobotCommand command = decodeCommand(*frame, robotName(i));
          if (command.tick != clock.tick())
            throw InputError("answered step " + std::to_string(command.tick) + " at step " +
                             std::to_string(clock.tick()));
          if (grid_due && command.explored_bits.size() != grid_bytes)
            throw InputError("sent " + std::to_string(command.explored_bits.size()) +
                             " bytes of grid, " + std::to_string(grid_bytes) + " expected");
          c.command = command.command;
          c.done = command.done;
          if (grid_due) c.explored_bits = std::move(command.explored_bits);
          run.planning_trajectory.push_back(
              {now, sim::toTransform(command.planning_pose, r.floorZ())});
        } catch (const std::exception& e) {
          drop(i, e.what());
        }
      }
      const double z = r.floorZ();
      run.true_trajectory.push_back({now, r.body.T_world_base()});
      run.estimated_trajectory.push_back({now, r.odometry.T_world_robot(z)});
      // A robot lost stands still until it connects again.
      const bool moving = c.stream && !run.collided;
      all_done = all_done && (!c.stream || c.done || run.collided);
      const sim::StepResult step =
          r.body.step(dt, moving ? c.command : sim::Velocity{}, scene.caster());
      r.odometry.update(step.delta);
      run.distance_m += step.distance_m;
      run.collided = run.collided || step.collided;
    }
    clock.advance();
    if (coverage_rate.due(clock.tick()) || all_done) {
      result.coverage.push_back(coverage(clock.now_s()));
      const CoverageSample& last = result.coverage.back();
      const double covered = mission.stop_on_truth ? last.truth : last.grid;
      if (events.progress) events.progress(last.time_s, covered);
      if (events.observer) events.observer(result);
      if (covered >= mission.stop_coverage) {
        result.stop_time_s = last.time_s;
        result.end_reason = std::string(mission.stop_on_truth ? "ground-truth" : "grid") +
                            " coverage reached " +
                            std::to_string(int(std::lround(100.0 * mission.stop_coverage))) + "%";
        break;
      }
    }
    if (all_done) {
      result.end_reason =
          connected() == 0 ? "every robot process was lost" : "every robot stopped exploring";
      break;
    }
    if (clock.now_s() >= mission.max_time_s) {
      result.end_reason = "time limit reached";
      break;
    }
  }
  result.sim_time_s = clock.now_s();
  result.radio = RadioMode::kIdeal;  // not simulated: real sockets
  fleet.reports.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    fleet.connections.push_back(clients[i].connections);
    Client& c = clients[i];
    if (!c.stream) continue;
    try {
      SimStep end;
      end.tick = clock.tick();
      end.time_s = clock.now_s();
      end.odometry = robots[i].odometry.estimate();
      end.end = true;
      c.stream->send(encode(end));
      const auto frame = c.stream->receive(config.step_timeout_s);
      if (!frame) throw InputError("sent no report");
      fleet.reports[i] = decodeReport(*frame, robotName(i));
    } catch (const std::exception& e) {
      drop(i, e.what());
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    ExplorerRun& run = result.robots[i];
    if (!fleet.reports[i]) {
      run.done_reason = "its process was lost";
      continue;
    }
    RobotReport& report = *fleet.reports[i];
    run.mesh = std::move(report.map_mesh);
    run.corrected_trajectory = report.corrected_trajectory;
    run.alignments = report.alignments;
    run.nbv_times_s = report.nbv_times_s;
    run.views_planned = report.views_planned;
    run.views_failed = report.views_failed;
    run.done_reason = report.done_reason;
    run.dropped_messages = report.dropped_messages;
    run.network = NetworkRun{report.node, {}, report.link, report.versions_waiting};
    for (std::size_t k = 0; k < 4; ++k) result.messages[k] += report.messages[k];
    result.message_bytes += report.message_bytes;
    result.patches += report.patches;
    manifold::appendMesh(result.merged_mesh, report.own_mesh);
  }
  result.merged_map = scene.accuracy(result.merged_mesh);
  result.wall_time_s = std::chrono::duration<double>(WallClock::now() - wall_start).count();
  return fleet;
}

}  // namespace hobos::mission
