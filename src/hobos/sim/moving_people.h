#pragma once
// People walking through a world (the HOBOS paper's crowded conference space): each walks a
// polyline of waypoints on the floor at a constant speed, there and back again (or round a
// closed route), as an upright cylinder. The simulator adds them to what the sensors see at
// each instant (peopleMesh); they are not part of the world's floor plan, so a robot learns of
// them only from its sensors, and they block its way for a while and then walk on.

#include <string>
#include <vector>

#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

struct Walker {
  std::string name;
  std::vector<Eigen::Vector2d> waypoints_world;  // at least one (one: standing still)
  double speed_mps = 1.0;
  double radius_m = 0.25;
  double height_m = 1.7;
  double floor_z_m = 0.0;
  bool closed = false;  // round the route; false: there and back again
};

// Where a walker is at time_s (x, y), starting at its first waypoint at t = 0.
[[nodiscard]] Eigen::Vector2d walkerPosition(const Walker& walker, double time_s);

// Every walker at time_s as a capped cylinder of `sides` faces, one surface per walker (named
// "person:<name>"); append it to the world's mesh for what the sensors see then.
[[nodiscard]] WorldMesh peopleMesh(const std::vector<Walker>& walkers, double time_s,
                                   int sides = 12);

}  // namespace hobos::sim
