#pragma once
// Analytic scenes for the align tests: a furnished room, a single plane and a corridor, and
// the surface samples of patches filled from their exact SDF (tests/query/query_scene.h).

#include <cmath>
#include <random>

#include "hobos/align/surface_samples.h"
#include "query/query_scene.h"

namespace hobos::test {

// A 4 m x 3 m x 2.5 m room with a table-like box, a tall cabinet and a ball.
inline sim::AnalyticScene furnishedRoom() {
  sim::AnalyticScene scene;
  scene.add(sim::Room{Vec3d(-2.0, -1.5, 0.0), Vec3d(2.0, 1.5, 2.5)});
  scene.add(sim::Box{Vec3d(0.6, 0.2, -0.1), Vec3d(1.4, 1.0, 0.75)});
  scene.add(sim::Box{Vec3d(-1.6, -1.2, -0.1), Vec3d(-0.9, -0.5, 1.6)});
  scene.add(sim::Sphere{Vec3d(-0.4, 0.6, 1.1), 0.35});
  return scene;
}

inline Aabb box(const Vec3d& min, const Vec3d& max) {
  Aabb b;
  b.min = min;
  b.max = max;
  return b;
}

// The room's volume and a little beyond its walls.
inline Aabb roomRegion() { return box(Vec3d(-2.15, -1.65, -0.15), Vec3d(2.15, 1.65, 2.65)); }

// The floor z = 0 (free above).
inline sim::AnalyticScene singlePlane() {
  sim::AnalyticScene scene;
  scene.add(sim::Plane{Vec3d(0.0, 0.0, 1.0), 0.0});
  return scene;
}

// Two parallel walls at x = -1 and x = 1, and optionally a floor at z = 0.
inline sim::AnalyticScene corridor(bool with_floor) {
  sim::AnalyticScene scene;
  scene.add(sim::Plane{Vec3d(1.0, 0.0, 0.0), -1.0});   // free for x > -1
  scene.add(sim::Plane{Vec3d(-1.0, 0.0, 0.0), -1.0});  // free for x < 1
  if (with_floor) scene.add(sim::Plane{Vec3d(0.0, 0.0, 1.0), 0.0});
  return scene;
}

// Surface samples (patch frame) of a patch at T_world_patch filled with the scene's SDF over
// the world region, 5 cm voxels, 30 cm truncation.
inline align::PointCloud analyticSamples(const sim::AnalyticScene& scene,
                                         const Transform& T_world_patch, const Aabb& region_world,
                                         const align::SurfaceSamplingConfig& config = {}) {
  const auto patch = analyticPatch(scene, {1, 0}, T_world_patch, region_world, 0.05f, 0.3f);
  return align::surfaceSamples(*patch, config);
}

// A rigid transform with a rotation of `angle_rad` about a random axis and a translation of
// `translation_m` in a random direction.
inline Transform randomRigid(std::mt19937& rng, double translation_m, double angle_rad) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3d axis = Vec3d(normal(rng), normal(rng), normal(rng)).normalized();
  const Vec3d direction = Vec3d(normal(rng), normal(rng), normal(rng)).normalized();
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
  T.translation() = translation_m * direction;
  return T;
}

inline double rotationErrorRad(const Transform& a, const Transform& b) {
  const Mat3d R = a.linear() * b.linear().transpose();
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

}  // namespace hobos::test
