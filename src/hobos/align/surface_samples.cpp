#include "hobos/align/surface_samples.h"

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "hobos/tsdf/marching_cubes.h"

namespace hobos::align {
namespace {

using Accept = std::function<bool(const Vec3d& p_layer)>;

void checkConfig(const SurfaceSamplingConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
}

tsdf::MeshingConfig meshingConfig(const SurfaceSamplingConfig& config) {
  tsdf::MeshingConfig meshing;
  meshing.min_weight = config.min_weight;
  meshing.compute_normals = true;
  meshing.num_threads = config.num_threads;
  return meshing;
}

bool hasNaN(const Aabb& box) { return box.min.hasNaN() || box.max.hasNaN(); }

// The blocks whose marching cubes can produce a vertex inside box_layer. The cubes of block b
// join the voxel centres of b to those of the next block on each axis, so they span
// [origin + voxel / 2, origin + block + voxel / 2].
std::vector<tsdf::BlockIndex> blocksOverlapping(const tsdf::TsdfLayer& layer,
                                                const Aabb& box_layer) {
  std::vector<tsdf::BlockIndex> blocks;
  const double half_voxel = 0.5 * layer.voxelSize();
  for (const auto& [index, block] : layer.blocks()) {
    Aabb cubes;
    cubes.min = layer.blockOrigin(index).array() + half_voxel;
    cubes.max = cubes.min.array() + double(layer.blockSize());
    if (!cubes.intersection(box_layer).empty()) blocks.push_back(index);
  }
  return blocks;
}

// The mesh vertices (and normals) that `accept` keeps, downsampled if asked.
PointCloud samplesFromMesh(const TriangleMesh& mesh, const Accept& accept,
                           const SurfaceSamplingConfig& config) {
  PointCloud cloud;
  cloud.points.reserve(mesh.vertices.size());
  cloud.normals.reserve(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3d p = mesh.vertices[i].cast<double>();
    const Vec3d n = mesh.normals[i].cast<double>();
    if (!p.allFinite() || !n.allFinite() || n.squaredNorm() < 0.25) continue;
    if (accept && !accept(p)) continue;
    cloud.points.push_back(p);
    cloud.normals.push_back(n.normalized());
  }
  if (config.downsample_cell_m > 0.0) return voxelDownsample(cloud, config.downsample_cell_m);
  return cloud;
}

PointCloud samplesOfBlocks(const tsdf::TsdfLayer& layer,
                           const std::vector<tsdf::BlockIndex>& blocks, const Accept& accept,
                           const SurfaceSamplingConfig& config) {
  if (blocks.empty()) return {};
  return samplesFromMesh(tsdf::extractMesh(layer, blocks, meshingConfig(config)), accept, config);
}

}  // namespace

bool SurfaceSamplingConfig::isValid(std::string* error) const {
  std::string reason;
  if (!(min_weight > 0.0f) || !std::isfinite(min_weight))
    reason = "min_weight must be finite and > 0, got " + std::to_string(min_weight);
  else if (!(downsample_cell_m >= 0.0) || !std::isfinite(downsample_cell_m))
    reason = "downsample_cell_m must be finite and >= 0 (0: no downsampling), got " +
             std::to_string(downsample_cell_m);
  else if (num_threads < 0)
    reason = "num_threads must be 0 (all cores) or positive, got " + std::to_string(num_threads);
  if (reason.empty()) return true;
  if (error) *error = "SurfaceSamplingConfig: " + reason;
  return false;
}

PointCloud surfaceSamples(const tsdf::TsdfLayer& layer, const SurfaceSamplingConfig& config) {
  checkConfig(config);
  return samplesFromMesh(tsdf::extractMesh(layer, meshingConfig(config)), {}, config);
}

PointCloud surfaceSamples(const tsdf::TsdfLayer& layer, const Aabb& box_layer,
                          const SurfaceSamplingConfig& config) {
  checkConfig(config);
  if (box_layer.empty() || hasNaN(box_layer)) return {};
  return samplesOfBlocks(
      layer, blocksOverlapping(layer, box_layer),
      [&](const Vec3d& p) { return box_layer.contains(p); }, config);
}

PointCloud surfaceSamples(const manifold::Patch& patch, const SurfaceSamplingConfig& config) {
  return surfaceSamples(patch.tsdf, config);
}

PointCloud surfaceSamplesInWorldBox(const manifold::Patch& patch, const Aabb& box_world,
                                    const SurfaceSamplingConfig& config) {
  checkConfig(config);
  if (box_world.empty() || hasNaN(box_world) || !patch.T_world_patch.matrix().allFinite())
    return {};
  // Clipped to the patch's blocks first, so that an unbounded box stays finite when rotated.
  const Aabb clipped_world =
      box_world.intersection(patch.tsdf.bounds().transformed(patch.T_world_patch));
  if (clipped_world.empty()) return {};
  const Aabb box_patch = clipped_world.transformed(patch.T_world_patch.inverse());
  const Transform& T_world_patch = patch.T_world_patch;
  return samplesOfBlocks(
      patch.tsdf, blocksOverlapping(patch.tsdf, box_patch),
      [&](const Vec3d& p_patch) { return box_world.contains(T_world_patch * p_patch); }, config);
}

PointCloud voxelDownsample(const PointCloud& cloud, double cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m))
    throw std::invalid_argument("voxelDownsample: cell_m must be finite and > 0, got " +
                                std::to_string(cell_m));
  const bool with_normals = cloud.hasNormals();
  // Cell indices must fit an int: points farther than this many cells are dropped.
  constexpr double kMaxCells = 1e9;
  struct Cell {
    Vec3d sum = Vec3d::Zero();
    std::size_t count = 0;
    std::size_t best = 0;  // index into cloud of the chosen point
    double best_distance2 = std::numeric_limits<double>::infinity();
  };
  std::unordered_map<Vec3i, std::size_t, tsdf::BlockIndexHash> slot_of_cell;
  std::vector<Cell> cells;
  std::vector<std::size_t> slot_of_point(cloud.size(), std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3d scaled = cloud.points[i] / cell_m;
    if (!scaled.allFinite() || scaled.cwiseAbs().maxCoeff() >= kMaxCells) continue;
    const Vec3i key = scaled.array().floor().cast<int>();
    const auto [it, inserted] = slot_of_cell.try_emplace(key, cells.size());
    if (inserted) cells.emplace_back();
    cells[it->second].sum += cloud.points[i];
    ++cells[it->second].count;
    slot_of_point[i] = it->second;
  }
  // The point nearest its cell's mean (the first one on ties).
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (slot_of_point[i] == std::numeric_limits<std::size_t>::max()) continue;
    Cell& cell = cells[slot_of_point[i]];
    const double d2 = (cloud.points[i] - cell.sum / double(cell.count)).squaredNorm();
    if (d2 < cell.best_distance2) {
      cell.best_distance2 = d2;
      cell.best = i;
    }
  }
  PointCloud out;
  out.points.reserve(cells.size());
  if (with_normals) out.normals.reserve(cells.size());
  for (const Cell& cell : cells) {
    out.points.push_back(cloud.points[cell.best]);
    if (with_normals) out.normals.push_back(cloud.normals[cell.best]);
  }
  return out;
}

}  // namespace hobos::align
