#pragma once
// The small world of the simulated-mission tests: an 8 m x 5 m room, 2.5 m high, with a
// pillar in the middle, two robot starts and a loop route round the pillar.

#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/world.h"

namespace hobos::test {

inline sim::World smallRoom() {
  sim::World world;
  world.name = "small_room";
  world.mesh = sim::boxMesh(Vec3d(0, 0, 0), Vec3d(8, 5, 2.5), "room", /*inward=*/true);
  world.mesh.append(sim::boxMesh(Vec3d(3.8, 2.2, 0), Vec3d(4.4, 2.8, 2.5), "pillar"));
  world.explore_box.extend(Vec3d(0, 0, 0));
  world.explore_box.extend(Vec3d(8, 5, 2.5));
  world.robot_starts = {{"r1", Vec3d(1.5, 1.2, 0), 0.0}, {"r2", Vec3d(6.5, 3.8, 0), M_PI}};
  world.routes = {sim::Route{"loop",
                             {Eigen::Vector2d(1.5, 1.2), Eigen::Vector2d(6.5, 1.2),
                              Eigen::Vector2d(6.5, 3.8), Eigen::Vector2d(1.5, 3.8)},
                             true}};
  return world;
}

}  // namespace hobos::test
