#include "hobos/mission/scavenge_floor_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hobos/core/error.h"
#include "hobos/deploy/deployment.h"
#include "hobos/sim/occupancy_slice.h"

namespace hobos::mission {

namespace {

// Larger grids than this are refused rather than allocated (a 10 km square at 0.1 m is 1e10).
constexpr double kMaxGridCells = 1e8;
// Below this, a target cell's edge meeting a map cell's edge counts as no overlap.
constexpr double kEdgeEps = 1e-9;

enum class Resampled : std::uint8_t { kFree, kOccupied, kUnknown };

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

std::string metres(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof(text), "(%.2f, %.2f) m", x, y);
  return text;
}

// A grid of target cells of cell_m over the map's extent, from its origin.
struct TargetGrid {
  int width = 0, height = 0;
};

TargetGrid targetGrid(const io::MapServerMap& map, double cell_m, const std::string& name,
                      const char* what) {
  const double w = std::ceil(map.width * map.resolution_m / cell_m - kEdgeEps);
  const double h = std::ceil(map.height * map.resolution_m / cell_m - kEdgeEps);
  if (w * h > kMaxGridCells)
    throw InputError("floor plan " + name + ": " + std::to_string(map.width) + " x " +
                     std::to_string(map.height) + " cells of " + number(map.resolution_m) +
                     " m make too many " + what + " of " + number(cell_m) + " m");
  return {std::max(1, int(w)), std::max(1, int(h))};
}

// What the target cell (tx, ty) of cell_m shows (see mapServerFloorPlan): its overlap with each
// map cell, in map cell units.
Resampled resample(const io::MapServerMap& map, double cell_m, int tx, int ty) {
  const double scale = cell_m / map.resolution_m;
  const double u0 = tx * scale, u1 = (tx + 1) * scale;
  const double v0 = ty * scale, v1 = (ty + 1) * scale;
  const int x_begin = std::max(0, int(std::floor(u0 + kEdgeEps)));
  const int x_end = std::min(map.width, int(std::ceil(u1 - kEdgeEps)));
  const int y_begin = std::max(0, int(std::floor(v0 + kEdgeEps)));
  const int y_end = std::min(map.height, int(std::ceil(v1 - kEdgeEps)));
  double free_area = 0.0;
  for (int y = y_begin; y < y_end; ++y) {
    const double ly = std::min(v1, y + 1.0) - std::max(v0, double(y));
    for (int x = x_begin; x < x_end; ++x) {
      const std::int8_t cell = map.cells[std::size_t(y) * std::size_t(map.width) + std::size_t(x)];
      if (cell == io::kMapOccupied) return Resampled::kOccupied;
      if (cell == io::kMapFree) free_area += (std::min(u1, x + 1.0) - std::max(u0, double(x))) * ly;
    }
  }
  return free_area >= 0.5 * scale * scale ? Resampled::kFree : Resampled::kUnknown;
}

}  // namespace

ScavengeFloorPlan worldSliceFloorPlan(const sim::WorldMesh& mesh, const Aabb& slice_box,
                                      const ScavengeMissionConfig& config) {
  ScavengeFloorPlan out;
  const sim::OccupancySlice plan_slice = sim::occupancySlice(
      mesh, slice_box, config.plan_square_m, config.slice_min_m, config.slice_max_m);
  out.squares = deploy::FloorPlan(plan_slice.width, plan_slice.height);
  for (int y = 0; y < plan_slice.height; ++y)
    for (int x = 0; x < plan_slice.width; ++x)
      out.squares.setFree(x, y, !plan_slice.isBlocked(x, y));
  out.square_m = config.plan_square_m;
  out.squares_origin_x_m = plan_slice.origin_x_m;
  out.squares_origin_y_m = plan_slice.origin_y_m;
  const sim::OccupancySlice nav_slice = sim::occupancySlice(mesh, slice_box, config.nav_cell_m,
                                                            config.slice_min_m, config.slice_max_m);
  out.nav = plan::GridMap(nav_slice.width, nav_slice.height);
  out.nav.setGeometry(config.nav_cell_m, nav_slice.origin_x_m, nav_slice.origin_y_m);
  for (int y = 0; y < nav_slice.height; ++y)
    for (int x = 0; x < nav_slice.width; ++x)
      if (nav_slice.isBlocked(x, y)) out.nav.set({x, y}, plan::CellState::kOccupied);
  return out;
}

ScavengeFloorPlan mapServerFloorPlan(const io::MapServerMap& map, double square_m,
                                     double nav_cell_m, const std::string& name) {
  if (map.width <= 0 || map.height <= 0 ||
      map.cells.size() != std::size_t(map.width) * std::size_t(map.height))
    throw InputError("floor plan " + name + ": empty, or its cells do not match its size");
  if (!(std::isfinite(map.resolution_m) && map.resolution_m > 0.0) ||
      !std::isfinite(map.origin_x_m) || !std::isfinite(map.origin_y_m))
    throw InputError("floor plan " + name + ": resolution or origin is not valid");
  if (!(square_m > 0.0) || !(nav_cell_m > 0.0))
    throw InputError("floor plan " + name + ": square and cell sizes must be > 0");
  // A rotated plan would need its grids rotated too: the squares' rows would not follow the
  // world's axes, and neither would D* Lite's. Not supported; the map's frame is the world's.
  if (map.origin_yaw_rad != 0.0)
    throw InputError("floor plan " + name + ": origin yaw " + number(map.origin_yaw_rad) +
                     " rad; only plans aligned with the world's axes (yaw 0) are supported");
  if (std::none_of(map.cells.begin(), map.cells.end(),
                   [](std::int8_t c) { return c == io::kMapFree; }))
    throw InputError("floor plan " + name + ": no free cell (all occupied or unknown)");

  ScavengeFloorPlan out;
  out.square_m = square_m;
  out.squares_origin_x_m = map.origin_x_m;
  out.squares_origin_y_m = map.origin_y_m;
  const TargetGrid squares = targetGrid(map, square_m, name, "deployment squares");
  out.squares = deploy::FloorPlan(squares.width, squares.height);
  for (int y = 0; y < squares.height; ++y)
    for (int x = 0; x < squares.width; ++x)
      out.squares.setFree(x, y, resample(map, square_m, x, y) == Resampled::kFree);
  if (out.squares.freeCount() == 0)
    throw InputError("floor plan " + name + ": no free deployment square of " + number(square_m) +
                     " m (none is at least half known free without an occupied cell)");

  const TargetGrid cells = targetGrid(map, nav_cell_m, name, "D* Lite cells");
  out.nav = plan::GridMap(cells.width, cells.height);
  out.nav.setGeometry(nav_cell_m, map.origin_x_m, map.origin_y_m);
  for (int y = 0; y < cells.height; ++y)
    for (int x = 0; x < cells.width; ++x)
      if (const Resampled r = resample(map, nav_cell_m, x, y); r != Resampled::kFree)
        out.nav.set({x, y}, r == Resampled::kOccupied ? plan::CellState::kOccupied
                                                      : plan::CellState::kUnknown);
  return out;
}

ScavengeFloorPlan scavengeFloorPlan(const sim::World& world, const Aabb& slice_box,
                                    const ScavengeMissionConfig& config) {
  if (!config.floor_plan) return worldSliceFloorPlan(world.mesh, slice_box, config);
  const io::MapServerMap& map = *config.floor_plan;
  const std::string& name = config.floor_plan_name;
  ScavengeFloorPlan out = mapServerFloorPlan(map, config.plan_square_m, config.nav_cell_m, name);
  // The robots' starts, on the map's own cells (what its author drew).
  const int robots = std::min(config.robots, int(world.robot_starts.size()));
  for (int i = 0; i < robots; ++i) {
    const sim::RobotStart& s = world.robot_starts[std::size_t(i)];
    const std::string robot = s.name.empty() ? "robot" + std::to_string(i) : s.name;
    const double x = s.position_world.x(), y = s.position_world.y();
    const double u = std::floor((x - map.origin_x_m) / map.resolution_m);
    const double v = std::floor((y - map.origin_y_m) / map.resolution_m);
    if (!(u >= 0.0 && v >= 0.0 && u < map.width && v < map.height))
      throw InputError("floor plan " + name + " does not cover " + robot + "'s start at " +
                       metres(x, y) + " (the plan spans " + metres(map.origin_x_m, map.origin_y_m) +
                       " to " +
                       metres(map.origin_x_m + map.width * map.resolution_m,
                              map.origin_y_m + map.height * map.resolution_m) +
                       ")");
    const int cx = int(u), cy = int(v);
    if (map.cells[std::size_t(cy) * std::size_t(map.width) + std::size_t(cx)] == io::kMapOccupied)
      throw InputError("floor plan " + name + " has " + robot + "'s start at " + metres(x, y) +
                       " on an occupied cell (column " + std::to_string(cx) + ", row " +
                       std::to_string(map.height - 1 - cy) + " of its image)");
  }
  // A region per robot in the part the fleet deploys over.
  try {
    (void)deploy::deploymentRegion(out.squares, config.robots, config.deployment.disconnected);
  } catch (const InputError& e) {
    throw InputError("floor plan " + name + " at " + number(config.plan_square_m) +
                     " m squares: " + e.what());
  }
  return out;
}

io::MapServerMap squaresAsMapServer(const deploy::FloorPlan& squares, double square_m,
                                    double origin_x_m, double origin_y_m) {
  io::MapServerMap map;
  map.width = squares.width();
  map.height = squares.height();
  map.resolution_m = square_m;
  map.origin_x_m = origin_x_m;
  map.origin_y_m = origin_y_m;
  for (int s = 0; s < squares.size(); ++s)
    map.cells.push_back(squares.isFree(s) ? io::kMapFree : io::kMapOccupied);
  return map;
}

}  // namespace hobos::mission
