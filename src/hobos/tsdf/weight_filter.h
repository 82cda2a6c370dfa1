#pragma once
// The weight filter applied when a patch terminates (paper 000, Section IV-A): voxels with a
// weight under a threshold are deleted, then blocks left without observed voxels.

#include <cstddef>

#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::tsdf {

struct WeightFilterStats {
  std::size_t removed_voxels = 0;
  std::size_t removed_blocks = 0;
};

WeightFilterStats filterByWeight(TsdfLayer& layer, float min_weight);

}  // namespace hobos::tsdf
