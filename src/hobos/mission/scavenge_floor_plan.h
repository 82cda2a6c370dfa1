#pragma once
// The floor plan the scavengers receive (HOBOS paper: "teams were provided with floor plans"),
// on the two grids the mission uses: the deployment squares that the Potts model divides
// (deploy::FloorPlan, free or blocked) and the D* Lite grid that the robots navigate
// (plan::GridMap, free, occupied or unknown). It comes from the world's occupancy slice or
// from a 2-D map in the map_server format, resampled to both grids.

#include <string>

#include "hobos/core/aabb.h"
#include "hobos/deploy/floor_plan.h"
#include "hobos/io/map_server_file.h"
#include "hobos/mission/scavenge_mission.h"
#include "hobos/plan/grid_map.h"
#include "hobos/sim/world.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::mission {

struct ScavengeFloorPlan {
  deploy::FloorPlan squares;  // the deployment squares: free ones are divided among the robots
  double square_m = 0.0;
  double squares_origin_x_m = 0.0, squares_origin_y_m = 0.0;  // min corner of square (0, 0)
  plan::GridMap nav;  // D* Lite's grid, its geometry set (origin and cell size)

  // The centre of a deployment square, world frame (x, y).
  [[nodiscard]] Eigen::Vector2d squareCenter(int x, int y) const {
    return {squares_origin_x_m + (x + 0.5) * square_m, squares_origin_y_m + (y + 0.5) * square_m};
  }
};

// The world's surface between slice_min_m and slice_max_m above slice_box.min.z, over
// slice_box's x-y extent: a square (a cell) is blocked when the surface passes through its
// column. Every cell is known.
[[nodiscard]] ScavengeFloorPlan worldSliceFloorPlan(const sim::WorldMesh& mesh,
                                                    const Aabb& slice_box,
                                                    const ScavengeMissionConfig& config);

// A map_server map in the world frame, resampled to squares of square_m and D* cells of
// nav_cell_m from the map's origin over its extent. A target cell is occupied when any map cell
// it overlaps is occupied (as the slice blocks a cell that a wall touches); otherwise it is free
// when at least half its area is known free, and unknown when not (including what lies beyond
// the map). Unknown cells are traversable for D* Lite, which the paper runs optimistic about
// the unknown ("we employ the optimistic one"), but they are not deployment squares: a region
// of unknown floor is not a region the fleet knows it can search, and its squares would count
// in the areas the Potts model equalizes. The map's resolution may be finer or coarser than
// the squares (a coarse map only makes thick walls). Throws InputError naming `name` for an
// empty or inconsistent map, a rotated origin (yaw not 0), no free cell, no free deployment
// square, and grids too large to hold.
[[nodiscard]] ScavengeFloorPlan mapServerFloorPlan(const io::MapServerMap& map, double square_m,
                                                   double nav_cell_m, const std::string& name);

// The plan the mission gives its robots: config.floor_plan when it has one (checked against the
// first config.robots starts of the world: each must lie on the plan and not on an occupied
// cell, and the plan's free squares must hold a region per robot), else the world's slice.
// Throws InputError naming config.floor_plan_name and the robot for those problems.
[[nodiscard]] ScavengeFloorPlan scavengeFloorPlan(const sim::World& world, const Aabb& slice_box,
                                                  const ScavengeMissionConfig& config);

// Deployment squares as a map_server map (free or occupied), at their own resolution, with the
// world position of square (0, 0)'s corner.
[[nodiscard]] io::MapServerMap squaresAsMapServer(const deploy::FloorPlan& squares, double square_m,
                                                  double origin_x_m, double origin_y_m);

}  // namespace hobos::mission
