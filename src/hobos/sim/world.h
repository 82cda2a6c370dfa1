#pragma once
// A simulated world: its ground-truth geometry, the box the robots are to explore, where the
// robots start and the objects they are to find (plain data; world frame, metres, z up).

#include <string>
#include <vector>

#include "hobos/core/aabb.h"
#include "hobos/core/types.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

// A ground robot's start pose: its centre on the floor (z is the floor height under it)
// and its heading about the world's z axis (0 = facing +x).
struct RobotStart {
  std::string name;
  Vec3d position_world = Vec3d::Zero();
  double yaw_rad = 0.0;
};

// An object of the search task (HOBOS' scavenger hunt): a box of the given size whose
// centre is at position_world. It is not part of WorldMesh; whoever renders it adds it.
struct ObjectToFind {
  std::string name;
  Vec3d position_world = Vec3d::Zero();
  Vec3d size_m = Vec3d::Constant(0.3);
  double yaw_rad = 0.0;
};

// A scripted route on the floor: waypoints (x, y) in the world frame, driven in order; a
// closed route returns to its first waypoint.
struct Route {
  std::string name;
  std::vector<Eigen::Vector2d> waypoints_world;
  bool closed = true;
};

// A co-localization marker with a known pose in the common frame (landmark_sensor.h).
struct Landmark {
  std::string name;
  Transform T_world_landmark = Transform::Identity();
};

struct World {
  std::string name;
  WorldMesh mesh;
  Aabb explore_box;
  std::vector<RobotStart> robot_starts;
  std::vector<ObjectToFind> objects;
  std::vector<Route> routes;  // named routes the world offers (e.g. "loop")
  std::vector<Landmark> landmarks;
};

// The world's mesh with the objects to find added as boxes (each its own surface, so each
// gets its own texture): what the robots' sensors see.
[[nodiscard]] WorldMesh meshWithObjects(const World& world);

}  // namespace hobos::sim
