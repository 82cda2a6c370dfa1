// Robot motion, drifting odometry, the radio model and the lockstep clock, checked against
// ground truth built in the test (no files).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hobos/sim/counter_rng.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/odometry.h"
#include "hobos/sim/radio.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/sim_clock.h"

namespace hobos::sim {
namespace {

// A floor and, optionally, walls: x in [x0, x1], spanning y in [-5, 5] and z in [0, 2].
WorldMesh floorWorld() { return boxMesh(Vec3d(-20, -20, -0.1), Vec3d(200, 20, 0.0), "floor"); }
WorldMesh wall(double x0, double x1) {
  return boxMesh(Vec3d(x0, -5.0, 0.0), Vec3d(x1, 5.0, 2.0), "wall");
}

// ---------------------------------------------------------------------------------------
// Clock and rates

TEST(SimClock, TimeIsExactTicks) {
  SimClock clock;  // 1 ms
  EXPECT_EQ(clock.now_s(), 0.0);
  clock.advance(3'600'000);  // one hour
  EXPECT_EQ(clock.now_ns(), 3'600'000'000'000);
  EXPECT_EQ(clock.now_s(), 3600.0);
  clock.advance();
  EXPECT_DOUBLE_EQ(clock.now_s(), 3600.001);
  std::string error;
  EXPECT_FALSE(SimClockConfig{0}.isValid(&error));
  EXPECT_FALSE(error.empty());
}

TEST(SimClock, RatesFireTheRightNumberOfTimesEverySecond) {
  const SimClock clock;  // 1 ms ticks
  for (const double hz : {5.0, 10.0, 20.0, 30.0, 7.3}) {
    const Rate rate = clock.rate(hz);
    std::vector<int> per_second(10, 0);
    for (std::int64_t tick = 0; tick < 10'000; ++tick)
      if (rate.due(tick)) ++per_second[tick / 1000];
    int total = 0;
    for (const int count : per_second) {
      total += count;
      if (hz == std::floor(hz)) {
        EXPECT_EQ(count, int(hz)) << hz << " Hz";
      }
    }
    EXPECT_EQ(total, int(std::floor(10.0 * hz - 1e-9)) + 1) << hz << " Hz";  // 0 .. 9.999 s
    EXPECT_EQ(rate.runsThrough(9'999), total);
    // nextDue agrees with due.
    for (std::int64_t tick = 0; tick < 2'000; ++tick) {
      const std::int64_t next = rate.nextDue(tick);
      EXPECT_TRUE(rate.due(next));
      for (std::int64_t t = tick; t < next; ++t) EXPECT_FALSE(rate.due(t));
    }
  }
  const Rate depth = clock.rate(5.0);
  EXPECT_TRUE(depth.isExact());
  EXPECT_EQ(depth.periodTicks(), 200);
  EXPECT_TRUE(depth.due(0));
  EXPECT_TRUE(depth.due(200));
  EXPECT_FALSE(depth.due(199));
  EXPECT_FALSE(clock.rate(30.0).isExact());
}

TEST(SimClock, LockstepStepOfTheMissionRates) {
  EXPECT_EQ(lockstepStep_ns({5.0, 10.0, 20.0}), 50'000'000);  // 50 ms
  EXPECT_EQ(lockstepStep_ns({5.0, 20.0, 30.0}), 0);           // 1/30 s: no whole ns
  SimClock clock(SimClockConfig{lockstepStep_ns({5.0, 10.0, 20.0})});
  const Rate depth = clock.rate(5.0), grid = clock.rate(10.0), control = clock.rate(20.0);
  int depth_runs = 0, grid_runs = 0, control_runs = 0;
  for (; clock.now_s() < 1.0; clock.advance()) {
    depth_runs += depth.due(clock.tick());
    grid_runs += grid.due(clock.tick());
    control_runs += control.due(clock.tick());
  }
  EXPECT_EQ(depth_runs, 5);
  EXPECT_EQ(grid_runs, 10);
  EXPECT_EQ(control_runs, 20);
}

// ---------------------------------------------------------------------------------------
// Differential drive

TEST(DiffDrive, StopsBeforeAWallAndReportsTheCollision) {
  WorldMesh mesh = floorWorld();
  mesh.append(wall(2.0, 2.2));
  const RayCaster world(mesh);
  DiffDriveConfig config;
  DiffDriveRobot robot(config, Pose2d{0.0, 0.0, 0.0});
  ASSERT_TRUE(robot.footprintClear(robot.pose(), world));
  bool collided = false;
  int steps_after_contact = 0;
  for (int i = 0; i < 200 && steps_after_contact < 5; ++i) {
    const StepResult result = robot.step(0.05, config.max_speed_mps, 0.0, world);
    EXPECT_LE(robot.pose().x_m + config.footprint_radius_m, 2.0);  // never touches
    if (result.collided) {
      collided = true;
      ++steps_after_contact;
      EXPECT_EQ(robot.state().velocity.v_mps, 0.0);
      EXPECT_NEAR(result.contact_point_world.x(), 2.0, 1e-4);
      EXPECT_NEAR(result.contact_normal_world.x(), -1.0, 1e-6);
    }
  }
  ASSERT_TRUE(collided);
  // Stopped within the clearance (plus the search tolerance) of the wall, and it stays put.
  const double gap = 2.0 - config.footprint_radius_m - robot.pose().x_m;
  EXPECT_GE(gap, config.clearance_m - 1e-5);
  EXPECT_LE(gap, config.clearance_m + 2 * config.contact_tolerance_m);
  EXPECT_NEAR(robot.pose().y_m, 0.0, 1e-12);
  // It can still turn and back away.
  const StepResult back = robot.step(0.05, -0.2, 0.5, world);
  EXPECT_FALSE(back.collided);
  EXPECT_LT(back.delta.x_m, 0.0);
}

TEST(DiffDrive, TurningOnTheSpotNeverCollides) {
  // A post 2 cm thick inside the footprint, between two of the 16 rim rays (22.5 degrees
  // apart) at yaw 0: the pose counts as clear, but the rays of a turned pose meet the post.
  // The disc covers the same floor at every yaw, so the turn is made; driving on is not.
  WorldMesh mesh = floorWorld();
  const double bearing = 11.25 * M_PI / 180.0;
  mesh.append(boxMesh(Vec3d(0.2 * std::cos(bearing) - 0.01, 0.2 * std::sin(bearing) - 0.01, 0.0),
                      Vec3d(0.2 * std::cos(bearing) + 0.01, 0.2 * std::sin(bearing) + 0.01, 1.0),
                      "post"));
  const RayCaster world(mesh);
  DiffDriveConfig config;
  DiffDriveRobot robot(config, Pose2d{0.0, 0.0, 0.0});
  ASSERT_TRUE(robot.footprintClear(robot.pose(), world));
  ASSERT_FALSE(robot.footprintClear(Pose2d{0.0, 0.0, bearing}, world));
  double turned = 0.0;
  for (int i = 0; i < 20; ++i) {
    const StepResult r = robot.step(0.05, 0.0, 0.5, world);
    EXPECT_FALSE(r.collided) << i;
    turned += r.delta.yaw_rad;
  }
  EXPECT_GT(turned, 0.3);
  EXPECT_TRUE(robot.step(0.05, 0.3, 0.0, world).collided);  // the post is still in the way
}

TEST(DiffDrive, NoTunnellingThroughAThinWallAtLargeSteps) {
  for (const double thickness : {0.01, 0.0}) {  // a 1 cm box wall and a single quad
    WorldMesh mesh = floorWorld();
    if (thickness > 0.0)
      mesh.append(wall(1.0, 1.0 + thickness));
    else
      mesh.append(quadMesh(Vec3d(1.0, -5.0, 0.0), Vec3d(0, 10, 0), Vec3d(0, 0, 2), "panel"));
    const RayCaster world(mesh);
    for (const double dt : {0.1, 0.5, 2.0}) {
      DiffDriveConfig config;
      config.max_accel_mps2 = 100.0;  // at full speed from the first step
      DiffDriveRobot robot(config, Pose2d{0.0, 0.3, 0.0});
      bool collided = false;
      for (int i = 0; i < 100; ++i) {
        const StepResult result = robot.step(dt, 1.0, 0.0, world);
        collided = collided || result.collided;
        ASSERT_LT(robot.pose().x_m, 1.0 - config.footprint_radius_m) << dt << " s";
      }
      EXPECT_TRUE(collided);
      EXPECT_NEAR(robot.pose().x_m, 1.0 - config.footprint_radius_m - config.clearance_m, 2e-4);
    }
  }
}

TEST(DiffDrive, StopsOnAnArcAndAtAnAngle) {
  WorldMesh mesh = floorWorld();
  mesh.append(wall(1.5, 1.7));
  const RayCaster world(mesh);
  DiffDriveConfig config;
  config.max_accel_mps2 = config.max_turn_accel_rps2 = 100.0;
  DiffDriveRobot robot(config, Pose2d{0.0, 0.0, 0.4});
  StepResult result;
  for (int i = 0; i < 50 && !result.collided; ++i) result = robot.step(0.5, 0.8, -0.3, world);
  ASSERT_TRUE(result.collided);
  EXPECT_LT(result.fraction, 1.0);
  const double gap = 1.5 - config.footprint_radius_m - robot.pose().x_m;
  EXPECT_GE(gap, 0.0);
  EXPECT_LE(gap, config.clearance_m + 0.005);  // an oblique approach stops near the wall
  EXPECT_TRUE(robot.footprintClear(robot.pose(), world));
}

TEST(DiffDrive, FootprintCatchesAPillarAndAStartInsideGeometry) {
  WorldMesh mesh = floorWorld();
  mesh.append(cylinderMesh(Vec3d(3.0, 0.1, 0.0), 0.05, 1.0, "pillar", 16));
  const RayCaster world(mesh);
  DiffDriveConfig config;
  DiffDriveRobot robot(config, Pose2d{0.0, 0.0, 0.0});
  for (int i = 0; i < 200; ++i) robot.step(0.05, 0.5, 0.0, world);
  // The pillar (radius 5 cm, 10 cm off the path) is hit: the footprint's rim stays clear of it.
  EXPECT_GT(std::hypot(robot.pose().x_m - 3.0, robot.pose().y_m - 0.1),
            config.footprint_radius_m + 0.05 - 1e-3);
  EXPECT_LT(robot.pose().x_m, 3.0);
  EXPECT_FALSE(robot.footprintClear(Pose2d{3.1, 0.0, 0.0}, world));
}

TEST(DiffDrive, LimitsAreRespected) {
  const RayCaster world(floorWorld());
  DiffDriveConfig config;
  DiffDriveRobot robot(config, Pose2d{});
  CounterRng rng(3);
  Velocity previous;
  const double dt = 0.05;
  const double tolerance = 1e-12;
  for (int i = 0; i < 2000; ++i) {
    // Wild commands, often far beyond the limits.
    const Velocity command{6.0 * (rng.uniform() - 0.5), 12.0 * (rng.uniform() - 0.5)};
    const StepResult result = robot.step(dt, command, world);
    const Velocity& v = robot.state().velocity;
    EXPECT_LE(std::abs(v.v_mps), config.max_speed_mps + tolerance);
    EXPECT_LE(std::abs(v.w_rps), config.max_turn_rate_rps + tolerance);
    EXPECT_LE(std::abs(v.v_mps - previous.v_mps), config.max_accel_mps2 * dt + tolerance);
    EXPECT_LE(std::abs(v.w_rps - previous.w_rps), config.max_turn_accel_rps2 * dt + tolerance);
    const auto [left, right] = robot.wheelSpeeds_mps();
    EXPECT_LE(std::max(std::abs(left), std::abs(right)), config.max_wheel_speed_mps + 1e-9);
    EXPECT_NEAR(result.distance_m, std::abs(v.v_mps) * dt, 1e-12);
    previous = v;
  }
  // A command within the limits is reached and kept exactly.
  for (int i = 0; i < 40; ++i) robot.step(dt, 0.4, 0.0, world);
  EXPECT_EQ(robot.state().velocity.v_mps, 0.4);
  EXPECT_EQ(robot.state().velocity.w_rps, 0.0);
  const StepResult kept = robot.step(dt, 0.4, 0.0, world);
  EXPECT_FALSE(kept.limited);
}

TEST(DiffDrive, ArcIntegrationIsExact) {
  // A full circle in many steps returns to its start.
  const Pose2d start{1.0, -2.0, 0.3};
  const Velocity velocity{0.4, 0.5};
  const int steps = 1000;
  const double dt = 2.0 * M_PI / velocity.w_rps / steps;
  Pose2d pose = start;
  const Vec3d centre(start.x_m - std::sin(start.yaw_rad) * 0.8,
                     start.y_m + std::cos(start.yaw_rad) * 0.8, 0.0);  // radius v / w
  for (int i = 0; i < steps; ++i) {
    pose = integrateArc(pose, velocity, dt);
    EXPECT_NEAR(std::hypot(pose.x_m - centre.x(), pose.y_m - centre.y()), 0.8, 1e-12);
  }
  EXPECT_NEAR(pose.x_m, start.x_m, 1e-9);
  EXPECT_NEAR(pose.y_m, start.y_m, 1e-9);
  EXPECT_NEAR(wrapAngle(pose.yaw_rad - start.yaw_rad), 0.0, 1e-9);
  // One big step equals many small ones; tiny turn rates match the straight line.
  const Pose2d one = integrateArc(start, velocity, 3.0);
  Pose2d many = start;
  for (int i = 0; i < 300; ++i) many = integrateArc(many, velocity, 0.01);
  EXPECT_NEAR(one.x_m, many.x_m, 1e-12);
  EXPECT_NEAR(one.y_m, many.y_m, 1e-12);
  const Pose2d nearly_straight = integrateArc(start, Velocity{1.0, 1e-9}, 2.0);
  EXPECT_NEAR(nearly_straight.x_m, start.x_m + 2.0 * std::cos(0.3), 1e-8);
  EXPECT_NEAR(nearly_straight.y_m, start.y_m + 2.0 * std::sin(0.3), 1e-8);

  // The robot itself drives the circle (no acceleration limit in the way) in an open world.
  const RayCaster world(floorWorld());
  DiffDriveConfig config;
  config.max_accel_mps2 = config.max_turn_accel_rps2 = 1e9;
  DiffDriveRobot robot(config, start);
  for (int i = 0; i < steps; ++i) ASSERT_FALSE(robot.step(dt, velocity, world).collided);
  EXPECT_NEAR(robot.pose().x_m, start.x_m, 1e-9);
  EXPECT_NEAR(robot.pose().y_m, start.y_m, 1e-9);
  EXPECT_NEAR(wrapAngle(robot.pose().yaw_rad - start.yaw_rad), 0.0, 1e-9);
}

TEST(DiffDrive, ConfigValidation) {
  std::string error;
  EXPECT_TRUE(DiffDriveConfig{}.isValid(&error));
  DiffDriveConfig bad;
  bad.footprint_radius_m = 0.0;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("footprint"), std::string::npos);
  bad = DiffDriveConfig{};
  bad.sweep_rays = 1;
  EXPECT_FALSE(bad.isValid(&error));
}

// ---------------------------------------------------------------------------------------
// Odometry

// RMS end-point error of `runs` straight drives of `length` metres in `steps` steps.
double straightLineRms(const OdometryConfig& config, int runs, double length, int steps) {
  const Pose2d start{2.0, 1.0, 0.7};  // any start: errors are measured in the world
  const double delta = length / steps;
  const Pose2d truth_end = compose(start, Pose2d{length, 0.0, 0.0});
  double sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    DriftingOdometry odometry(config, 1000 + run, start);
    for (int k = 0; k < steps; ++k) odometry.update(Pose2d{delta, 0.0, 0.0});
    sum += std::pow(odometry.estimate().x_m - truth_end.x_m, 2) +
           std::pow(odometry.estimate().y_m - truth_end.y_m, 2);
  }
  return std::sqrt(sum / runs);
}

TEST(Odometry, DriftStatisticsMatchTheModel) {
  const int runs = 200;
  const double length = 20.0;
  const int steps = 1000;  // 2 cm steps: 0.4 m/s at 20 Hz
  OdometryConfig scale_only = OdometryConfig::exact();
  scale_only.drift_percent = 1.0;
  OdometryConfig yaw_only = OdometryConfig::exact();
  yaw_only.yaw_walk_deg_per_sqrt_m = 0.3;
  OdometryConfig noisy = OdometryConfig::exact();
  noisy.scale_walk_per_sqrt_m = 0.003;
  noisy.step_noise_m = 0.003;
  noisy.step_yaw_noise_rad = 5e-4;
  const OdometryConfig defaults;
  // The headline relation: with drift_percent alone, RMS = drift_percent / 100 * L.
  EXPECT_DOUBLE_EQ(std::sqrt(expectedStraightLineMse(scale_only, length, steps)), 0.2);
  for (const OdometryConfig& config : {scale_only, yaw_only, noisy, defaults}) {
    const double expected = std::sqrt(expectedStraightLineMse(config, length, steps));
    const double measured = straightLineRms(config, runs, length, steps);
    EXPECT_NEAR(measured / expected, 1.0, 0.15)
        << "expected " << expected << " m, measured " << measured << " m";
  }
  // Defaults: about 1% of the distance.
  EXPECT_NEAR(std::sqrt(expectedStraightLineMse(defaults, length, steps)) / length, 0.0106, 0.0005);
}

TEST(Odometry, ZeroDriftFollowsTheTruthExactly) {
  const RayCaster world(floorWorld());
  DiffDriveRobot robot(DiffDriveConfig{}, Pose2d{1.0, 2.0, -0.5});
  DriftingOdometry odometry(OdometryConfig::exact(), 42, robot.pose());
  CounterRng rng(9);
  for (int i = 0; i < 4000; ++i) {
    const StepResult result =
        robot.step(0.05, 0.8 * rng.uniform() - 0.2, 3.0 * (rng.uniform() - 0.5), world);
    odometry.update(result.delta);
  }
  EXPECT_NEAR(odometry.estimate().x_m, robot.pose().x_m, 1e-9);
  EXPECT_NEAR(odometry.estimate().y_m, robot.pose().y_m, 1e-9);
  EXPECT_NEAR(wrapAngle(odometry.estimate().yaw_rad - robot.pose().yaw_rad), 0.0, 1e-9);
  const Transform T = odometry.T_world_robot(0.45);
  EXPECT_NEAR((T.translation() - robot.T_world_mount(0.45).translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(T.translation().z(), 0.45, 0.0);
}

TEST(Odometry, DeterministicPerSeedAndStillAtRest) {
  const OdometryConfig config;
  auto drive = [&](std::uint64_t seed) {
    DriftingOdometry odometry(config, seed);
    std::vector<double> trace;
    for (int k = 0; k < 500; ++k) {
      const Pose2d& estimate = odometry.update(Pose2d{0.02, 0.001, 0.01});
      trace.insert(trace.end(), {estimate.x_m, estimate.y_m, estimate.yaw_rad});
    }
    return trace;
  };
  EXPECT_EQ(drive(7), drive(7));  // bit-identical
  EXPECT_NE(drive(7), drive(8));
  DriftingOdometry odometry(config, 5, Pose2d{1.0, 1.0, 1.0});
  odometry.update(Pose2d{0.1, 0.0, 0.0});
  const Pose2d before = odometry.estimate();
  for (int k = 0; k < 100; ++k) odometry.update(Pose2d{});
  EXPECT_EQ(odometry.estimate().x_m, before.x_m);
  EXPECT_EQ(odometry.estimate().y_m, before.y_m);
  EXPECT_EQ(odometry.estimate().yaw_rad, before.yaw_rad);
}

// ---------------------------------------------------------------------------------------
// Radio

TEST(Radio, WallsCutALinkThatIsUpInLineOfSight) {
  const RadioConfig config;
  const Vec3d a(0.0, 0.0, 0.6), b(20.0, 0.0, 0.6);
  const RayCaster open(floorWorld());
  const RadioLink line_of_sight = linkBetween(config, a, b, open);
  EXPECT_TRUE(line_of_sight.up);
  EXPECT_EQ(line_of_sight.crossings, 0);
  EXPECT_NEAR(line_of_sight.distance_m, 20.0, 1e-12);
  // P_rx = 20 - 46.7 - 30 log10(20).
  EXPECT_NEAR(line_of_sight.rx_power_dbm, 20.0 - 46.7 - 30.0 * std::log10(20.0), 1e-9);

  WorldMesh one_wall_mesh = floorWorld();
  one_wall_mesh.append(wall(5.0, 5.2));
  const RayCaster one_wall(one_wall_mesh);
  const RadioLink through_one = linkBetween(config, a, b, one_wall);
  EXPECT_EQ(through_one.crossings, 2);  // a solid wall has two faces
  EXPECT_TRUE(through_one.up);
  EXPECT_NEAR(line_of_sight.margin_db - through_one.margin_db, 2 * config.surface_loss_db, 1e-9);
  EXPECT_LT(through_one.bandwidth_bps, line_of_sight.bandwidth_bps);
  EXPECT_GT(through_one.loss_probability, line_of_sight.loss_probability);

  WorldMesh two_walls_mesh = one_wall_mesh;
  two_walls_mesh.append(wall(12.0, 12.2));
  const RayCaster two_walls(two_walls_mesh);
  const RadioLink through_two = linkBetween(config, a, b, two_walls);
  EXPECT_EQ(through_two.crossings, 4);
  EXPECT_FALSE(through_two.up);
  EXPECT_EQ(through_two.bandwidth_bps, 0.0);
  EXPECT_FALSE(through_two.deliver(1, 0));
  // The same walls with the antennas 3 m apart: close enough to get through.
  EXPECT_TRUE(linkBetween(config, Vec3d(4.0, 0, 0.6), Vec3d(7.0, 0, 0.6), two_walls).up);
}

TEST(Radio, OutOfRangeBeyondThePathLossLimit) {
  const RadioConfig config;
  // Range where P_rx = sensitivity: 10^((P_tx - PL(d0) - sensitivity) / (10 n)).
  const double range = std::pow(10.0, (20.0 - 46.7 + 88.0) / 30.0);
  EXPECT_NEAR(range, 110.4, 0.5);
  const RayCaster open(floorWorld());
  const Vec3d a(0.0, 0.0, 0.6);
  EXPECT_TRUE(linkBetween(config, a, a + Vec3d(range - 0.5, 0, 0), open).up);
  EXPECT_FALSE(linkBetween(config, a, a + Vec3d(range + 0.5, 0, 0), open).up);
  EXPECT_FALSE(linkBetween(config, a, a + Vec3d(150, 0, 0), open).up);
  // Near the edge the link is slow and lossy; close by it is fast and clean.
  const RadioLink edge = linkBudget(config, range - 0.5, 0);
  const RadioLink close = linkBudget(config, 3.0, 0);
  EXPECT_EQ(edge.rate_mbps, 6.0);
  EXPECT_EQ(close.rate_mbps, 54.0);
  EXPECT_GT(edge.loss_probability, 0.5);
  EXPECT_NEAR(close.loss_probability, config.loss_floor, 1e-6);
  EXPECT_GT(edge.latency_s, close.latency_s);
  EXPECT_NEAR(close.transferTime_s(1'000'000), close.latency_s + 8e6 / (54e6 * 0.6), 1e-12);
  // Loss and rate are monotone in the margin.
  double previous_loss = 0.0, previous_rate = 1e9;
  for (double d = 1.0; d < range; d += 0.5) {
    const RadioLink link = linkBudget(config, d, 0);
    EXPECT_LE(link.rate_mbps, previous_rate);
    EXPECT_GE(link.loss_probability, 0.0);
    EXPECT_LE(link.loss_probability, 1.0);
    previous_rate = link.rate_mbps;
    EXPECT_GE(link.loss_probability, previous_loss);
    previous_loss = link.loss_probability;
  }
}

TEST(Radio, PacketLossIsDeterministicAndMatchesItsProbability) {
  const RadioConfig config;
  const RadioLink link = linkBudget(config, 95.0, 0);  // a lossy link near the edge
  ASSERT_TRUE(link.up);
  ASSERT_GT(link.loss_probability, 0.05);
  const int packets = 100'000;
  int lost = 0;
  for (int i = 0; i < packets; ++i) lost += !link.deliver(77, i);
  const double sigma = std::sqrt(link.loss_probability * (1 - link.loss_probability) / packets);
  EXPECT_NEAR(double(lost) / packets, link.loss_probability, 4 * sigma);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(link.deliver(77, i), link.deliver(77, i));
}

TEST(Radio, ModelKeepsASymmetricMatrixOnASchedule) {
  WorldMesh mesh = floorWorld();
  mesh.append(wall(5.0, 5.2));
  mesh.append(wall(8.0, 8.2));
  const RayCaster world(mesh);
  const RadioConfig config;  // 5 Hz
  const SimClock clock;      // 1 ms
  // Robots 0 and 1 see each other; robot 2 is behind two walls.
  const std::vector<Vec3d> antennas = {Vec3d(0, 0, 0.6), Vec3d(3, 2, 0.6), Vec3d(30, 0, 0.6)};
  RadioModel model(config, 3, 123, clock.step_ns());
  RadioModel twin(config, 3, 123, clock.step_ns());
  int updates = 0;
  for (std::int64_t tick = 0; tick < 1000; ++tick) {
    updates += model.update(tick, antennas, world);
    twin.update(tick, antennas, world);
  }
  EXPECT_EQ(updates, 5);
  EXPECT_TRUE(model.connected(0, 1));
  EXPECT_FALSE(model.connected(0, 2));
  EXPECT_FALSE(model.connected(1, 2));
  for (RobotId a = 0; a < 3; ++a)
    for (RobotId b = 0; b < 3; ++b) {
      EXPECT_EQ(model.link(a, b).up, model.link(b, a).up);
      EXPECT_EQ(model.link(a, b).rx_power_dbm, model.link(b, a).rx_power_dbm);
    }
  EXPECT_EQ(model.linkBetween(antennas[0], antennas[1], world).margin_db,
            model.link(0, 1).margin_db);
  // Same seed, same deliveries; the two directions draw independently.
  int differ = 0;
  for (std::uint64_t packet = 0; packet < 2000; ++packet) {
    EXPECT_EQ(model.deliver(0, 1, packet), twin.deliver(0, 1, packet));
    EXPECT_FALSE(model.deliver(0, 2, packet));
  }
  // A lossy pair shows independent directions.
  const std::vector<Vec3d> far = {Vec3d(0, -8, 0.6), Vec3d(4.9, -8, 0.6), Vec3d(-100, -8, 0.6)};
  RadioModel lossy(config, 3, 9, clock.step_ns());
  lossy.recompute(far, RayCaster(floorWorld()));
  for (std::uint64_t packet = 0; packet < 2000; ++packet)
    differ += lossy.deliver(0, 2, packet) != lossy.deliver(2, 0, packet);
  EXPECT_GT(differ, 0);
  std::string error;
  RadioConfig bad;
  bad.rate_tiers = {{0, 6}, {0, 9}};
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("rate_tiers"), std::string::npos);
}

}  // namespace
}  // namespace hobos::sim
