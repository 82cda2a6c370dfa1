// The floor plan the scavengers receive (mission/scavenge_floor_plan.h): the world's own slice
// written as a map_server file and read back gives the same squares, D* grid and deployment;
// the resampling rules of a finer map; bad plans refused with their reasons; and a mission on a
// plan that is wrong both ways (a wall the world does not have, a pillar it does not show).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/deployment.h"
#include "hobos/io/map_server_file.h"
#include "hobos/mission/scavenge_floor_plan.h"
#include "hobos/sim/mesh_shapes.h"
#include "support/temp_folder.h"
#include "support/two_rooms.h"

namespace hobos::mission {
namespace {

sim::World twoRooms(bool pillar = true) {
  return test::twoRooms({{"r1", Vec3d(1.2, 1.2, 0), 0.0}, {"r2", Vec3d(1.2, 3.8, 0), 0.0}}, pillar);
}

// The box the mission slices: the world's box from the robots' floor up.
Aabb sliceBox(const sim::World& world) {
  Aabb box = world.explore_box;
  box.min.z() = world.robot_starts.front().position_world.z();
  return box;
}

// The deployment squares as a map_server map (free or occupied), at their own resolution.
io::MapServerMap squaresAsMap(const ScavengeFloorPlan& plan) {
  return squaresAsMapServer(plan.squares, plan.square_m, plan.squares_origin_x_m,
                            plan.squares_origin_y_m);
}

// D* Lite's grid as a map_server map, at its own resolution.
io::MapServerMap navAsMap(const ScavengeFloorPlan& plan) {
  io::MapServerMap map;
  map.width = plan.nav.width();
  map.height = plan.nav.height();
  map.resolution_m = plan.nav.resolution();
  const Eigen::Vector2d corner =
      plan.nav.centerOf({0, 0}) - Eigen::Vector2d::Constant(0.5 * plan.nav.resolution());
  map.origin_x_m = corner.x();
  map.origin_y_m = corner.y();
  for (int i = 0; i < plan.nav.size(); ++i) {
    const plan::CellState s = plan.nav.state(plan.nav.cell(i));
    map.cells.push_back(s == plan::CellState::kFree       ? io::kMapFree
                        : s == plan::CellState::kOccupied ? io::kMapOccupied
                                                          : io::kMapUnknown);
  }
  return map;
}

// Written to a file and read back, as `hobos scavenge --floor-plan` reads it.
io::MapServerMap throughFile(const io::MapServerMap& map, const std::filesystem::path& yaml) {
  io::writeMapServer(yaml, map);
  return io::readMapServer(yaml);
}

std::vector<plan::CellState> states(const plan::GridMap& grid) {
  std::vector<plan::CellState> out;
  for (int i = 0; i < grid.size(); ++i) out.push_back(grid.state(grid.cell(i)));
  return out;
}

TEST(ScavengeFloorPlan, TheWorldsSliceThroughAFileGivesTheSameDeployment) {
  const test::TempFolder dir("hobos_scavenge_plan");
  const sim::World world = twoRooms();
  ScavengeMissionConfig config;
  config.robots = 2;
  const ScavengeFloorPlan slice = scavengeFloorPlan(world, sliceBox(world), config);
  ASSERT_GT(slice.squares.freeCount(), 600);  // 12 m x 5 m less the walls and the pillar

  config.floor_plan = throughFile(squaresAsMap(slice), dir.path() / "squares.yaml");
  config.floor_plan_name = "squares.yaml";
  const ScavengeFloorPlan received = scavengeFloorPlan(world, sliceBox(world), config);
  EXPECT_EQ(received.squares.toRows(), slice.squares.toRows());
  EXPECT_EQ(received.squareCenter(7, 3), slice.squareCenter(7, 3));
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    deploy::DeploymentConfig deployment;
    deployment.seed = seed;
    const deploy::Deployment a = deploy::deployAgents(slice.squares, 2, deployment);
    const deploy::Deployment b = deploy::deployAgents(received.squares, 2, deployment);
    EXPECT_EQ(a.agent_squares, b.agent_squares);
    EXPECT_EQ(a.equalized.label, b.equalized.label);
  }

  // D* Lite's grid the same way, from a map at its resolution.
  config.floor_plan = throughFile(navAsMap(slice), dir.path() / "nav.yaml");
  const ScavengeFloorPlan nav = scavengeFloorPlan(world, sliceBox(world), config);
  ASSERT_EQ(nav.nav.width(), slice.nav.width());
  ASSERT_EQ(nav.nav.height(), slice.nav.height());
  EXPECT_EQ(nav.nav.resolution(), slice.nav.resolution());
  EXPECT_EQ(nav.nav.centerOf({5, 9}), slice.nav.centerOf({5, 9}));
  EXPECT_EQ(states(nav.nav), states(slice.nav));
}

// 11 x 10 cells of 5 cm (0.55 m x 0.5 m) from (1, 2): to 25 cm squares and 10 cm D* cells.
TEST(ScavengeFloorPlan, AFinerMapIsResampled) {
  io::MapServerMap map;
  map.width = 11;
  map.height = 10;
  map.resolution_m = 0.05;
  map.origin_x_m = 1.0;
  map.origin_y_m = 2.0;
  map.cells.assign(110, io::kMapFree);
  auto cell = [&](int x, int y) -> std::int8_t& { return map.cells[std::size_t(y * 11 + x)]; };
  cell(4, 4) = io::kMapOccupied;  // one occupied cell blocks square (0, 0)
  for (int i = 0; i < 12; ++i) cell(i % 5, 5 + i / 5) = io::kMapUnknown;      // (0, 1): 13/25 free
  for (int i = 0; i < 13; ++i) cell(5 + i % 5, 5 + i / 5) = io::kMapUnknown;  // (1, 1): 12/25
  const ScavengeFloorPlan plan = mapServerFloorPlan(map, 0.25, 0.1, "fine.yaml");
  // Three squares across: the third holds one column of the map (a fifth of it known).
  EXPECT_EQ(plan.squares.toRows(), (std::vector<std::string>{"#.#", ".##"}));
  EXPECT_DOUBLE_EQ(plan.squareCenter(0, 0).x(), 1.125);
  EXPECT_DOUBLE_EQ(plan.squareCenter(0, 0).y(), 2.125);
  // D* cells of 2 x 2 map cells: the occupied one, unknown ones (optimistic, traversable), and
  // the last column, half beyond the map: its half inside is free, so it is free.
  ASSERT_EQ(plan.nav.width(), 6);
  ASSERT_EQ(plan.nav.height(), 5);
  EXPECT_EQ(plan.nav.state({2, 2}), plan::CellState::kOccupied);
  EXPECT_EQ(plan.nav.state({0, 0}), plan::CellState::kFree);
  EXPECT_EQ(plan.nav.state({0, 3}), plan::CellState::kUnknown);
  EXPECT_TRUE(plan.nav.traversable({0, 3}));
  EXPECT_EQ(plan.nav.state({5, 0}), plan::CellState::kFree);
  EXPECT_EQ(plan.nav.cellAt(1.01, 2.01)->x, 0);

  // A coarser map (0.5 m cells): each square lies in one cell and takes its state.
  io::MapServerMap coarse;
  coarse.width = 3;
  coarse.height = 1;
  coarse.resolution_m = 0.5;
  coarse.cells = {io::kMapFree, io::kMapOccupied, io::kMapUnknown};
  const ScavengeFloorPlan thick = mapServerFloorPlan(coarse, 0.25, 0.1, "coarse.yaml");
  EXPECT_EQ(thick.squares.toRows(), (std::vector<std::string>{"..####", "..####"}));
  EXPECT_EQ(thick.nav.state({4, 2}), plan::CellState::kFree);
  EXPECT_EQ(thick.nav.state({5, 2}), plan::CellState::kOccupied);
  EXPECT_EQ(thick.nav.state({10, 2}), plan::CellState::kUnknown);
}

std::string refusal(const sim::World& world, const ScavengeMissionConfig& config) {
  try {
    (void)scavengeFloorPlan(world, sliceBox(world), config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ScavengeFloorPlan, BadPlansAreRefusedWithTheirReasons) {
  const sim::World world = twoRooms();
  ScavengeMissionConfig config;
  config.robots = 2;
  config.floor_plan_name = "plan.yaml";
  io::MapServerMap good;  // 12 m x 5 m of 0.1 m cells, all free
  good.width = 120;
  good.height = 50;
  good.resolution_m = 0.1;
  good.cells.assign(6000, io::kMapFree);
  config.floor_plan = good;
  EXPECT_EQ(refusal(world, config), "");

  io::MapServerMap bad = good;
  bad.width = 0;
  bad.height = 0;
  bad.cells.clear();
  config.floor_plan = bad;
  EXPECT_TRUE(contains(refusal(world, config), "plan.yaml: empty")) << refusal(world, config);
  bad = good;
  bad.cells.pop_back();
  config.floor_plan = bad;
  EXPECT_TRUE(contains(refusal(world, config), "do not match its size"));
  bad = good;
  bad.origin_yaw_rad = 0.3;
  config.floor_plan = bad;
  EXPECT_TRUE(contains(refusal(world, config), "yaw 0.3 rad"));
  bad = good;
  bad.cells.assign(6000, io::kMapUnknown);
  config.floor_plan = bad;
  EXPECT_TRUE(contains(refusal(world, config), "plan.yaml: no free cell"));
  // Free cells, but no square of 0.25 m half free: one free cell in nine.
  for (int i = 0; i < 6000; ++i)
    bad.cells[std::size_t(i)] = (i % 3 == 0 && (i / 120) % 3 == 0) ? io::kMapFree : io::kMapUnknown;
  config.floor_plan = bad;
  EXPECT_TRUE(contains(refusal(world, config), "no free deployment square"));

  // The robots' starts: r2 at (1.2, 3.8) beyond a plan 3 m high; r1 at (1.2, 1.2) on a wall.
  bad = good;
  bad.height = 30;
  bad.cells.resize(3600);
  config.floor_plan = bad;
  EXPECT_TRUE(
      contains(refusal(world, config), "plan.yaml does not cover r2's start at (1.20, 3.80)"))
      << refusal(world, config);
  bad = good;
  for (const int x : {11, 12})
    for (const int y : {11, 12}) bad.cells[std::size_t(y * 120 + x)] = io::kMapOccupied;
  config.floor_plan = bad;
  EXPECT_TRUE(contains(refusal(world, config), "r1's start at (1.20, 1.20) m on an occupied cell"))
      << refusal(world, config);

  // More robots than free squares: two squares free (both starts on unknown floor).
  bad = good;
  bad.cells.assign(6000, io::kMapUnknown);
  for (int y = 20; y < 23; ++y)  // 0.5 m x 0.3 m from (5, 2): squares (20, 8) and (21, 8)
    for (int x = 50; x < 55; ++x) bad.cells[std::size_t(y * 120 + x)] = io::kMapFree;
  config.floor_plan = bad;
  config.robots = 1;
  EXPECT_EQ(refusal(world, config), "");
  sim::World three = world;
  three.robot_starts.push_back({"r3", Vec3d(2.0, 2.0, 0), 0.0});
  config.robots = 3;
  EXPECT_TRUE(contains(refusal(three, config), "3 agents but only 2 free squares"))
      << refusal(three, config);

  // The mission refuses it before it starts.
  sim::World with_objects = world;
  with_objects.objects = {{"red_box", Vec3d(4.0, 3.5, 0.15), Vec3d::Constant(0.3), 0.4}};
  config.robots = 2;
  config.floor_plan = good;
  config.floor_plan->origin_x_m = 20.0;
  try {
    (void)runScavengeMission(with_objects, config);
    ADD_FAILURE() << "a plan far from the starts was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "plan.yaml does not cover r1's start")) << e.what();
  }
}

// The world has the pillar (3.0-3.6, 2.0-2.6) that the plan does not show, and the plan a wall
// that the world does not have (x 8.0-8.2, y 3.0-5.0). The robots plan round the wall that is
// not there, sense the pillar that is and repair their paths (D* Lite), and find both objects.
TEST(ScavengeFloorPlan, AMissionOnAPlanThatIsWrongBothWays) {
  sim::World world = twoRooms(/*pillar=*/true);
  world.objects = {{"red_box", Vec3d(4.0, 3.5, 0.15), Vec3d::Constant(0.3), 0.4},
                   {"blue_box", Vec3d(9.5, 1.5, 0.15), Vec3d::Constant(0.3), -0.7}};
  sim::World drawn = twoRooms(/*pillar=*/false);
  drawn.mesh.append(sim::boxMesh(Vec3d(8.0, 3.0, 0), Vec3d(8.2, 5.0, 1.6), "extra_wall"));
  ScavengeMissionConfig config;
  config.robots = 2;
  config.people = 0;
  config.max_time_s = 400.0;
  const ScavengeFloorPlan drawn_plan = scavengeFloorPlan(drawn, sliceBox(drawn), config);
  config.floor_plan = navAsMap(drawn_plan);
  config.floor_plan_name = "drawn plan";

  const ScavengeMissionResult r = runScavengeMission(world, config);
  std::printf("  %s after %.1f s (wall %.1f s)\n", r.end_reason.c_str(), r.sim_time_s,
              r.wall_time_s);
  std::size_t repairs = 0;
  for (const ScavengerRun& run : r.robots) {
    std::printf(
        "  %s: region %d (%d squares), %zu/%zu stops reached, %zu done, %.1f m, %zu repairs\n",
        run.name.c_str(), run.region, run.region_squares,
        agent::countStops(run.stops_done, agent::StopOutcome::kReached), run.tour_world.size(),
        run.stops_done.size(), run.distance_m, run.replans);
    EXPECT_EQ(run.bumps, 0u) << run.name;
    repairs += run.replans;
  }
  // The deployment squares follow the plan: the extra wall is blocked, the pillar free.
  const auto square = [&](double x, double y) {
    return r.floor_plan.index(int((x - r.plan_origin_x_m) / config.plan_square_m),
                              int((y - r.plan_origin_y_m) / config.plan_square_m));
  };
  EXPECT_FALSE(r.floor_plan.isFree(square(8.1, 4.0)));
  EXPECT_TRUE(r.floor_plan.isFree(square(3.3, 2.3)));
  EXPECT_TRUE(r.deployment.contiguous);
  EXPECT_GT(repairs, 0u);
  for (const ObjectReport& o : r.objects) {
    EXPECT_TRUE(o.found) << o.name;
    EXPECT_LT(o.error_m, 1.0) << o.name;
  }
}

}  // namespace
}  // namespace hobos::mission
