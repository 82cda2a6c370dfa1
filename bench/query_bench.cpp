// Speed of the Eq. (4) collision check and the closest-obstacle query on a carpark map at
// 5 cm, built by integrating simulated depth frames along the first route of the world:
// queries that walk the patches' blocks against the occupied-voxel index, and the index's
// incremental refresh after each frame against rebuilding it.
//
//   build/release/bench/query_bench [--frames 120] [--queries 20000] [--seed 1]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hobos/manifold/manifold_map.h"
#include "hobos/query/obstacle_query.h"
#include "hobos/sim/depth_camera.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_generators.h"

using namespace hobos;

namespace {

Transform cameraAt(const Vec3d& eye, double yaw) {
  const Vec3d forward(std::cos(yaw), std::sin(yaw), 0.0), right = forward.cross(Vec3d::UnitZ());
  Transform T = Transform::Identity();
  T.linear() << right, forward.cross(right), forward;
  T.translation() = eye;
  return T;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Obstacle query speed on a carpark map");
  int frames = 120, queries = 20000;
  std::uint64_t seed = 1;
  app.add_option("--frames", frames, "Depth frames to integrate")->check(CLI::Range(1, 100000));
  app.add_option("--queries", queries, "Queries to time")->check(CLI::Range(100, 10000000));
  app.add_option("--seed", seed, "World seed");
  CLI11_PARSE(app, argc, argv);

  const sim::World world = sim::generateWorld("carpark", seed);
  const sim::RayCaster caster(world.mesh);
  const sim::DepthCamera camera(sim::DepthCameraConfig{});
  manifold::ManifoldMap map(0, manifold::PrivateMapConfig{});
  const auto& loop = world.routes.front().waypoints_world;
  std::vector<Vec3d> path;
  query::ObstacleQuery indexed(map);  // refreshed after every frame
  std::vector<double> refresh_ms;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    const double t = double(i) / frames * double(loop.size() - 1);
    const std::size_t leg = std::min(std::size_t(t), loop.size() - 2);
    const Eigen::Vector2d p = loop[leg] + (loop[leg + 1] - loop[leg]) * (t - double(leg));
    const Vec3d eye(p.x(), p.y(), 0.45);
    path.push_back(eye);
    const Transform T = cameraAt(eye, 0.7 * i);
    const DepthImage depth = camera.render(caster, T, std::uint64_t(i));
    (void)map.privateMap().integrate({depth, camera.intrinsics(), T, 0.1 * i});
    const auto r0 = std::chrono::steady_clock::now();
    indexed.refresh();
    refresh_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count());
  }
  (void)map.privateMap().terminateActive();
  indexed.refresh();
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t blocks = 0;
  for (const manifold::Patch* patch : map.allPatches()) blocks += patch->tsdf.numBlocks();

  query::ObstacleQueryConfig walking_config;
  walking_config.index_occupied = false;
  const query::ObstacleQuery walking(map, walking_config);
  const auto t1 = std::chrono::steady_clock::now();
  const query::ObstacleQuery rebuilt(map);
  const double index_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 0.5);
  std::uniform_int_distribution<std::size_t> pick(0, path.size() - 1);
  std::vector<Vec3d> points;
  for (int i = 0; i < queries; ++i)
    points.push_back(path[pick(rng)] + Vec3d(jitter(rng), jitter(rng), 0.2 * jitter(rng)));

  std::printf("carpark map: %d frames in %.1f s, %zu patches, %zu blocks (5 cm voxels)\n", frames,
              build_s, map.allPatches().size(), blocks);
  std::printf(
      "index: rebuilt from scratch in %.1f ms; refreshed after each frame in median %.2f ms, "
      "max %.2f ms (%.3f of a rebuild)\n",
      index_ms, median(refresh_ms), *std::max_element(refresh_ms.begin(), refresh_ms.end()),
      median(refresh_ms) / index_ms);
  for (const query::ObstacleQuery* q : {&walking, static_cast<const query::ObstacleQuery*>(&indexed), &rebuilt}) {
    using Clock = std::chrono::steady_clock;
    constexpr int kBatch = 10;
    std::vector<double> collision_us, closest_us;
    int collisions = 0;
    for (int i = 0; i + kBatch <= queries; i += kBatch) {
      const auto start = Clock::now();
      for (int k = 0; k < kBatch; ++k) collisions += q->inCollision(points[i + k], 0.3, 1.0);
      collision_us.push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - start).count() / kBatch);
    }
    for (int i = 0; i + kBatch <= queries; i += kBatch) {
      const auto start = Clock::now();
      for (int k = 0; k < kBatch; ++k) (void)q->closestObstacle(points[i + k]);
      closest_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count() /
                           kBatch);
    }
    std::printf(
        "%s: inCollision (d_des 0.3 m, alpha_z 1) median %.2f us per query, %d of %d in "
        "collision; closestObstacle (search 1 m) median %.2f us\n",
        q == &walking   ? "walking the blocks"
        : q == &indexed ? "index, refreshed"
                        : "index, rebuilt",
        median(collision_us), collisions, queries, median(closest_us));
  }
  return 0;
}
