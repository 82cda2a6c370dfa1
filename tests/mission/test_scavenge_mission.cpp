// The scavenger hunt in two small rooms joined by a door: two robots split the plan, cover
// their regions among walking people, recognize the two objects by SIFT and report them near
// their true positions; bad worlds give clear errors.

#include <gtest/gtest.h>

#include <algorithm>

#include "hobos/core/error.h"
#include "hobos/mission/scavenge_mission.h"
#include "support/two_rooms.h"

namespace hobos::mission {
namespace {

// Two rooms without a pillar, two robots in the first, an object in each room.
sim::World twoRooms() {
  sim::World world = test::twoRooms(
      {{"r1", Vec3d(1.2, 1.2, 0), 0.0}, {"r2", Vec3d(1.2, 3.8, 0), 0.0}}, /*pillar=*/false);
  world.objects = {{"red_box", Vec3d(4.0, 3.5, 0.15), Vec3d::Constant(0.3), 0.4},
                   {"blue_box", Vec3d(9.5, 1.5, 0.15), Vec3d::Constant(0.3), -0.7}};
  return world;
}

TEST(ScavengeMission, TwoRobotsFindBothObjectsAmongPeople) {
  ScavengeMissionConfig config;
  config.robots = 2;
  config.people = 2;
  config.max_time_s = 400.0;
  // Open-loop HMMs beside the robots' own: one with the same (the paper's) neighbours, one
  // with views linked within 1 m.
  config.compare_hmm_neighbours = {{0.0, M_PI}, {1.0, M_PI}};
  const ScavengeMissionResult r = runScavengeMission(twoRooms(), config);
  std::printf("  %s after %.1f s (wall %.1f s)\n", r.end_reason.c_str(), r.sim_time_s,
              r.wall_time_s);
  for (const ObjectReport& o : r.objects)
    std::printf("  %s: found %d at %.1f s by %d, %.2f m off\n", o.name.c_str(), int(o.found),
                o.time_s, o.robot, o.error_m);
  for (const ScavengerRun& run : r.robots)
    std::printf(
        "  %s: region %d (%d squares), %zu/%zu stops reached, %zu done, %.1f m, %zu repairs\n",
        run.name.c_str(), run.region, run.region_squares,
        agent::countStops(run.stops_done, agent::StopOutcome::kReached), run.tour_world.size(),
        run.stops_done.size(), run.distance_m, run.replans);
  for (const ScavengerRun& run : r.robots) {
    const LocalizationCounts seen = countLocalization(run.localization_log);
    std::printf(
        "  %s: first run %.0f s, %zu views, %zu locations; HMM right %zu/%zu, same place "
        "%zu (naive %zu, %zu), %zu fixes, %zu refused; %.2f m RMS off (odometry %.2f m)\n",
        run.name.c_str(), run.first_run_s, run.map_views, run.map_locations, seen.hmm_right,
        seen.images, seen.hmm_same_place, seen.naive_right, seen.naive_same_place, seen.fixes,
        run.fixes_refused, run.localization.rmse_m, run.odometry_localization.rmse_m);
  }
  for (const ScavengerRun& run : r.robots)
    std::printf("  %s: open-loop HMMs right %zu (paper's neighbours), %zu (views within 1 m)\n",
                run.name.c_str(), run.hmm_right_by_neighbours.at(0),
                run.hmm_right_by_neighbours.at(1));
  EXPECT_TRUE(r.deployment.contiguous);
  EXPECT_NE(r.robots[0].region, r.robots[1].region);
  for (const ScavengerRun& run : r.robots) EXPECT_EQ(run.bumps, 0u) << run.name;
  for (const ObjectReport& o : r.objects) {
    EXPECT_TRUE(o.found) << o.name;
    EXPECT_LT(o.error_m, 1.0) << o.name;
  }
  EXPECT_EQ(r.end_reason, "every object found and known to every robot");
  EXPECT_GE(r.all_found_s, 0.0);
  // Vision localization against the first run's views: the HMM's location is mostly the right
  // one, and the pose stays near the truth.
  for (const ScavengerRun& run : r.robots) {
    const LocalizationCounts seen = countLocalization(run.localization_log);
    EXPECT_GT(run.map_locations, 2U) << run.name;
    // Every image the robot took in the hunt was localized.
    ASSERT_GT(seen.images, 20U) << run.name;
    EXPECT_EQ(seen.images, run.images) << run.name;
    EXPECT_GE(double(seen.hmm_right), 0.7 * double(seen.images)) << run.name;
    for (const LocalizationRecord& l : run.localization_log) {  // the right one is the same place
      EXPECT_TRUE(l.hmm_same_place || l.hmm_location != l.right_location) << run.name;
      EXPECT_TRUE(l.naive_same_place || l.naive_location != l.right_location) << run.name;
    }
    EXPECT_GT(seen.fixes, seen.images / 2) << run.name;
    EXPECT_LT(run.localization.rmse_m, 0.2) << run.name;
    // The open-loop HMM with the robot's own neighbours is the robot's HMM, image by image.
    EXPECT_EQ(run.hmm_right_by_neighbours.at(0), seen.hmm_right) << run.name;
  }
  // Found objects spread over HOBOSnet: each robot knows both at the end.
  for (const ScavengerRun& run : r.robots) EXPECT_EQ(run.objects_known, 2U) << run.name;
}

TEST(ScavengeMission, RobotsThatDivideThePlanThemselvesFindBothObjectsByOdometry) {
  ScavengeMissionConfig config;
  config.robots = 2;
  config.people = 2;
  config.max_time_s = 400.0;
  config.localization = ScavengeLocalization::kOdometry;
  config.deployment_mode = DeploymentMode::kDistributed;
  const ScavengeMissionResult r = runScavengeMission(twoRooms(), config);
  std::printf("  agreed %d after %.1f s (%llu frames), imbalance %.3f; %s after %.1f s\n",
              int(r.deployment_agreed), r.deployment_time_s,
              static_cast<unsigned long long>(r.deployment_frames), r.deployment.imbalance,
              r.end_reason.c_str(), r.sim_time_s);
  // The robots agree over HOBOSnet before the hunt, on two contiguous regions as equal as the
  // plan's squares allow: ceil(N / 2) against floor(N / 2).
  EXPECT_TRUE(r.deployment_agreed);
  EXPECT_GT(r.deployment_time_s, 0.0);
  EXPECT_GT(r.deployment_frames, 0u);
  EXPECT_GE(r.deployment_squares_carried, r.deployment_piece_transfers);  // one or more each
  EXPECT_TRUE(r.deployment.contiguous);
  const int squares = r.floor_plan.freeCount();
  EXPECT_DOUBLE_EQ(r.deployment.imbalance, double((squares + 1) / 2) / double(squares / 2));
  EXPECT_NE(r.robots[0].region, r.robots[1].region);
  for (const ObjectReport& o : r.objects) {
    EXPECT_TRUE(o.found) << o.name;
    EXPECT_LT(o.error_m, 1.0) << o.name;
  }
  EXPECT_EQ(r.end_reason, "every object found and known to every robot");
  // By odometry alone: no first run and no view map.
  for (const ScavengerRun& run : r.robots) {
    EXPECT_EQ(run.first_run_s, 0.0) << run.name;
    EXPECT_EQ(run.map_views, 0u) << run.name;
    EXPECT_DOUBLE_EQ(run.localization.rmse_m, run.odometry_localization.rmse_m) << run.name;
  }
}

TEST(ScavengeMission, WorldsWithoutObjectsOrStartsAreRefused) {
  ScavengeMissionConfig config;
  config.robots = 2;
  sim::World no_objects = twoRooms();
  no_objects.objects.clear();
  EXPECT_THROW((void)runScavengeMission(no_objects, config), InputError);
  config.robots = 3;
  EXPECT_THROW((void)runScavengeMission(twoRooms(), config), InputError);
  config.robots = 2;
  config.tour_stride = 0;
  EXPECT_THROW((void)runScavengeMission(twoRooms(), config), InputError);
  // A compared HMM's links out of range: named.
  ScavengeMissionConfig compared;
  std::string error;
  EXPECT_TRUE(compared.isValid(&error)) << error;
  compared.compare_hmm_neighbours = {{1.0, M_PI}, {-0.5, M_PI}};
  EXPECT_FALSE(compared.isValid(&error));
  EXPECT_NE(error.find("compare_hmm_neighbours"), std::string::npos) << error;
  compared.compare_hmm_neighbours = {{1.0, 4.0}};
  EXPECT_FALSE(compared.isValid(&error));
  EXPECT_THROW((void)runScavengeMission(twoRooms(), compared), InputError);
}

}  // namespace
}  // namespace hobos::mission
