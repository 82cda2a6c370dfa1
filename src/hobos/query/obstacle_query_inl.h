#pragma once
// Template part of obstacle_query.h.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hobos::query {

namespace detail {

// Visits the voxels of one block whose local indices lie in [lo, hi] and whose world centre
// is in the box.
template <typename Accept, typename Visit>
bool visitBlockVoxels(const tsdf::Block& block, const tsdf::BlockIndex& index,
                      const manifold::Patch& patch, const Vec3i& lo, const Vec3i& hi,
                      const Aabb& box_world, Accept& accept, Visit& visit) {
  const Vec3i first = index * tsdf::kBlockVoxels;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const tsdf::Voxel& voxel = block.at(x, y, z);
        if (voxel.weight <= 0.0f || !accept(voxel)) continue;
        const Vec3d c_patch = patch.tsdf.voxelCenter(first + Vec3i(x, y, z));
        const Vec3d c_world = patch.T_world_patch * c_patch;
        if (!box_world.contains(c_world)) continue;
        if (visit(voxel, c_world)) return true;
      }
    }
  }
  return false;
}

}  // namespace detail

template <typename Accept, typename Visit>
bool forEachVoxelInBox(const manifold::ManifoldMap& map, const Aabb& box_world, Accept&& accept,
                       Visit&& visit) {
  if (box_world.empty()) return false;
  for (const manifold::Patch* patch : map.allPatches()) {
    if (patch->tsdf.numBlocks() == 0) continue;
    if (patch->worldBounds().intersection(box_world).empty()) continue;
    const Aabb box_patch = box_world.transformed(patch->T_world_patch.inverse());
    const double s = patch->tsdf.voxelSize();
    // Voxel index range (patch frame) of voxel centres that may lie in the box.
    const Vec3d vlo_d = (box_patch.min / s - Vec3d::Constant(0.5)).array().ceil();
    const Vec3d vhi_d = (box_patch.max / s - Vec3d::Constant(0.5)).array().floor();
    const Aabb layer_box = patch->bounds_patch;
    const Vec3d llo = (layer_box.min / s).array().floor(), lhi = (layer_box.max / s).array().ceil();
    const Vec3d clo = vlo_d.cwiseMax(llo), chi = vhi_d.cwiseMin(lhi);
    if ((clo.array() > chi.array()).any()) continue;
    const Vec3i vlo = clo.cast<int>(), vhi = chi.cast<int>();
    const tsdf::BlockIndex blo = tsdf::blockOfVoxel(vlo), bhi = tsdf::blockOfVoxel(vhi);
    const Vec3i bspan = bhi - blo + Vec3i::Ones();
    const double range_blocks = double(bspan.x()) * bspan.y() * bspan.z();
    auto visitBlock = [&](const tsdf::BlockIndex& index, const tsdf::Block& block) {
      const Vec3i first = index * tsdf::kBlockVoxels;
      const Vec3i lo = (vlo - first).cwiseMax(Vec3i::Zero());
      const Vec3i hi = (vhi - first).cwiseMin(Vec3i::Constant(tsdf::kBlockVoxels - 1));
      if ((lo.array() > hi.array()).any()) return false;
      return detail::visitBlockVoxels(block, index, *patch, lo, hi, box_world, accept, visit);
    };
    if (range_blocks <= double(patch->tsdf.numBlocks())) {
      for (int bz = blo.z(); bz <= bhi.z(); ++bz)
        for (int by = blo.y(); by <= bhi.y(); ++by)
          for (int bx = blo.x(); bx <= bhi.x(); ++bx) {
            const tsdf::BlockIndex index(bx, by, bz);
            const tsdf::Block* block = patch->tsdf.findBlock(index);
            if (block && visitBlock(index, *block)) return true;
          }
    } else {
      for (const auto& [index, block] : patch->tsdf.blocks())
        if (visitBlock(index, *block)) return true;
    }
  }
  return false;
}

}  // namespace hobos::query
