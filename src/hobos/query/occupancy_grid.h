#pragma once
// Occupancy grids exported from the TSDF (paper 000, Section IV-D: 20 cm cells with safety
// margins): a 3-D grid over a box, and a 2-D slice over a height band.

#include <cstdint>
#include <vector>

#include "hobos/manifold/manifold_map.h"

namespace hobos::query {

enum class CellState : std::uint8_t { kFree, kOccupied, kUnknown };

struct OccupancyGridConfig {
  double resolution_m = 0.2;     // paper: 20 cm
  double safety_margin_m = 0.0;  // occupied cells are inflated by this radius
  int subsamples_per_axis = 3;   // TSDF samples per cell: n^3 sub-cell centres
  float min_weight = 1e-6f;      // a sample counts as observed from this weight
};

class OccupancyGrid3D {
 public:
  OccupancyGrid3D() = default;
  // Cells of side resolution_m from origin (min corner), all unknown.
  OccupancyGrid3D(const Vec3d& origin_world, const Vec3i& size, double resolution_m);

  [[nodiscard]] const Vec3d& origin() const { return origin_; }
  [[nodiscard]] const Vec3i& size() const { return size_; }
  [[nodiscard]] double resolution() const { return resolution_; }
  [[nodiscard]] bool inside(const Vec3i& cell) const {
    return (cell.array() >= 0).all() && (cell.array() < size_.array()).all();
  }
  [[nodiscard]] CellState at(const Vec3i& cell) const { return cells_[linear(cell)]; }
  void set(const Vec3i& cell, CellState state) { cells_[linear(cell)] = state; }
  [[nodiscard]] Vec3d cellCenter(const Vec3i& cell) const {
    return origin_ + (cell.cast<double>().array() + 0.5).matrix() * resolution_;
  }
  [[nodiscard]] const std::vector<CellState>& cells() const { return cells_; }

 private:
  [[nodiscard]] std::size_t linear(const Vec3i& c) const {
    return std::size_t(c.x()) + std::size_t(size_.x()) * (c.y() + std::size_t(size_.y()) * c.z());
  }
  Vec3d origin_ = Vec3d::Zero();
  Vec3i size_ = Vec3i::Zero();
  double resolution_ = 0.2;
  std::vector<CellState> cells_;
};

struct OccupancyGrid2D {
  Vec3d origin = Vec3d::Zero();  // world position of the min corner of cell (0, 0)
  int width = 0, height = 0;     // cells along x and y
  double resolution_m = 0.2;
  std::vector<CellState> cells;  // row-major, row 0 at the lowest y

  [[nodiscard]] CellState at(int x, int y) const {
    return cells[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
  // ROS nav_msgs/OccupancyGrid values: 0 free, 100 occupied, -1 unknown.
  [[nodiscard]] std::vector<std::int8_t> rosValues() const;
};

// A cell is unknown if no sub-sample of it is observed; occupied if any observed sub-sample
// has a TSDF distance below half the sub-cell diagonal (the surface may pass through its
// sub-cell); free otherwise. Occupied cells are then inflated by the safety margin. Throws
// std::invalid_argument for a non-positive resolution or sub-sample count, a non-finite or
// empty box, or more than 2^28 cells.
[[nodiscard]] OccupancyGrid3D buildOccupancyGrid(const manifold::ManifoldMap& map,
                                                 const Aabb& box_world,
                                                 const OccupancyGridConfig& config);

// The cells whose z range overlaps [z_min_m, z_max_m]: occupied if any of them is occupied,
// else free if any is free, else unknown. An empty band gives an all-unknown slice.
[[nodiscard]] OccupancyGrid2D sliceHeightBand(const OccupancyGrid3D& grid, double z_min_m,
                                              double z_max_m);

}  // namespace hobos::query
