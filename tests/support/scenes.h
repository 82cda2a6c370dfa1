#pragma once
// Small analytic scenes and camera paths shared by the tests.

#include <cmath>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/sim/analytic_scene.h"

namespace hobos::test {

inline PinholeIntrinsics smallCamera(int width = 160, int height = 120) {
  PinholeIntrinsics K;
  K.width_px = width;
  K.height_px = height;
  K.fx_px = K.fy_px = 0.9 * width;
  K.cx_px = (width - 1) / 2.0;
  K.cy_px = (height - 1) / 2.0;
  return K;
}

// A sphere of radius 0.5 m at (0.03, -0.02, 0.01), off the voxel grid.
inline sim::AnalyticScene sphereScene() {
  sim::AnalyticScene scene;
  scene.add(sim::Sphere{Vec3d(0.03, -0.02, 0.01), 0.5});
  return scene;
}

// Cameras on a circle of the given radius around the origin, looking at it.
inline std::vector<Transform> orbit(int count, double radius_m, double height_m = 0.3) {
  std::vector<Transform> poses;
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * M_PI * i / count;
    poses.push_back(sim::lookAt(Vec3d(radius_m * std::cos(angle), radius_m * std::sin(angle),
                                      height_m * std::sin(3.0 * angle)),
                                Vec3d::Zero()));
  }
  return poses;
}

// Cameras spread evenly over a sphere of the given radius (Fibonacci lattice), looking at
// the origin, so that every part of a centred object is seen head-on by some camera.
inline std::vector<Transform> viewsAround(int count, double radius_m) {
  std::vector<Transform> poses;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - z * z);
    const Vec3d eye = radius_m * Vec3d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    poses.push_back(sim::lookAt(eye, Vec3d::Zero()));
  }
  return poses;
}

}  // namespace hobos::test
