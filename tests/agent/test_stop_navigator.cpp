// The scavenger robot's navigation: from stop to stop with D* Lite on the floor plan, round an
// obstacle the plan does not show (sensed by its infrared pair, in the simulator), looking
// round at each stop, never touching anything; round one its sensors miss, by its bumper.

#include <gtest/gtest.h>

#include "hobos/agent/stop_navigator.h"
#include "hobos/core/error.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/moving_people.h"
#include "hobos/sim/proximity_sensors.h"
#include "hobos/sim/ray_caster.h"
#include "support/room_plan.h"

namespace hobos::agent {
namespace {

using test::roomPlan;

struct DriveResult {
  std::vector<StopRecord> stops;  // those done with
  std::size_t reached = 0, skipped = 0, sensed = 0, replans = 0;
  std::size_t bumps = 0;
  double closest_to_obstacle_m = 1e9;
  double time_s = 0.0;
};

StopNavigatorConfig slowConfig() {
  StopNavigatorConfig config;
  config.tracker.reference_speed_mps = config.tracker.max_speed_mps = 0.3;
  return config;
}

// The room's walls and, if given, a column of radius 0.3 m and more geometry, which the plan
// does not show unless it is a plan of the scene's own.
struct Scene {
  std::optional<Eigen::Vector2d> column{};
  std::optional<sim::WorldMesh> extra{};
  plan::GridMap plan = roomPlan();
  StopNavigatorConfig config = slowConfig();
  sim::Pose2d start{0.8, 2.0, 0.0};
  std::vector<sim::Walker> people{};  // the sensors see them; the robot does not touch them
};

// Drives the simulated robot with the navigator until done (or 200 s).
DriveResult drive(const std::vector<Eigen::Vector2d>& stops, const Scene& scene = {}) {
  const std::optional<Eigen::Vector2d>& column = scene.column;
  sim::WorldMesh world = sim::boxMesh(Vec3d(0.05, 0.05, 0), Vec3d(7.95, 3.95, 1.5), "room", true);
  if (column) world.append(sim::cylinderMesh(Vec3d(column->x(), column->y(), 0), 0.3, 1.5, "col"));
  if (scene.extra) world.append(*scene.extra);
  const sim::RayCaster caster(world);
  sim::DiffDriveConfig body;
  sim::DiffDriveRobot robot(body, scene.start);
  std::vector<sim::ProximitySensor> sensors;
  for (const auto& c : sim::hobosInfraredPair()) sensors.emplace_back(c);
  StopNavigator navigator(scene.plan, stops, scene.config);
  DriveResult run;
  const double dt = 0.05;
  std::uint64_t tick = 0;
  for (; run.time_s < 200.0 && !navigator.done(); run.time_s += dt, ++tick) {
    std::optional<sim::RayCaster> people;
    if (!scene.people.empty()) people.emplace(sim::peopleMesh(scene.people, run.time_s));
    std::vector<RangeReading> readings;
    for (const sim::ProximitySensor& s : sensors) {
      std::optional<double> range = s.read(caster, robot.T_world_base(), tick);
      if (people)
        if (const auto p = s.read(*people, robot.T_world_base(), tick);
            p && (!range || *p < *range))
          range = p;
      readings.push_back({s.config().T_robot_sensor, range});
    }
    const sim::Velocity v = navigator.step(run.time_s, robot.pose(), readings);
    const sim::StepResult step = robot.step(dt, v, caster);
    if (step.collided)
      navigator.onBump(run.time_s, robot.pose(),
                       robot.T_world_base().inverse() * step.contact_point_world);
    if (column)
      run.closest_to_obstacle_m =
          std::min(run.closest_to_obstacle_m,
                   (Eigen::Vector2d(robot.pose().x_m, robot.pose().y_m) - *column).norm() - 0.3);
  }
  run.stops = navigator.stopsDone();
  run.reached = navigator.stopsReached();
  run.skipped = navigator.stopsSkipped();
  run.sensed = navigator.cellsSensed();
  run.replans = navigator.replans();
  run.bumps = navigator.bumps();
  return run;
}

TEST(StopNavigator, VisitsEveryStopAndLooksRound) {
  const DriveResult run = drive({{3.0, 1.0}, {6.5, 3.0}, {1.5, 3.0}});
  std::printf("  %zu stops in %.1f s\n", run.reached, run.time_s);
  EXPECT_EQ(run.reached, 3U);
  EXPECT_EQ(run.skipped, 0U);
  EXPECT_EQ(run.bumps, 0U);
  EXPECT_LT(run.time_s, 120.0);
  // Each stop's record: reached, begun where the one before ended (a step later), the path
  // to it planned.
  ASSERT_EQ(run.stops.size(), 3U);
  double ended_s = -0.05;
  for (const StopRecord& stop : run.stops) {
    EXPECT_EQ(stop.outcome, StopOutcome::kReached);
    EXPECT_NEAR(stop.begun_s, ended_s + 0.05, 1e-9);
    EXPECT_GT(stop.ended_s, stop.begun_s + 2.0 * M_PI / slowConfig().look_turn_rate_rps);
    EXPECT_GT(stop.longest_path_m, 1.0);
    ended_s = stop.ended_s;
  }
}

TEST(StopNavigator, EachSkippedStopSaysWhy) {
  // A stop in a closed room of the plan: no plan reaches it, and it is skipped after
  // max_plan_failures tries, retry_after_s apart.
  Scene closed;
  for (int i = 50; i <= 70; ++i)
    for (const plan::Cell c :
         {plan::Cell{i, 10}, plan::Cell{i, 30}, plan::Cell{50, i - 40}, plan::Cell{70, i - 40}})
      closed.plan.set(c, plan::CellState::kOccupied);
  const DriveResult unplanned = drive({{6.0, 2.0}}, closed);
  ASSERT_EQ(unplanned.stops.size(), 1U);
  const StopRecord& no_plan = unplanned.stops[0];
  EXPECT_EQ(no_plan.outcome, StopOutcome::kNoPlan);
  EXPECT_NEAR(no_plan.ended_s - no_plan.begun_s,
              (closed.config.max_plan_failures - 1) * closed.config.retry_after_s, 0.06);
  EXPECT_EQ(no_plan.longest_path_m, 0.0);
  // A stop behind the robot, with a stall timeout shorter than the turn to its path.
  Scene hasty;
  hasty.config.stall_timeout_s = 1.0;
  const DriveResult stalled = drive({{0.4, 2.0}}, hasty);
  ASSERT_EQ(stalled.stops.size(), 1U);
  EXPECT_EQ(stalled.stops[0].outcome, StopOutcome::kNoProgress);
  EXPECT_NEAR(stalled.stops[0].ended_s - stalled.stops[0].begun_s, 1.0, 0.06);
  EXPECT_STREQ(toString(StopOutcome::kNoPlan), "no plan");
  EXPECT_STREQ(toString(StopOutcome::kNoProgress), "no progress");
}

TEST(StopNavigator, GoesRoundAnObstacleThePlanDoesNotShow) {
  // The column stands on the straight line to the stop.
  const DriveResult run = drive({{6.5, 2.0}}, {.column = Eigen::Vector2d(3.5, 2.0)});
  std::printf("  reached %zu in %.1f s, %zu cells sensed, %zu repairs, %.2f m from it at least\n",
              run.reached, run.time_s, run.sensed, run.replans, run.closest_to_obstacle_m);
  EXPECT_EQ(run.reached, 1U);
  EXPECT_EQ(run.bumps, 0U);
  EXPECT_GT(run.sensed, 0U);
  EXPECT_GT(run.replans, 0U);
  EXPECT_GT(run.closest_to_obstacle_m, 0.05);
}

TEST(StopNavigator, ProgressIsAlongThePathSoAWayRoundAWallIsNoStall) {
  // A wall across the room from the south, open at its north end: the stop beyond it is 1.6 m
  // away, the way round about 7 m, and its first 5 m come no nearer to the stop.
  Scene scene{.extra = sim::boxMesh(Vec3d(4.0, 0.05, 0), Vec3d(4.1, 2.5, 1.5), "wall", false),
              .start = {3.2, 0.6, M_PI / 2}};
  for (int y = 0; y < 25; ++y) scene.plan.set({40, y}, plan::CellState::kOccupied);
  scene.config.stall_timeout_s = 8.0;
  const DriveResult run = drive({{4.8, 0.6}}, scene);
  std::printf("  reached %zu, skipped %zu in %.1f s\n", run.reached, run.skipped, run.time_s);
  EXPECT_EQ(run.reached, 1U);
  EXPECT_EQ(run.skipped, 0U);
  EXPECT_EQ(run.bumps, 0U);
}

// A partition across the room with two doors, and just past the near one a crate the plan
// does not show (as an object to find stood past a door in the conference hunt). A second wall
// makes the way through the far door 12 m long against 4 m.
Scene crateBehindTheNearDoor() {
  Scene scene{.start = {3.0, 1.1, 0.0}};
  sim::WorldMesh extra = sim::boxMesh(Vec3d(4.0, 0.05, 0), Vec3d(4.1, 0.6, 1.5), "p0", false);
  extra.append(sim::boxMesh(Vec3d(4.0, 1.6, 0), Vec3d(4.1, 2.9, 1.5), "p1", false));
  extra.append(sim::boxMesh(Vec3d(1.5, 2.0, 0), Vec3d(4.0, 2.1, 1.5), "wall", false));
  extra.append(sim::boxMesh(Vec3d(4.4, 0.5, 0), Vec3d(4.7, 1.7, 0.3), "crate", false));
  scene.extra = extra;
  for (int y = 0; y < 40; ++y)
    if (y < 6 || (y >= 16 && y < 29)) scene.plan.set({40, y}, plan::CellState::kOccupied);
  for (int x = 15; x < 40; ++x) scene.plan.set({x, 20}, plan::CellState::kOccupied);
  return scene;
}

TEST(StopNavigator, WhatIsSensedAgainSoonAfterItWasForgottenIsKeptLonger) {
  // Sensed, the crate sends the robot to the far door. Forgotten after block_memory_s, it sends
  // it back to the near one; sensed there again, it is kept for block_memory_again_s, long
  // enough for the way through the far door.
  const Scene scene = crateBehindTheNearDoor();
  const DriveResult run = drive({{7.0, 1.1}}, scene);
  std::printf("  reached %zu in %.1f s, %zu repairs\n", run.reached, run.time_s, run.replans);
  ASSERT_EQ(run.reached, 1U);
  const StopRecord& stop = run.stops.at(0);
  EXPECT_GT(stop.longest_path_m, 8.0);  // it went by the far door
  // Sooner than the bound on the stop's time, which skipped it before.
  EXPECT_LT(stop.ended_s - stop.begun_s,
            scene.config.stall_timeout_s + 2.0 * stop.longest_path_m / 0.3);
  EXPECT_EQ(run.bumps, 0U);
}

TEST(StopNavigator, DrivingToAndFroBetweenTwoWaysIsNoProgress) {
  // With every mark forgotten after block_memory_s, the crate sends the robot to the far door,
  // then back to the near one, and so on. Each repair starts the progress afresh from the new
  // path's length, so 0.1 m along either way is progress: the robot went to and fro until the
  // end, its stop neither reached nor skipped (in the hunt, for 240 s). The bound on a stop's
  // time skips it.
  Scene scene = crateBehindTheNearDoor();
  scene.config.block_memory_again_s = scene.config.block_memory_s;
  const DriveResult run = drive({{7.0, 1.1}}, scene);
  std::printf("  reached %zu, skipped %zu in %.1f s, %zu repairs\n", run.reached, run.skipped,
              run.time_s, run.replans);
  ASSERT_EQ(run.skipped, 1U);  // neither reached nor skipped in 200 s before
  // Once it took the stall timeout plus twice the longest path at 0.3 m/s: the way through the
  // far door from where the crate was sensed (12 m from the start).
  const StopRecord& stop = run.stops.at(0);
  EXPECT_EQ(stop.outcome, StopOutcome::kTookTooLong);
  EXPECT_GT(stop.longest_path_m, 8.0);
  EXPECT_LT(stop.longest_path_m, 12.5);
  EXPECT_NEAR(stop.ended_s - stop.begun_s,
              scene.config.stall_timeout_s + 2.0 * stop.longest_path_m / 0.3, 0.06);
  EXPECT_EQ(run.bumps, 0U);
}

TEST(StopNavigator, BacksOffFromWhatItBumpsAndGoesRound) {
  // A crate 7 cm high, below the infrared beams (10 cm), across the straight line to the stop.
  const sim::WorldMesh crate =
      sim::boxMesh(Vec3d(3.3, 1.4, 0.0), Vec3d(3.7, 2.6, 0.07), "crate", false);
  const DriveResult run = drive({{6.5, 2.0}}, {.extra = crate});
  std::printf("  reached %zu in %.1f s, %zu bumps, %zu repairs\n", run.reached, run.time_s,
              run.bumps, run.replans);
  EXPECT_EQ(run.reached, 1U);
  EXPECT_EQ(run.skipped, 0U);
  EXPECT_GE(run.bumps, 1U);
  EXPECT_GE(run.replans, 1U);
}

TEST(StopNavigator, MovesAwayFromABumpBehindIt) {
  StopNavigator navigator(roomPlan(), {{6.5, 2.0}});
  const sim::Pose2d pose{3.0, 2.0, 0.0};
  // Touched in front: it reverses; touched behind, later: it drives forward.
  navigator.onBump(10.0, pose, Vec3d(0.2, 0.0, 0.05));
  EXPECT_LT(navigator.step(10.05, pose, {}).v_mps, 0.0);
  navigator.onBump(14.0, pose, Vec3d(-0.2, 0.05, 0.05));
  const sim::Velocity away = navigator.step(14.05, pose, {});
  EXPECT_GT(away.v_mps, 0.0);
  EXPECT_EQ(away.w_rps, 0.0);
}

TEST(StopNavigator, WedgedBetweenAContactInFrontAndOneBehindItTurnsAndLeavesSideways) {
  // As in the office: touched at its front right, backed into something at its back left.
  StopNavigator navigator(roomPlan(), {{6.5, 2.0}});
  sim::Pose2d pose{3.0, 2.0, -2.41};
  const std::vector<Vec3d> contacts_robot{{0.23, -0.10, 0.05}, {-0.18, 0.19, 0.05}};
  navigator.onBump(10.0, pose, contacts_robot[0]);
  EXPECT_LT(navigator.step(10.05, pose, {}).v_mps, 0.0);
  navigator.onBump(10.6, pose, contacts_robot[1]);
  // It turns on the spot until its axis points out of the wedge, then drives out.
  double t = 10.65;
  sim::Velocity v = navigator.step(t, pose, {});
  EXPECT_EQ(v.v_mps, 0.0);
  EXPECT_NE(v.w_rps, 0.0);
  for (int k = 0; k < 200 && v.v_mps == 0.0; ++k) {
    pose.yaw_rad = sim::wrapAngle(pose.yaw_rad + v.w_rps * 0.05);
    t += 0.05;
    v = navigator.step(t, pose, {});
  }
  ASSERT_NE(v.v_mps, 0.0);
  EXPECT_EQ(v.w_rps, 0.0);
  // The way it moves leads away from both contacts (as they were, in the world).
  const Vec3d motion =
      std::copysign(1.0, v.v_mps) * Vec3d(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad), 0.0);
  const sim::Pose2d wedged{3.0, 2.0, -2.41};
  for (const Vec3d& c : contacts_robot)
    EXPECT_LT(motion.dot(sim::toTransform(wedged, 0.0).linear() * c), 0.0);
}

// What the infrared sees marks the plan, grown by the robot's radius, and the path round the
// marks may first turn the robot on the spot. A small robot's path stays ahead: it drives on,
// and halts.
StopNavigatorConfig smallRobot() {
  StopNavigatorConfig config;
  config.robot_radius_m = 0.1;
  return config;
}

// The infrared pair's readings (nullopt: nothing in range).
std::vector<RangeReading> infrared(std::optional<double> left_m, std::optional<double> right_m) {
  const auto pair = sim::hobosInfraredPair();
  return {{pair[0].T_robot_sensor, left_m}, {pair[1].T_robot_sensor, right_m}};
}

// Halted at `pose` by something close (turning away at the look-round rate), then the step
// once it is clear.
sim::Velocity stepClearAfterHalt(StopNavigator& navigator, double time_s, const sim::Pose2d& pose,
                                 const StopNavigatorConfig& config) {
  const sim::Velocity halted = navigator.step(time_s, pose, infrared(0.20, 0.22));
  EXPECT_EQ(halted.v_mps, 0.0);
  EXPECT_EQ(std::abs(halted.w_rps), config.look_turn_rate_rps);
  return navigator.step(time_s + 0.05, pose, infrared(std::nullopt, std::nullopt));
}

TEST(StopNavigator, FacingACornerItKeepsTurningOneWay) {
  StopNavigator navigator(roomPlan(), {{6.5, 2.0}}, smallRobot());
  const sim::Pose2d pose{0.8, 2.0, 0.0};
  const sim::Velocity first = navigator.step(0.0, pose, infrared(0.20, 0.22));
  EXPECT_EQ(first.v_mps, 0.0);
  EXPECT_LT(first.w_rps, 0.0);  // away from the nearer, left, sensor
  // Turning, the right sensor comes nearer: it goes on turning the same way.
  for (int i = 1; i <= 10; ++i) {
    const sim::Velocity v =
        navigator.step(0.05 * i, pose, i % 2 ? infrared(0.22, 0.20) : infrared(0.20, 0.22));
    EXPECT_EQ(v.w_rps, first.w_rps) << i;
  }
  // Clear: the next obstacle chooses afresh.
  (void)navigator.step(0.6, pose, infrared(1.0, 1.0));
  EXPECT_GT(navigator.step(0.65, pose, infrared(0.22, 0.20)).w_rps, 0.0);
}

TEST(StopNavigator, ClearOfWhatHaltedItItStepsStraightOnButNeverIntoWhatThePlanBlocks) {
  // The room's west wall, grown by the small robot's radius, blocks x < 0.2 m for its centre.
  const StopNavigatorConfig config = smallRobot();
  // Driving on to `stop`: halted, then clear.
  const auto after_halt = [&](const sim::Pose2d& pose, const Eigen::Vector2d& stop) {
    StopNavigator navigator(roomPlan(), {stop}, config);
    return stepClearAfterHalt(navigator, 0.0, pose, config);
  };
  const double straight_on = config.ir_escape_mps;
  // On free floor, facing free floor: the step straight on.
  EXPECT_EQ(after_halt({2.0, 2.0, M_PI}, {0.8, 2.0}).v_mps, straight_on);
  // Facing the wall askew, its stop north along it: 0.3 m on would be in the grown wall, so it
  // follows its path instead.
  EXPECT_NE(after_halt({0.35, 2.0, 2.4}, {0.35, 3.5}).w_rps, 0.0);
  // Already in the grown wall and facing out: straight on, off what the plan blocks.
  EXPECT_EQ(after_halt({0.15, 2.0, 0.0}, {6.5, 2.0}).v_mps, straight_on);
  // In it and facing further in: the path.
  EXPECT_NE(after_halt({0.15, 2.0, 2.4}, {0.35, 3.5}).w_rps, 0.0);
}

TEST(StopNavigator, ClearOfWhatHaltedItItNeverStepsStraightOnIntoWhatItBumped) {
  // As at an office door: the bumper found a jamb the plan puts elsewhere (the pose had
  // drifted), the robot backed off, and the infrared halted it. Stepping straight on, it
  // bumped the same jamb again, and so on for minutes.
  const StopNavigatorConfig config = smallRobot();
  // Bumped at `contact_robot` at (3, 2), backed off to `pose`, halted, then clear.
  const auto after_bump_and_halt = [&](const Vec3d& contact_robot, const sim::Pose2d& pose) {
    StopNavigator navigator(roomPlan(), {{6.5, 2.0}}, config);
    navigator.onBump(10.0, {3.0, 2.0, 0.0}, contact_robot);
    EXPECT_LT(navigator.step(10.05, {3.0, 2.0, 0.0}, {}).v_mps, 0.0);  // backing off
    const double backed_s = 10.05 + config.bump_back_off_m / config.bump_back_off_mps + 0.1;
    return stepClearAfterHalt(navigator, backed_s, pose, config);
  };
  const double straight_on = config.ir_escape_mps;
  const Vec3d ahead_left(0.07, 0.07, 0.05);  // the marks: (3.0, 2.14), (3.07, 2.07), (3.14, 2.0)
  // Facing on, 0.3 m straight on passes the jamb within a radius: the path instead.
  EXPECT_NE(after_bump_and_halt(ahead_left, {2.85, 2.0, 0.0}).v_mps, straight_on);
  // Beside it, 0.3 m on stays clear of it: straight on.
  EXPECT_EQ(after_bump_and_halt(ahead_left, {2.85, 1.8, 0.0}).v_mps, straight_on);
}

TEST(StopNavigator, TurningOnTheSpotToItsPathWhatItSweepsPastDoesNotHaltIt) {
  // Beside a desk leg, the turn on the spot to its path sweeps a sensor past the leg. Halting
  // and turning back from it whenever it came within ir_halt_m, the robot turned to and fro
  // there until the stop was skipped (and the next, from the same spot). Here a leg (5 cm
  // square, on the plan) stands beside a robot facing every way, its stops east, then north.
  const double leg_m = 0.05;
  int skipped = 0, bumps = 0, drives = 0;
  for (const double d : {0.35, 0.45})
    for (double a = -M_PI; a < M_PI; a += 0.6)
      for (double yaw = -M_PI; yaw < M_PI; yaw += 0.9) {
        Scene scene{.start = {2.0, 2.0, yaw}};
        const Eigen::Vector2d leg(2.0 + d * std::cos(yaw + a), 2.0 + d * std::sin(yaw + a));
        scene.extra =
            sim::boxMesh(Vec3d(leg.x() - leg_m / 2, leg.y() - leg_m / 2, 0),
                         Vec3d(leg.x() + leg_m / 2, leg.y() + leg_m / 2, 0.72), "leg", false);
        scene.plan.set(*scene.plan.cellAt(leg.x(), leg.y()), plan::CellState::kOccupied);
        const DriveResult run = drive({{6.5, 2.0}, {2.0, 3.5}}, scene);
        skipped += int(run.skipped);
        bumps += int(run.bumps);
        ++drives;
      }
  std::printf("  %d drives: %d stops skipped, %d bumps\n", drives, skipped, bumps);
  EXPECT_EQ(skipped, 0);  // 7 before
  // A leg 7 cm ahead of the footprint, between the two beams, is the bumper's to find (it was
  // before, too: 3 bumps).
  EXPECT_LE(bumps, 1);
}

// A partition across the room with one 0.9 m door (as between an office room and its
// corridor), on the plan too.
Scene oneDoor() {
  Scene scene;
  sim::WorldMesh extra = sim::boxMesh(Vec3d(4.0, 0.05, 0), Vec3d(4.12, 1.55, 1.5), "p0", false);
  extra.append(sim::boxMesh(Vec3d(4.0, 2.45, 0), Vec3d(4.12, 3.95, 1.5), "p1", false));
  scene.extra = extra;
  for (int y = 0; y < 40; ++y)
    if (y < 16 || y > 23)  // the cells wholly in the door are free
      for (const int x : {40, 41}) scene.plan.set({x, y}, plan::CellState::kOccupied);
  return scene;
}

TEST(StopNavigator, PeopleWalkingThroughTheOnlyDoorDoNotEmptyTheTour) {
  // In the office hunt a person's route crossed the only door of the robot's room, and their
  // marks shut the room; from there no stop had a plan, and the robot skipped 58 in a row, 4 s
  // each. Here a person walks through the door there and back, 9.1 s each way: before, all
  // three stops past it were skipped for no plan within 16.4 s.
  Scene scene = oneDoor();
  scene.start = {2.6, 2.0, 0.0};
  scene.people = {{.name = "walker",
                   .waypoints_world = {{1.0, 3.5}, {3.5, 2.0}, {4.6, 2.0}, {7.5, 0.5}},
                   .speed_mps = 0.8,
                   .radius_m = 0.2}};
  const DriveResult run = drive({{6.0, 2.0}, {6.5, 1.0}, {6.5, 3.0}}, scene);
  std::printf("  reached %zu, skipped %zu in %.1f s, %zu cells sensed, %zu repairs\n", run.reached,
              run.skipped, run.time_s, run.sensed, run.replans);
  EXPECT_EQ(run.reached, 3U);
  EXPECT_EQ(run.skipped, 0U);
  EXPECT_EQ(run.bumps, 0U);
  EXPECT_LT(run.time_s, 100.0);
}

TEST(StopNavigator, AStopInsideAWallIsReachedAtItsNearestFreeCellAndBadConfigsAreRefused) {
  const DriveResult run = drive({{7.99, 2.0}});
  EXPECT_EQ(run.reached, 1U);
  StopNavigatorConfig bad;
  bad.ir_halt_m = 1.0;  // beyond ir_block_m
  EXPECT_THROW(StopNavigator(roomPlan(), {{1, 1}}, bad), InputError);
  bad = {};
  bad.stop_time_factor = 0.5;  // less time than the path needs
  EXPECT_THROW(StopNavigator(roomPlan(), {{1, 1}}, bad), InputError);
  bad = {};
  bad.block_memory_again_s = 1.0;  // shorter than a first sighting's memory
  EXPECT_THROW(StopNavigator(roomPlan(), {{1, 1}}, bad), InputError);
  EXPECT_THROW(StopNavigator(plan::GridMap(), {{1, 1}}), InputError);
}

}  // namespace
}  // namespace hobos::agent
