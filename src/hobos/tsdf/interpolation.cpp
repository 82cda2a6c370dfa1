#include "hobos/tsdf/interpolation.h"

#include <cmath>

namespace hobos::tsdf {

std::optional<TsdfSample> interpolate(const TsdfLayer& layer, const Vec3d& point_layer_m) {
  // Voxel centres sit at (i + 0.5) * voxel_size: the lower neighbour is floor(p/s - 0.5).
  const Vec3d grid = point_layer_m / double(layer.voxelSize()) - Vec3d::Constant(0.5);
  const Vec3d lower = grid.array().floor();
  const Vec3d t = grid - lower;
  const VoxelIndex base = lower.cast<int>();
  double distance = 0.0, weight = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const VoxelIndex offset(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    const Voxel* voxel = layer.findVoxel(base + offset);
    if (!voxel || voxel->weight <= 0.0f) return std::nullopt;
    const double c = (offset.x() ? t.x() : 1.0 - t.x()) * (offset.y() ? t.y() : 1.0 - t.y()) *
                     (offset.z() ? t.z() : 1.0 - t.z());
    distance += c * voxel->distance_m;
    weight += c * voxel->weight;
  }
  return TsdfSample{float(distance), float(weight)};
}

std::optional<TsdfSample> nearestVoxel(const TsdfLayer& layer, const Vec3d& point_layer_m) {
  const VoxelIndex index = (point_layer_m / double(layer.voxelSize())).array().floor().cast<int>();
  const Voxel* voxel = layer.findVoxel(index);
  if (!voxel || voxel->weight <= 0.0f) return std::nullopt;
  return TsdfSample{voxel->distance_m, voxel->weight};
}

}  // namespace hobos::tsdf
