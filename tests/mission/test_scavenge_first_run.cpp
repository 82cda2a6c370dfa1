// The scavenger hunt's first run (mission/scavenge_first_run.h): a robot drives its tour once
// with known poses and keeps a view every second. What its infrared pair does not see, its
// bumper must: a crate below the beams across the way stopped the first run for good at the
// contact (in the office, 7.3 m in 900 s) until the first run, like the hunt, backed off and
// went round.

#include <gtest/gtest.h>

#include "hobos/mission/scavenge_first_run.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/ray_caster.h"
#include "support/room_plan.h"

namespace hobos::mission {
namespace {

using test::roomPlan;

FirstRun firstRunPast(bool crate) {
  sim::WorldMesh world = sim::boxMesh(Vec3d(0.05, 0.05, 0), Vec3d(7.95, 3.95, 1.5), "room", true);
  // 7 cm high, below the infrared beams (10 cm), across the straight line to the stop.
  if (crate) world.append(sim::boxMesh(Vec3d(3.3, 1.4, 0.0), Vec3d(3.7, 2.6, 0.07), "crate"));
  const sim::RayCaster building(world);
  sim::ColorCameraConfig camera;
  camera.width_px = 320;
  camera.height_px = 240;
  FirstRunConfig config;
  config.max_time_s = 200.0;
  return driveFirstRun(building, roomPlan(), {{6.5, 2.0}}, {0.8, 2.0, 0.0}, {}, {},
                       sim::ColorCamera(camera), robotFromCamera(0.45), config, 1);
}

TEST(ScavengeFirstRun, BacksOffFromWhatItBumpsAndFinishesItsTour) {
  const FirstRun open = firstRunPast(false);
  const FirstRun blocked = firstRunPast(true);
  std::printf("  open: %.1f s, %.1f m, %zu bumps; crate: %.1f s, %.1f m, %zu bumps, %zu views\n",
              open.time_s, open.distance_m, open.bumps, blocked.time_s, blocked.distance_m,
              blocked.bumps, std::size_t(blocked.map->viewCount()));
  EXPECT_TRUE(open.tour_done);
  EXPECT_EQ(open.bumps, 0U);
  ASSERT_TRUE(blocked.tour_done);
  EXPECT_GE(blocked.bumps, 1U);
  EXPECT_GT(blocked.distance_m, open.distance_m);  // round the crate
  // A view every second of the run, but the blank ones.
  EXPECT_EQ(std::size_t(blocked.map->viewCount()) + blocked.blank_images, blocked.images);
  EXPECT_NEAR(double(blocked.images), blocked.time_s, 1.0);
}

}  // namespace
}  // namespace hobos::mission
