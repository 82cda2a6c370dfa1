// Depth rendering speed of the simulator: 640x512 stereo-like depth frames in the carpark
// world, on the calling thread, along the carpark loop. Prints the median ms per frame.
//
//   build/release/bench/sim_render [--frames 200] [--seed 1] [--exact]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "hobos/sim/depth_camera.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_generators.h"

int main(int argc, char** argv) {
  int frames = 200;
  std::uint64_t seed = 1;
  bool exact = false;
  CLI::App app{"Median time per simulated depth frame (640x512) in the carpark world"};
  app.add_option("--frames", frames, "Frames to render")->check(CLI::Range(10, 100000));
  app.add_option("--seed", seed, "World seed");
  app.add_flag("--exact", exact, "No depth noise");
  CLI11_PARSE(app, argc, argv);

  using namespace hobos;
  const sim::World world = sim::generateWorld("carpark", seed);
  const sim::RayCaster caster(world.mesh);
  sim::DepthCameraConfig config;
  if (exact) config.disparity_sigma_px = 0.0;
  const sim::DepthCamera camera(config);
  const auto& loop = world.routes.front().waypoints_world;
  std::vector<double> ms;
  std::size_t valid = 0;
  for (int i = 0; i < frames; ++i) {
    // Along the loop's first leg and back, at the robot's camera height, looking ahead.
    const double t = double(i) / frames;
    const Eigen::Vector2d p = loop[0] + (loop[1] - loop[0]) * t;
    const Vec3d eye(p.x(), p.y(), 0.45);
    const Vec3d ahead = eye + Vec3d(std::cos(6.0 * t), std::sin(6.0 * t), 0.0);
    Transform T_world_camera = Transform::Identity();
    const Vec3d forward = (ahead - eye).normalized(), right = forward.cross(Vec3d::UnitZ());
    T_world_camera.linear() << right, forward.cross(right), forward;
    T_world_camera.translation() = eye;
    const auto start = std::chrono::steady_clock::now();
    const DepthImage depth = camera.render(caster, T_world_camera, std::uint64_t(i));
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    for (float z : depth.depth_m) valid += z > 0.0f;
  }
  std::sort(ms.begin(), ms.end());
  std::printf("carpark (%zu triangles), %d frames %dx%d%s: median %.2f ms, p90 %.2f ms, "
              "valid pixels %.1f%%\n",
              world.mesh.triangles.size(), frames, config.width_px, config.height_px,
              exact ? " exact" : " with noise", ms[ms.size() / 2], ms[ms.size() * 9 / 10],
              100.0 * double(valid) / (double(frames) * config.width_px * config.height_px));
  return 0;
}
