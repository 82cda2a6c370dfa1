#pragma once
// Surface points with normals of a patch, the input of patch alignment (paper 000, Section
// IV-C, Algorithm 1: "Extract the surfaces of each part in the overlapping area using marching
// cubes [20]").
//
// The points are the vertices of the marching-cubes mesh of the patch's TSDF (zero crossings
// of the distance, tsdf/marching_cubes.h) and the normals its vertex normals, which point
// towards free space (positive distance). Within a box only the blocks whose cubes overlap the
// box are meshed and only the vertices inside it are kept. Optional voxel-grid downsampling
// keeps one point per cell of `downsample_cell_m`: the vertex of the cell nearest the mean of
// the cell's vertices (an actual surface vertex, so a sample stays on the extracted surface),
// with its own normal. Points come in the order of the mesh vertices (deterministic).

#include <string>

#include "hobos/align/point_cloud.h"
#include "hobos/core/aabb.h"
#include "hobos/manifold/patch.h"
#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::align {

struct SurfaceSamplingConfig {
  float min_weight = 1e-6f;        // voxels below this weight are unobserved (> 0)
  double downsample_cell_m = 0.0;  // 0: every mesh vertex; > 0: one point per cell
  int num_threads = 1;             // marching cubes: 0 all cores (oneTBB), 1 single thread

  // False (and a reason in *error if given) when a field is out of range.
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// Samples of the whole layer, in the layer frame. Throws std::invalid_argument on an invalid
// config (as do the functions below).
[[nodiscard]] PointCloud surfaceSamples(const tsdf::TsdfLayer& layer,
                                        const SurfaceSamplingConfig& config = {});

// Samples of the layer inside `box_layer` (a box in the layer frame), in the layer frame.
// An empty or non-finite box gives no samples.
[[nodiscard]] PointCloud surfaceSamples(const tsdf::TsdfLayer& layer, const Aabb& box_layer,
                                        const SurfaceSamplingConfig& config = {});

// Samples of a patch, in the patch frame (transformed(samples, patch.T_world_patch) gives
// them in the world frame).
[[nodiscard]] PointCloud surfaceSamples(const manifold::Patch& patch,
                                        const SurfaceSamplingConfig& config = {});

// Samples of a patch whose world position lies in `box_world` (e.g. the overlap of two
// patches' world boxes), in the patch frame: the blocks meshed are those overlapping the
// world box brought into the patch frame, then each vertex is tested in the world frame.
[[nodiscard]] PointCloud surfaceSamplesInWorldBox(const manifold::Patch& patch,
                                                  const Aabb& box_world,
                                                  const SurfaceSamplingConfig& config = {});

// One point per cell of size cell_m (the vertex nearest the mean of the cell's points, with
// its normal), in the order of first appearance. Non-finite points are dropped. Throws
// std::invalid_argument unless cell_m is finite and > 0.
[[nodiscard]] PointCloud voxelDownsample(const PointCloud& cloud, double cell_m);

}  // namespace hobos::align
