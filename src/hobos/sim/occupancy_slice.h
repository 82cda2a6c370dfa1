#pragma once
// A floor plan from the world: its surface sliced between two heights above the floor and
// projected onto a grid of square cells over a box (x, y). A cell is blocked when the world's
// surface passes through its column within [z_min, z_max]: walls, furniture legs and sides,
// car bodies. What a building's floor plan shows, and what the HOBOS robots are given.

#include <cstdint>
#include <vector>

#include "hobos/core/aabb.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

struct OccupancySlice {
  double origin_x_m = 0.0, origin_y_m = 0.0;  // the min corner of cell (0, 0)
  double cell_m = 0.0;
  int width = 0, height = 0;          // cells along x and y
  std::vector<std::uint8_t> blocked;  // 1 when blocked; row-major, x fastest

  [[nodiscard]] bool isBlocked(int x, int y) const {
    return x < 0 || y < 0 || x >= width || y >= height ||
           blocked[std::size_t(y) * std::size_t(width) + std::size_t(x)] != 0;
  }
  // The centre of a cell, world frame (x, y).
  [[nodiscard]] Eigen::Vector2d center(int x, int y) const {
    return {origin_x_m + (x + 0.5) * cell_m, origin_y_m + (y + 0.5) * cell_m};
  }
};

// The slice of `mesh` over box's x-y extent (the grid starts at box.min and has
// ceil(extent / cell_m) cells per axis), between box.min.z + z_min_m and box.min.z + z_max_m.
// Requires cell_m > 0, z_min_m < z_max_m and a non-empty box (asserted).
[[nodiscard]] OccupancySlice occupancySlice(const WorldMesh& mesh, const Aabb& box, double cell_m,
                                            double z_min_m, double z_max_m);

}  // namespace hobos::sim
