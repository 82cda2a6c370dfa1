#include "hobos/align/patch_fusion.h"

#include <unordered_set>

#include "hobos/tsdf/integrator.h"
#include "hobos/tsdf/interpolation.h"

namespace hobos::align {

namespace {

bool observedAny(const tsdf::Block& block) {
  for (const tsdf::Voxel& v : block.voxels)
    if (v.weight > 0.0f) return true;
  return false;
}

// Trilinear interpolation over the observed voxels among the eight around the point, with
// their weights renormalized (equal to tsdf::interpolate when all eight are observed).
std::optional<tsdf::TsdfSample> interpolateObserved(const tsdf::TsdfLayer& layer,
                                                    const Vec3d& p_layer) {
  const Vec3d q = p_layer / double(layer.voxelSize()) - Vec3d::Constant(0.5);
  const Vec3d base_d = q.array().floor();
  const Vec3d f = q - base_d;
  const Vec3i base = base_d.cast<int>();
  double sum_w = 0.0, sum_d = 0.0, sum_weight = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3i offset((corner & 1) != 0, (corner & 2) != 0, (corner & 4) != 0);
    const tsdf::Voxel* v = layer.findVoxel(base + offset);
    if (v == nullptr || !(v->weight > 0.0f)) continue;
    double w = 1.0;
    for (int axis = 0; axis < 3; ++axis) w *= offset[axis] ? f[axis] : 1.0 - f[axis];
    sum_w += w;
    sum_d += w * v->distance_m;
    sum_weight += w * v->weight;
  }
  if (!(sum_w > 1e-12)) return std::nullopt;
  return tsdf::TsdfSample{float(sum_d / sum_w), float(sum_weight / sum_w)};
}

}  // namespace

FusionStats fusePatch(const manifold::Patch& source, manifold::Patch& target,
                      const FusionConfig& config) {
  FusionStats stats;
  const Transform T_target_source = target.T_world_patch.inverse() * source.T_world_patch;
  const Transform T_source_target = T_target_source.inverse();
  target.tsdf.beginChange();
  // The target blocks that may hold points of the source's observed blocks.
  std::unordered_set<tsdf::BlockIndex, tsdf::BlockIndexHash> touched, added;
  const double source_block = source.tsdf.blockSize();
  for (const auto& [index, block] : source.tsdf.blocks()) {
    if (!observedAny(*block)) continue;
    for (const tsdf::Voxel& v : block->voxels) stats.source_voxels += v.weight > 0.0f;
    Aabb box;
    box.min = index.cast<double>() * source_block;
    box.max = box.min + Vec3d::Constant(source_block);
    const Aabb in_target = box.transformed(T_target_source);
    const tsdf::BlockIndex lo = target.tsdf.blockIndexOf(in_target.min);
    const tsdf::BlockIndex hi = target.tsdf.blockIndexOf(in_target.max);
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const tsdf::BlockIndex b(x, y, z);
          if (!touched.insert(b).second) continue;
          if (target.tsdf.findBlock(b) == nullptr) added.insert(b);
        }
  }
  for (const tsdf::BlockIndex& b : touched) {
    tsdf::Block& block = target.tsdf.allocateBlock(b);
    bool changed = false;
    for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
      const Vec3d c_source =
          T_source_target * target.tsdf.voxelCenter(tsdf::globalVoxelIndex(b, i));
      const std::optional<tsdf::TsdfSample> s = config.partial_at_edges
                                                    ? interpolateObserved(source.tsdf, c_source)
                                                    : tsdf::interpolate(source.tsdf, c_source);
      if (!s || !(s->weight > 0.0f)) continue;
      tsdf::Voxel& voxel = block.voxels[i];
      (voxel.weight > 0.0f ? stats.voxels_fused : stats.voxels_added)++;
      // Eq. (1) with the interpolated measurement.
      tsdf::fuseMeasurement(voxel, s->distance_m, s->weight, config.max_weight);
      changed = true;
    }
    if (changed) target.tsdf.markChanged(block);
  }
  // Blocks that were created but received nothing go again.
  for (const tsdf::BlockIndex& b : added) {
    const tsdf::Block* block = target.tsdf.findBlock(b);
    if (block != nullptr && !observedAny(*block)) {
      target.tsdf.removeBlock(b);
    } else {
      ++stats.blocks_added;
    }
  }
  target.bounds_patch = target.tsdf.bounds();
  return stats;
}

}  // namespace hobos::align
