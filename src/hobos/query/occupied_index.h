#pragma once
// World-frame index of the occupied voxel centres of every patch of a manifold map, in cubic
// cells of `cell_m`, kept up to date incrementally: update() re-indexes only the blocks
// changed since the last update (by the TSDF's generations), a whole patch only when its
// pose changed (alignment moved it), and drops the blocks of removed patches. The collision
// check of Eq. (4) then looks at a few cells instead of walking every overlapping patch.

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "hobos/manifold/manifold_map.h"

namespace hobos::query {

struct OccupiedIndexStats {
  std::size_t patches_reindexed = 0;  // new or moved patches (all blocks)
  std::size_t blocks_reindexed = 0;   // blocks (re-)read, in all patches
  std::size_t blocks_dropped = 0;     // of removed blocks and patches
};

class OccupiedIndex {
 public:
  using IsOccupied = std::function<bool(const tsdf::Voxel&)>;
  // cell_m must be positive and finite (std::invalid_argument otherwise).
  OccupiedIndex(double cell_m, IsOccupied is_occupied);

  // Brings the index up to date with the map.
  OccupiedIndexStats update(const manifold::ManifoldMap& map);

  // Calls visit(centre_world) for every indexed centre inside the box; stops (returning
  // true) when visit returns true.
  template <typename Visit>
  bool forEachInBox(const Aabb& box_world, Visit&& visit) const;

  [[nodiscard]] std::size_t size() const { return points_; }
  [[nodiscard]] double cellSize() const { return cell_m_; }

 private:
  struct Point {
    Vec3d centre_world;
    std::uint32_t slot;  // the (patch, block) it came from
  };
  struct BlockEntry {
    std::uint32_t slot;
    std::vector<Vec3i> cells;  // cells holding this block's points
  };
  struct PatchEntry {
    std::uint64_t generation = 0;
    Transform T_world_patch = Transform::Identity();
    std::unordered_map<tsdf::BlockIndex, BlockEntry, tsdf::BlockIndexHash> blocks;
    bool seen = false;
  };

  [[nodiscard]] Vec3i cellOf(const Vec3d& p) const {
    return (p / cell_m_).array().floor().cast<int>().matrix();
  }
  void addBlock(const manifold::Patch& patch, const tsdf::BlockIndex& index, PatchEntry& entry);
  void dropBlock(BlockEntry& block);

  double cell_m_;
  IsOccupied is_occupied_;
  std::unordered_map<Vec3i, std::vector<Point>, tsdf::BlockIndexHash> cells_;
  std::unordered_map<PatchKey, PatchEntry, PatchKeyHash> patches_;
  std::vector<std::uint32_t> free_slots_;
  std::uint32_t next_slot_ = 0;
  std::size_t points_ = 0;
};

template <typename Visit>
bool OccupiedIndex::forEachInBox(const Aabb& box_world, Visit&& visit) const {
  if (cells_.empty() || box_world.empty()) return false;
  const Vec3d lo_d = (box_world.min / cell_m_).array().floor();
  const Vec3d hi_d = (box_world.max / cell_m_).array().floor();
  const auto visitCell = [&](const std::vector<Point>& points) {
    for (const Point& p : points)
      if (box_world.contains(p.centre_world) && visit(p.centre_world)) return true;
    return false;
  };
  // A box larger than the index: walk the index instead.
  if ((hi_d - lo_d + Vec3d::Ones()).prod() > static_cast<double>(cells_.size())) {
    for (const auto& [cell, points] : cells_)
      if (visitCell(points)) return true;
    return false;
  }
  const Vec3i lo = lo_d.cast<int>(), hi = hi_d.cast<int>();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const auto it = cells_.find(Vec3i(x, y, z));
        if (it != cells_.end() && visitCell(it->second)) return true;
      }
  return false;
}

}  // namespace hobos::query
