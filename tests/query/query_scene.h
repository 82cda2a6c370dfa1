#pragma once
// A manifold map filled directly with an analytic SDF (a sphere and a wall) in two patches
// with different poses, for the query tests.

#include <algorithm>
#include <memory>

#include "hobos/manifold/manifold_map.h"
#include "hobos/sim/analytic_scene.h"

namespace hobos::test {

inline sim::AnalyticScene sphereAndWall() {
  sim::AnalyticScene scene;
  scene.add(sim::Sphere{Vec3d(0.02, -0.01, 0.03), 0.4});
  scene.add(sim::Plane{Vec3d(-1.0, 0.0, 0.0), -1.2});  // free for x < 1.2
  return scene;
}

// Fills a patch with the clamped SDF at every voxel whose world centre lies in `region`.
inline std::unique_ptr<manifold::Patch> analyticPatch(const sim::AnalyticScene& scene, PatchKey key,
                                                      const Transform& T_world_patch,
                                                      const Aabb& region, float voxel_m,
                                                      float truncation_m) {
  auto patch = std::make_unique<manifold::Patch>(key, T_world_patch, voxel_m);
  patch->active = false;
  const Aabb box = region.transformed(T_world_patch.inverse());
  const Vec3i lo = (box.min / voxel_m).array().floor().cast<int>();
  const Vec3i hi = (box.max / voxel_m).array().ceil().cast<int>();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const tsdf::VoxelIndex v(x, y, z);
        const Vec3d c_world = T_world_patch * patch->tsdf.voxelCenter(v);
        if (!region.contains(c_world)) continue;
        tsdf::Block& block = patch->tsdf.allocateBlock(tsdf::blockOfVoxel(v));
        const Vec3i local = v - tsdf::blockOfVoxel(v) * tsdf::kBlockVoxels;
        tsdf::Voxel& voxel = block.at(local.x(), local.y(), local.z());
        const double d = scene.signedDistance(c_world);
        voxel.distance_m = float(std::clamp(d, -double(truncation_m), double(truncation_m)));
        voxel.weight = 1.0f;
      }
  return patch;
}

// Two patches: one at the identity for x < 0.2, one rotated and shifted for x > -0.2 (in
// the public map, as if from robot 2), over [-1.6, 1.6] x [-1.2, 1.2] x [-0.8, 0.8].
inline manifold::ManifoldMap analyticMap(const sim::AnalyticScene& scene, float voxel_m = 0.05f,
                                         float truncation_m = 0.3f) {
  manifold::PrivateMapConfig config;
  config.voxel_size_m = voxel_m;
  config.integrator.truncation_m = truncation_m;
  manifold::ManifoldMap map(1, config);
  Aabb left, right;
  left.min = Vec3d(-1.6, -1.2, -0.8);
  left.max = Vec3d(0.2, 1.2, 0.8);
  right.min = Vec3d(-0.2, -1.2, -0.8);
  right.max = Vec3d(1.6, 1.2, 0.8);
  map.privateMap().insert(
      analyticPatch(scene, {1, 0}, Transform::Identity(), left, voxel_m, truncation_m));
  Transform T = Transform::Identity();
  T.linear() = (Eigen::AngleAxisd(0.5, Vec3d::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Vec3d(0.013, 0.31, -0.07);
  map.publicMap().insert(analyticPatch(scene, {2, 0}, T, right, voxel_m, truncation_m));
  return map;
}

}  // namespace hobos::test
