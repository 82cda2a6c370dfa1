#pragma once
// The small world of the mission tests: 12 m x 5 m, 1.6 m high, a wall across at x = 6 with a
// 1.4 m door, optionally a pillar in the first room, and the robot starts given.

#include <vector>

#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/world.h"

namespace hobos::test {

inline sim::World twoRooms(std::vector<sim::RobotStart> starts, bool pillar = true) {
  sim::World world;
  world.name = "two_rooms";
  world.mesh = sim::boxMesh(Vec3d(0, 0, 0), Vec3d(12, 5, 1.6), "rooms", /*inward=*/true);
  world.mesh.append(sim::boxMesh(Vec3d(5.9, 0, 0), Vec3d(6.1, 1.8, 1.6), "wall_south"));
  world.mesh.append(sim::boxMesh(Vec3d(5.9, 3.2, 0), Vec3d(6.1, 5, 1.6), "wall_north"));
  if (pillar) world.mesh.append(sim::boxMesh(Vec3d(3.0, 2.0, 0), Vec3d(3.6, 2.6, 1.6), "pillar"));
  world.explore_box.extend(Vec3d(0, 0, 0));
  world.explore_box.extend(Vec3d(12, 5, 1.6));
  world.robot_starts = std::move(starts);
  return world;
}

}  // namespace hobos::test
