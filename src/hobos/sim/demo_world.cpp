#include "hobos/sim/demo_world.h"

#include <cmath>

namespace hobos::sim {

AnalyticScene demoRoom() {
  AnalyticScene scene;
  scene.add(Room{Vec3d(-4.0, -3.0, 0.0), Vec3d(4.0, 3.0, 2.8)});
  // Tables, cabinets and a sofa-like block along the walls.
  scene.add(Box{Vec3d(-3.6, -2.6, 0.0), Vec3d(-2.2, -1.8, 0.75)});
  scene.add(Box{Vec3d(2.4, 1.6, 0.0), Vec3d(3.8, 2.8, 1.9)});
  scene.add(Box{Vec3d(-1.0, 2.2, 0.0), Vec3d(1.2, 2.9, 0.9)});
  scene.add(Box{Vec3d(3.0, -2.8, 0.0), Vec3d(3.8, -1.0, 1.2)});
  // Two pillars and balls on the floor and on a table.
  scene.add(Box{Vec3d(-2.2, 0.8, 0.0), Vec3d(-1.8, 1.2, 2.8)});
  scene.add(Box{Vec3d(1.8, -1.4, 0.0), Vec3d(2.2, -1.0, 2.8)});
  scene.add(Sphere{Vec3d(-2.9, -2.2, 1.05), 0.3});
  scene.add(Sphere{Vec3d(0.6, -2.2, 0.4), 0.4});
  scene.add(Sphere{Vec3d(-3.2, 1.9, 0.5), 0.5});
  return scene;
}

PinholeIntrinsics demoCamera() { return PinholeIntrinsics{640, 480, 585.0, 585.0, 320.0, 240.0}; }

std::vector<Transform> demoTrajectory(int frames) {
  std::vector<Transform> poses;
  for (int i = 0; i < frames; ++i) {
    const double phase = 2.0 * M_PI * i / frames;
    const Vec3d eye(1.2 * std::cos(phase), 0.9 * std::sin(phase), 1.4 + 0.1 * std::sin(3 * phase));
    const double look = phase + 0.6;  // ahead of the path, outwards
    const Vec3d target = eye + Vec3d(3.0 * std::cos(look), 3.0 * std::sin(look), -0.9);
    poses.push_back(lookAt(eye, target));
  }
  return poses;
}

}  // namespace hobos::sim
