#pragma once
// The world file (YAML): which world, where the robots start, what they look for, and the box
// they explore. Exactly one of world, mesh, gazebo_model and gazebo_world names the geometry:
//
//   name: my_carpark            # optional; the generator's or the file's name otherwise
//   world: carpark              # a generator (world_generators.h), with
//   seed: 3                     #   its seed (default 0)
//   # mesh: meshes/hall.obj     # a mesh file, with optional
//   # scale: 0.01               #   unit scale (default 1) and
//   # y_up: true                #   axis flag (default false; COLLADA files declare their own)
//   # gazebo_model: models/cafe # a Gazebo model folder, or
//   # gazebo_world: worlds/small_warehouse.world
//   # gazebo_geometry: visual   #   visual (default) or collision
//   # model_paths: [models]     #   more folders holding Gazebo models
//   # apply_collada_up_axis: false  # Gazebo ignores COLLADA's <up_axis> (world_loader.h)
//   explore_box: {min: [0, 0, 0], max: [22, 15, 2.5]}
//   robot_radius: 0.25          # the footprint checked against the geometry (default 0.25 m)
//   robots:
//     - {name: r1, position: [1, 1], yaw_deg: 0}      # position [x, y] or [x, y, z]
//     - {name: r2, position: [3, 1, 0], yaw_rad: 1.57}
//   objects:
//     - {name: red_box, position: [5, 3, 0.15], size: [0.3, 0.3, 0.3], yaw_deg: 0}
//
// robots, objects and explore_box replace the generator's when given. A loaded mesh has no
// robot starts of its own, so `robots` is then required; its explore box defaults to the
// mesh's bounds. Relative paths are taken from the world file's folder.

#include <filesystem>
#include <string>

#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world.h"

namespace hobos::io {

// Reads and checks a world file. Throws InputError naming the file, line and column for
// unknown keys, wrong types and bad values; naming the path of a missing or unreadable mesh;
// and naming the robot whose footprint (a circle of robot_radius, 0.1 m to 1 m above its
// position) meets the geometry or that starts inside a closed solid.
[[nodiscard]] sim::World loadWorldFile(const std::filesystem::path& path);

// The check loadWorldFile makes for each robot, with a ray caster over `mesh`: an empty string
// if the robot's footprint is free, otherwise why not (e.g. "its footprint meets 'pillar_s01'
// 0.12 m from its centre"). Horizontal rays of length radius_m from the centre at several
// heights find geometry inside the footprint; rays that all leave through the back of the
// faces they hit (triangles wind counter-clockwise seen from outside) find a closed solid.
[[nodiscard]] std::string robotStartProblem(const sim::RayCaster& caster,
                                            const sim::WorldMesh& mesh,
                                            const sim::RobotStart& start, double radius_m);

}  // namespace hobos::io
