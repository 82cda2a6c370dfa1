#include "hobos/tsdf/weight_filter.h"

#include <vector>

namespace hobos::tsdf {

WeightFilterStats filterByWeight(TsdfLayer& layer, float min_weight) {
  WeightFilterStats stats;
  layer.beginChange();
  std::vector<BlockIndex> empty_blocks;
  for (auto& [index, block] : layer.blocks()) {
    bool changed = false, any_left = false;
    for (Voxel& voxel : block->voxels) {
      if (voxel.weight <= 0.0f) continue;
      if (voxel.weight < min_weight) {
        voxel = Voxel{};
        ++stats.removed_voxels;
        changed = true;
      } else {
        any_left = true;
      }
    }
    if (!any_left)
      empty_blocks.push_back(index);
    else if (changed)
      layer.markChanged(*block);
  }
  for (const BlockIndex& index : empty_blocks) layer.removeBlock(index);
  stats.removed_blocks = empty_blocks.size();
  return stats;
}

}  // namespace hobos::tsdf
