#include "hobos/query/occupancy_grid.h"

#include <cmath>
#include <stdexcept>

namespace hobos::query {

OccupancyGrid3D::OccupancyGrid3D(const Vec3d& origin_world, const Vec3i& size, double resolution_m)
    : origin_(origin_world),
      size_(size),
      resolution_(resolution_m),
      cells_(std::size_t(size.x()) * std::size_t(size.y()) * std::size_t(size.z()),
             CellState::kUnknown) {}

std::vector<std::int8_t> OccupancyGrid2D::rosValues() const {
  std::vector<std::int8_t> out(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    out[i] = cells[i] == CellState::kFree ? 0 : cells[i] == CellState::kOccupied ? 100 : -1;
  return out;
}

OccupancyGrid3D buildOccupancyGrid(const manifold::ManifoldMap& map, const Aabb& box_world,
                                   const OccupancyGridConfig& config) {
  const double res = config.resolution_m;
  if (!(std::isfinite(res) && res > 0.0) || config.subsamples_per_axis < 1 ||
      config.subsamples_per_axis > 16)
    throw std::invalid_argument("occupancy grid: resolution and sub-samples must be positive");
  if (!box_world.min.allFinite() || !box_world.max.allFinite() || box_world.empty())
    throw std::invalid_argument("occupancy grid: the box must be finite and not empty");
  if (!(std::isfinite(config.safety_margin_m) && config.safety_margin_m >= 0.0))
    throw std::invalid_argument("occupancy grid: the safety margin must be >= 0");
  const Vec3d cells_d = ((box_world.max - box_world.min) / res).array().ceil().max(1.0);
  if (cells_d.prod() > double(1 << 28))
    throw std::invalid_argument("occupancy grid: too many cells");
  OccupancyGrid3D grid(box_world.min, cells_d.cast<int>(), res);
  const Vec3i size = grid.size();

  const int n = config.subsamples_per_axis;
  const double sub = res / n;
  const double occupied_below = 0.5 * std::sqrt(3.0) * sub;
  std::vector<Vec3i> occupied;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Vec3i cell(x, y, z);
        const Vec3d corner = grid.origin() + cell.cast<double>() * res;
        bool observed = false, hit = false;
        for (int k = 0; k < n && !hit; ++k)
          for (int j = 0; j < n && !hit; ++j)
            for (int i = 0; i < n && !hit; ++i) {
              const auto s = map.sample(corner + Vec3d(i + 0.5, j + 0.5, k + 0.5) * sub);
              if (!s || s->weight < config.min_weight) continue;
              observed = true;
              hit = s->distance_m < occupied_below;
            }
        if (hit) occupied.push_back(cell);
        grid.set(cell, hit        ? CellState::kOccupied
                       : observed ? CellState::kFree
                                  : CellState::kUnknown);
      }

  // Inflation by the safety margin (cells whose centres are within the margin).
  const int r = int(std::floor(config.safety_margin_m / res));
  if (r > 0) {
    std::vector<Vec3i> offsets;
    for (int dz = -r; dz <= r; ++dz)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (Vec3d(dx, dy, dz).norm() * res <= config.safety_margin_m + 1e-9)
            offsets.emplace_back(dx, dy, dz);
    for (const Vec3i& cell : occupied)
      for (const Vec3i& offset : offsets) {
        const Vec3i c = cell + offset;
        if (grid.inside(c)) grid.set(c, CellState::kOccupied);
      }
  }
  return grid;
}

OccupancyGrid2D sliceHeightBand(const OccupancyGrid3D& grid, double z_min_m, double z_max_m) {
  OccupancyGrid2D out;
  out.origin = grid.origin();
  out.width = grid.size().x();
  out.height = grid.size().y();
  out.resolution_m = grid.resolution();
  out.cells.assign(std::size_t(out.width) * std::size_t(out.height), CellState::kUnknown);
  if (!(z_min_m <= z_max_m)) return out;
  out.origin.z() = z_min_m;
  for (int z = 0; z < grid.size().z(); ++z) {
    const double lo = grid.origin().z() + z * grid.resolution(), hi = lo + grid.resolution();
    if (hi < z_min_m || lo > z_max_m) continue;
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) {
        CellState& cell = out.cells[std::size_t(y) * std::size_t(out.width) + std::size_t(x)];
        const CellState s = grid.at({x, y, z});
        if (s == CellState::kOccupied || (s == CellState::kFree && cell == CellState::kUnknown))
          cell = s;
      }
  }
  return out;
}

}  // namespace hobos::query
