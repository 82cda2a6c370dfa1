#include "hobos/mission/sim_mission.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "hobos/align/trajectory_correction.h"
#include "hobos/core/error.h"
#include "hobos/io/world_file.h"
#include "hobos/manifold/patch_update.h"
#include "hobos/mission/explore_outputs.h"
#include "hobos/sim/mesh_distance.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::mission {
namespace {

Vec3i cellOf(const Vec3d& p, double cell_m) { return (p / cell_m).array().floor().cast<int>(); }

std::uint64_t cellKey(const Vec3i& cell) {
  const auto c = [](int v) { return std::uint64_t(v + (1 << 20)) & 0x1FFFFF; };
  return (c(cell.x()) << 42) | (c(cell.y()) << 21) | c(cell.z());
}

std::string describe(const Eigen::Vector2d& p) {
  char text[64];
  std::snprintf(text, sizeof(text), "(%.2f, %.2f)", p.x(), p.y());
  return text;
}

// Refuses a route segment that the robot's body cannot drive along.
void checkRoute(const sim::Route& route, const sim::DiffDriveConfig& robot,
                const sim::RayCaster& caster, const sim::WorldMesh& mesh) {
  const auto& w = route.waypoints_world;
  const std::size_t segments = route.closed ? w.size() : w.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d a = w[i], b = w[(i + 1) % w.size()];
    const Eigen::Vector2d along = (b - a).normalized(), side(-along.y(), along.x());
    for (const double offset : {-robot.footprint_radius_m, 0.0, robot.footprint_radius_m})
      for (const double h :
           {robot.min_check_height_m, 0.5 * robot.body_height_m, robot.body_height_m}) {
        const Vec3d from((a + offset * side).x(), (a + offset * side).y(), robot.floor_z_m + h);
        const Vec3d to((b + offset * side).x(), (b + offset * side).y(), robot.floor_z_m + h);
        const double length = (to - from).norm();
        if (length <= 0.0) continue;
        if (const auto hit = caster.castRay(from, (to - from) / length, length)) {
          const std::uint32_t surface = mesh.surface_ids[hit->triangle];
          throw InputError("route '" + route.name + "' segment " + std::to_string(i + 1) +
                           " from " + describe(a) + " to " + describe(b) + " runs into '" +
                           mesh.surface_names[surface] + "'");
        }
      }
  }
}

}  // namespace

Transform robotFromCamera(double height_m) {
  Transform T = Transform::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Vec3d(0, 0, height_m);
  return T;
}

std::vector<std::pair<double, Transform>> timedPoses(const std::vector<StampedPose>& poses) {
  std::vector<std::pair<double, Transform>> out;
  out.reserve(poses.size());
  for (const StampedPose& p : poses) out.emplace_back(p.time_s, p.T_world_robot);
  return out;
}

std::vector<Vec3d> positionsOf(const std::vector<StampedPose>& poses) {
  std::vector<Vec3d> out;
  out.reserve(poses.size());
  for (const StampedPose& p : poses) out.push_back(p.T_world_robot.translation());
  return out;
}

bool SimMissionConfig::isValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (robots < 1) return fail("at least one robot");
  if (laps < 1) return fail("at least one lap");
  if (!(depth_hz > 0.0) || !(control_hz >= depth_hz)) return fail("rates: 0 < depth <= control");
  std::string inner;
  if (!camera.isValid(&inner)) return fail("camera: " + inner);
  if (!robot.isValid(&inner)) return fail("robot: " + inner);
  if (!odometry.isValid(&inner)) return fail("odometry: " + inner);
  if (!map.isValid(&inner)) return fail("map: " + inner);
  if (align_patches && !alignment.isValid(&inner)) return fail("alignment: " + inner);
  if (align_apply_after_frames < 0) return fail("align_apply_after_frames must be >= 0");
  if (!landmark_sensor.isValid(&inner)) return fail(inner);
  return true;
}

MapAccuracy mapAccuracy(const TriangleMesh& mesh, const sim::WorldMesh& world,
                        const std::vector<Vec3d>& seen_surface_world, double threshold_m) {
  MapAccuracy out;
  out.vertices = mesh.vertices.size();
  out.seen_points = seen_surface_world.size();
  if (!mesh.vertices.empty()) {
    const sim::MeshDistance distance(world);
    std::vector<double> errors;
    errors.reserve(mesh.vertices.size());
    for (const Vec3f& v : mesh.vertices)
      if (const auto c = distance.closest(v.cast<double>())) errors.push_back(c->distance_m);
    if (!errors.empty()) {
      double sum = 0.0;
      for (double e : errors) sum += e;
      out.mean_error_m = sum / double(errors.size());
      std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
      out.median_error_m = errors[errors.size() / 2];
    }
  }
  // Completeness: seen surface samples with a mesh vertex within the threshold, found
  // through a hash of the vertices in cells of the threshold's size.
  // Cells a little larger than the threshold, so that a vertex within it is in one of the
  // 27 cells around the sample's whatever the rounding.
  const double cell_m = threshold_m * 1.001;
  std::unordered_map<std::uint64_t, std::vector<Vec3f>> cells;
  for (const Vec3f& v : mesh.vertices)
    cells[cellKey(cellOf(v.cast<double>(), cell_m))].push_back(v);
  std::size_t near = 0;
  for (const Vec3d& p : seen_surface_world) {
    bool found = false;
    for (int dz = -1; dz <= 1 && !found; ++dz)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dx = -1; dx <= 1 && !found; ++dx) {
          const auto it = cells.find(cellKey(cellOf(p, cell_m) + Vec3i(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (const Vec3f& v : it->second)
            if ((v.cast<double>() - p).norm() <= threshold_m) found = true;
        }
    near += found;
  }
  out.completeness = seen_surface_world.empty() ? 0.0 : double(near) / double(out.seen_points);
  return out;
}

std::vector<std::size_t> nearestInTime(const std::vector<StampedPose>& reference,
                                       const std::vector<StampedPose>& poses) {
  std::vector<std::size_t> nearest;
  if (reference.empty()) return nearest;
  std::size_t j = 0;
  for (const StampedPose& p : poses) {
    while (j + 1 < reference.size() &&
           std::abs(reference[j + 1].time_s - p.time_s) <= std::abs(reference[j].time_s - p.time_s))
      ++j;
    nearest.push_back(j);
  }
  return nearest;
}

TrajectoryError trajectoryError(const std::vector<StampedPose>& truth,
                                const std::vector<StampedPose>& estimate) {
  TrajectoryError out;
  if (truth.empty() || estimate.empty()) return out;
  const std::vector<std::size_t> nearest = nearestInTime(truth, estimate);
  double sum2 = 0.0, error = 0.0;
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    error = (truth[nearest[k]].T_world_robot.translation() -
             estimate[k].T_world_robot.translation()).norm();
    sum2 += error * error;
  }
  for (std::size_t i = 1; i <= nearest.back(); ++i)
    out.length_m +=
        (truth[i].T_world_robot.translation() - truth[i - 1].T_world_robot.translation()).norm();
  out.rmse_m = std::sqrt(sum2 / double(estimate.size()));
  out.final_error_m = error;
  return out;
}

AlignmentSummary summarizeAlignments(const std::vector<align::AlignmentRecord>& records) {
  AlignmentSummary out;
  std::vector<double> times, map_times;
  for (const align::AlignmentRecord& r : records) {
    ++out.patches;
    switch (r.outcome) {
      case align::AlignmentOutcome::kNoReference:
        ++out.no_reference;
        break;
      case align::AlignmentOutcome::kIcpFailed:
        ++out.icp_failed;
        break;
      case align::AlignmentOutcome::kRejected:
        ++out.rejected;
        break;
      case align::AlignmentOutcome::kCorrected:
        ++out.corrected;
        break;
      case align::AlignmentOutcome::kFused:
        ++out.fused;
        break;
    }
    times.push_back(r.compute_time_s);
    map_times.push_back(r.map_thread_time_s);
  }
  std::tie(out.median_time_s, out.max_time_s) = medianAndMax(std::move(times));
  std::tie(out.median_map_thread_s, out.max_map_thread_s) = medianAndMax(std::move(map_times));
  return out;
}

SimMissionResult runSimMission(const sim::World& world, const SimMissionConfig& config,
                               const MissionProgress& progress) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("invalid mission: " + error);
  const auto route_it = std::find_if(world.routes.begin(), world.routes.end(),
                                     [&](const sim::Route& r) { return r.name == config.route; });
  if (config.start_in_own_frames && world.landmarks.empty())
    throw InputError("world '" + world.name +
                     "' has no landmark: robots in their own frames could never co-localize");
  if (route_it == world.routes.end())
    throw InputError("world '" + world.name + "' has no route '" + config.route +
                     "'; give waypoints in a world file");
  if (int(world.robot_starts.size()) < config.robots)
    throw InputError("world '" + world.name + "' has " + std::to_string(world.robot_starts.size()) +
                     " robot starts, " + std::to_string(config.robots) + " robots asked for");

  const auto wall_start = std::chrono::steady_clock::now();
  const sim::WorldMesh seen_world = sim::meshWithObjects(world);  // with the objects to find
  const sim::RayCaster caster(seen_world);
  checkRoute(*route_it, config.robot, caster, seen_world);

  struct Robot {
    sim::DiffDriveRobot body;
    sim::DriftingOdometry odometry;
    RouteFollower follower;
  };
  SimMissionResult result;
  result.world = world.name;
  std::vector<Robot> robots;
  std::vector<std::unique_ptr<align::AlignWorker>> aligners;
  std::vector<std::vector<PatchKey>> patch_of_pose(std::size_t(config.robots));
  std::vector<PatchKey> current_patch(std::size_t(config.robots));
  // Patches whose alignment is done (or all terminated ones, without alignment): those that
  // may be sent.
  std::vector<std::set<PatchKey>> settled(std::size_t(config.robots));
  // The depth frame at which each patch in a robot's aligner ended, oldest first.
  std::vector<std::deque<int>> submitted_at(std::size_t(config.robots));
  auto settle = [&](std::size_t i, align::AlignmentRecord record) {
    if (!submitted_at[i].empty()) submitted_at[i].pop_front();
    settled[i].insert(record.candidate);
    result.robots[i].alignments.push_back(std::move(record));
  };
  for (int i = 0; i < config.robots; ++i) {
    const sim::RobotStart& s = world.robot_starts[std::size_t(i)];
    const sim::Pose2d start{s.position_world.x(), s.position_world.y(), s.yaw_rad};
    sim::DiffDriveConfig body = config.robot;
    body.floor_z_m = s.position_world.z();
    robots.push_back(
        Robot{sim::DiffDriveRobot(body, start),
              sim::DriftingOdometry(config.odometry, config.seed * 1000 + i,
                                    config.start_in_own_frames ? sim::Pose2d{} : start),
              RouteFollower(*route_it, config.laps, start, config.follower)});
    if (const std::string problem =
            io::robotStartProblem(caster, seen_world, s, config.robot.footprint_radius_m);
        !problem.empty())
      throw InputError(problem);
    RobotRun run;
    run.name = s.name.empty() ? "robot" + std::to_string(i) : s.name;
    run.map = std::make_unique<manifold::ManifoldMap>(RobotId(i), config.map);
    result.robots.push_back(std::move(run));
    if (config.align_patches)
      aligners.push_back(std::make_unique<align::AlignWorker>(config.alignment, config.align_mode));
    current_patch[std::size_t(i)] = PatchKey{RobotId(i), 0};
    if (!config.start_in_own_frames) result.robots.back().colocalized_at_s = 0.0;
  }

  std::vector<sim::DepthCamera> cameras;  // each robot's, with its own noise seed
  for (std::size_t i = 0; i < robots.size(); ++i) {
    sim::DepthCameraConfig camera_config = config.camera;
    camera_config.seed = config.seed * 7919 + i;
    cameras.emplace_back(camera_config);
  }
  std::vector<std::vector<SavedFrame>> saved(robots.size());
  const sim::ColorCamera color_camera(sim::ColorCameraConfig{});
  const Transform T_robot_camera = robotFromCamera();
  sim::SimClock clock(sim::SimClockConfig{std::int64_t(std::llround(1e9 / config.control_hz))});
  sim::Rate depth_rate = clock.rate(config.depth_hz);
  const double dt = clock.step_s();
  std::vector<std::unordered_set<std::uint64_t>> seen_cells(robots.size());
  double total_length = 0.0, travelled_m = 0.0;
  for (const Robot& r : robots) total_length += r.follower.lengthM();

  // Joins robot i to the common frame when its camera sees a landmark: the measured camera
  // pose in the common frame against its estimate in the robot's own frame gives
  // T_common_own, by which the map and the trajectory so far are re-expressed.
  auto colocalize = [&](std::size_t i, const Transform& T_world_camera_true,
                        const Transform& T_own_camera) {
    RobotRun& run = result.robots[i];
    for (std::size_t k = 0; k < world.landmarks.size(); ++k) {
      const std::optional<Transform> T_camera_landmark = sim::observeLandmark(
          caster, T_world_camera_true, world.landmarks[k], config.landmark_sensor,
          config.seed * 131 + i, std::uint64_t(run.depth_frames) * 64 + k);
      if (!T_camera_landmark) continue;
      const Transform T_world_own = world.landmarks[k].T_world_landmark *
                                    T_camera_landmark->inverse() * T_own_camera.inverse();
      if (aligners.empty()) {
        run.map->privateMap().changeFrame(T_world_own);
      } else {
        for (align::AlignmentRecord& r : aligners[i]->changeFrame(*run.map, T_world_own))
          settle(i, std::move(r));
      }
      for (StampedPose& pose : run.estimated_trajectory)
        pose.T_world_robot = T_world_own * pose.T_world_robot;
      for (align::AlignmentRecord& r : run.alignments) {  // their poses too
        r.T_world_patch_before = T_world_own * r.T_world_patch_before;
        r.T_world_patch_after = T_world_own * r.T_world_patch_after;
      }
      run.T_world_odometry = T_world_own;
      run.colocalized_at_s = clock.now_s();
      return;
    }
  };
  // What robot i sent robot j of each patch: its generation and pose then.
  std::map<std::tuple<std::size_t, std::size_t, PatchKey>, std::pair<std::uint64_t, Transform>>
      sent;
  auto sharePatches = [&] {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (!result.robots[i].colocalized_at_s) continue;
      for (std::size_t j = 0; j < robots.size(); ++j) {
        if (j == i || !result.robots[j].colocalized_at_s) continue;
        for (const PatchKey& key : settled[i]) {
          const manifold::Patch* patch = result.robots[i].map->privateMap().find(key);
          auto it = sent.find({i, j, key});
          if (patch == nullptr) {  // fused into another since it was sent
            if (it != sent.end()) result.robots[j].map->publicMap().erase(key);
            continue;
          }
          const std::uint64_t since = it == sent.end() ? 0 : it->second.first;
          if (it != sent.end() && since == patch->tsdf.generation() &&
              it->second.second.matrix() == patch->T_world_patch.matrix())
            continue;
          result.robots[j].map->publicMap().apply(manifold::decodePatchUpdate(
              manifold::encodePatchUpdate(manifold::makePatchUpdate(*patch, since))));
          sent[{i, j, key}] = {patch->tsdf.generation(), patch->T_world_patch};
        }
      }
    }
  };

  while (clock.now_s() < config.max_time_s) {
    bool all_done = true;
    // Sensing and mapping: each robot on its own, in parallel.
    if (depth_rate.due(clock.tick()))
      tbb::parallel_for(std::size_t{0}, robots.size(), [&](std::size_t i) {
        Robot& robot = robots[i];
        RobotRun& run = result.robots[i];
        const double z = robot.body.config().floor_z_m;
        const sim::DepthCamera& camera = cameras[i];
        const Transform T_world_camera =
            robot.body.T_world_mount(robot.body.config().camera_height_m) * T_robot_camera;
        const DepthImage depth =
            camera.render(caster, T_world_camera, std::uint64_t(run.depth_frames));
        const Transform T_mount_camera =
            Transform(Eigen::Translation3d(0, 0, robot.body.config().camera_height_m)) *
            T_robot_camera;
        if (!run.colocalized_at_s)
          colocalize(i, T_world_camera, robot.odometry.T_world_robot(z) * T_mount_camera);
        const Transform T_world_camera_estimated =
            config.map_with_true_poses
                ? T_world_camera
                : run.T_world_odometry * robot.odometry.T_world_robot(z) * T_mount_camera;
        const manifold::FrameResult frame = run.map->privateMap().integrate(manifold::DepthFrame{
            depth, camera.intrinsics(), T_world_camera_estimated, clock.now_s()});
        current_patch[i] = frame.patch;
        if (!aligners.empty()) {
          if (frame.terminated) {
            aligners[i]->submit(frame.terminated->key);
            submitted_at[i].push_back(run.depth_frames);
          }
          const int delay = config.align_apply_after_frames;
          std::size_t due = 0;
          while (due < submitted_at[i].size() && run.depth_frames >= submitted_at[i][due] + delay)
            ++due;
          for (align::AlignmentRecord& r :
               delay == 0 ? aligners[i]->poll(*run.map) : aligners[i]->finish(*run.map, due))
            settle(i, std::move(r));
        } else if (frame.terminated) {
          settled[i].insert(frame.terminated->key);
        }
        // What the camera saw of the world (every 6th pixel), in cells of the completeness
        // threshold.
        const PinholeIntrinsics& K = camera.intrinsics();
        for (int v = 0; v < depth.height_px; v += 6)
          for (int u = 0; u < depth.width_px; u += 6) {
            const float d = depth.at(u, v);
            if (d <= 0.0f) continue;
            const Vec3d p =
                T_world_camera * Vec3d((u - K.cx_px) / K.fx_px * d, (v - K.cy_px) / K.fy_px * d, d);
            if (seen_cells[i].insert(cellKey(cellOf(p, config.completeness_threshold_m))).second)
              run.seen_surface_world.push_back(p);
          }
        if (std::find(config.saved_frames.begin(), config.saved_frames.end(), run.depth_frames) !=
            config.saved_frames.end())
          saved[i].push_back({int(i), run.depth_frames, depth,
                              color_camera.render(caster, T_world_camera, std::uint64_t(i))});
        ++run.depth_frames;
      });
    if (config.share_patches) sharePatches();
    // Motion, in robot order.
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& robot = robots[i];
      RobotRun& run = result.robots[i];
      const double z = robot.body.config().floor_z_m;
      run.true_trajectory.push_back({clock.now_s(), robot.body.T_world_base()});
      run.estimated_trajectory.push_back(
          {clock.now_s(), run.T_world_odometry * robot.odometry.T_world_robot(z)});
      patch_of_pose[i].push_back(current_patch[i]);
      const auto command = robot.follower.command(robot.body.pose());
      if (!command || run.collided) {
        run.finished = !run.collided;
        continue;
      }
      all_done = false;
      const sim::StepResult step = robot.body.step(dt, *command, caster);
      robot.odometry.update(step.delta);
      if (step.collided) run.collided = true;
      travelled_m += step.distance_m;
    }
    clock.advance();
    if (progress && clock.tick() % 20 == 0)
      progress(clock.now_s(), total_length > 0.0 ? std::min(1.0, travelled_m / total_length) : 1.0);
    if (all_done) break;
  }
  result.sim_time_s = clock.now_s();
  const auto metrics_start = std::chrono::steady_clock::now();
  result.wall_time_s = std::chrono::duration<double>(metrics_start - wall_start).count();
  for (auto& frames : saved)
    for (SavedFrame& frame : frames) result.saved.push_back(std::move(frame));

  std::vector<Vec3d> all_seen;
  // The last patches: ended, aligned and sent, so that nothing mapped is lost.
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    RobotRun& run = result.robots[i];
    const std::optional<manifold::TerminatedPatch> last = run.map->privateMap().terminateActive();
    if (aligners.empty()) {
      if (last) settled[i].insert(last->key);
      continue;
    }
    if (last) aligners[i]->submit(last->key);
    for (align::AlignmentRecord& r : aligners[i]->drain(*run.map)) settle(i, std::move(r));
  }
  if (config.share_patches) sharePatches();
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    RobotRun& run = result.robots[i];
    if (!aligners.empty()) {
      const align::PatchCorrections& corrections = aligners[i]->corrections();
      for (std::size_t k = 0; k < run.estimated_trajectory.size(); ++k) {
        const StampedPose& pose = run.estimated_trajectory[k];
        run.corrected_trajectory.push_back(
            {pose.time_s,
             corrections.of(patch_of_pose[i][k], aligners[i]->T_corr()) * pose.T_world_robot});
      }
      run.corrected = trajectoryError(run.true_trajectory, run.corrected_trajectory);
    }
    run.mesh = {};  // its own patches (the public ones are the others')
    for (const auto& [key, patch] : run.map->privateMap().patches())
      manifold::appendMesh(run.mesh, manifold::worldMesh(*patch));
    run.trajectory = trajectoryError(run.true_trajectory, run.estimated_trajectory);
    run.accuracy =
        mapAccuracy(run.mesh, seen_world, run.seen_surface_world, config.completeness_threshold_m);
    manifold::appendMesh(result.merged_mesh, run.mesh);
    all_seen.insert(all_seen.end(), run.seen_surface_world.begin(), run.seen_surface_world.end());
  }
  result.merged_accuracy =
      mapAccuracy(result.merged_mesh, seen_world, all_seen, config.completeness_threshold_m);
  result.metrics_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - metrics_start).count();
  return result;
}

}  // namespace hobos::mission
