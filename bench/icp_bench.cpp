// Point-to-plane ICP of the align layer on patch pairs of a simulated carpark map at 5 cm
// (paper 000, Section IV-C, Algorithm 1), against Open3D's RegistrationICP when it is found.
//
// The camera drives the carpark loop twice (0.45 m high, looking along the route with a
// +-25 degree yaw sweep, simulated stereo depth with noise, true poses); each lap fills its
// own private map (3 m / 90 degree patches), the second lap starting 1.3 m further along so
// that its patches have other origins and voxel grids. Every lap-2 patch is paired with the
// lap-1 patch whose world box overlaps its own the most (Algorithm 1), and both surfaces are
// sampled in the overlap of the boxes. The true T_target_source follows from the patch
// poses; the initial guess adds an offset of --offset-m and --offset-deg about the source
// samples' centroid, in a random direction per pair. Errors are measured at that centroid.
//
//   build/align/bench/icp_bench [--frames-per-lap 200] [--offset-m 0.15] [--offset-deg 5]
//                               [--downsample-m 0.05] [--threads 1] [--repeats 3] [--seed 1]
//                               [--exact-depth]

#include "icp_bench.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hobos/align/icp.h"
#include "hobos/align/surface_samples.h"
#include "hobos/manifold/private_patch_manager.h"
#include "hobos/sim/depth_camera.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_generators.h"

using namespace hobos;

namespace {

constexpr double kDeg = M_PI / 180.0;

Transform cameraAt(const Vec3d& eye, double yaw) {
  const Vec3d forward(std::cos(yaw), std::sin(yaw), 0.0), right = forward.cross(Vec3d::UnitZ());
  Transform T = Transform::Identity();
  T.linear() << right, forward.cross(right), forward;
  T.translation() = eye;
  return T;
}

// A point at arc length s along the closed route, and the heading there.
struct RoutePoint {
  Eigen::Vector2d position;
  double heading_rad;
};
RoutePoint alongRoute(const std::vector<Eigen::Vector2d>& loop, double s) {
  double length = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    length += (loop[(i + 1) % loop.size()] - loop[i]).norm();
  s = std::fmod(s, length);
  for (std::size_t i = 0;; i = (i + 1) % loop.size()) {
    const Eigen::Vector2d a = loop[i], b = loop[(i + 1) % loop.size()];
    const double leg = (b - a).norm();
    if (s <= leg) return {a + (b - a) * (s / leg), std::atan2(b.y() - a.y(), b.x() - a.x())};
    s -= leg;
  }
}

double routeLength(const std::vector<Eigen::Vector2d>& loop) {
  double length = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    length += (loop[(i + 1) % loop.size()] - loop[i]).norm();
  return length;
}

void driveLap(manifold::PrivatePatchManager& map, const sim::RayCaster& caster,
              const sim::DepthCamera& camera, const std::vector<Eigen::Vector2d>& loop, int frames,
              double start_s, double sweep_phase, std::uint64_t seed) {
  const double length = routeLength(loop);
  for (int i = 0; i < frames; ++i) {
    const RoutePoint p = alongRoute(loop, start_s + length * double(i) / frames);
    const double yaw = p.heading_rad + 25.0 * kDeg * std::sin(0.35 * i + sweep_phase);
    const Transform T = cameraAt(Vec3d(p.position.x(), p.position.y(), 0.45), yaw);
    const DepthImage depth = camera.render(caster, T, seed + std::uint64_t(i));
    (void)map.integrate({depth, camera.intrinsics(), T, 0.2 * i});
  }
  (void)map.terminateActive();
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
double maximum(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

struct Pair {
  const manifold::Patch* source;
  const manifold::Patch* target;
  align::PointCloud source_samples;  // source patch frame
  align::PointCloud target_samples;  // target patch frame
  Transform T_target_source_true;
  Transform T_target_source_initial;
  Vec3d centroid_source = Vec3d::Zero();  // of the source samples, source frame
};

// Errors of an estimate at the source samples' centroid.
struct Errors {
  double translation_m, rotation_rad;
};
Errors errorsOf(const Pair& pair, const Transform& T) {
  const Mat3d R = T.linear() * pair.T_target_source_true.linear().transpose();
  return {(T * pair.centroid_source - pair.T_target_source_true * pair.centroid_source).norm(),
          std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0))};
}

struct Column {
  std::string name;
  std::vector<double> ms, translation_m, rotation_rad;
  int successes = 0;  // reported success (HOBOS) / within 1 cm and 0.5 degree (both)
  int within = 0;
  void add(double time_ms, const Errors& e, bool success) {
    ms.push_back(time_ms);
    translation_m.push_back(e.translation_m);
    rotation_rad.push_back(e.rotation_rad);
    successes += success;
    within += e.translation_m < 0.01 && e.rotation_rad < 0.5 * kDeg;
  }
};

template <typename Run>
double timedMedianMs(int repeats, Run&& run) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  return median(ms);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Point-to-plane ICP on carpark patch pairs, HOBOS against Open3D");
  int frames_per_lap = 200, threads = 1, repeats = 3;
  double offset_m = 0.15, offset_deg = 5.0, downsample_m = 0.05;
  std::uint64_t seed = 1;
  bool exact_depth = false;
  app.add_option("--frames-per-lap", frames_per_lap, "Depth frames per lap")
      ->check(CLI::Range(20, 100000));
  app.add_option("--offset-m", offset_m, "Injected translation offset")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--offset-deg", offset_deg, "Injected rotation offset")
      ->check(CLI::Range(0.0, 30.0));
  app.add_option("--downsample-m", downsample_m, "Source voxel downsampling cell (0: none)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--threads", threads, "Threads for both libraries")->check(CLI::Range(1, 64));
  app.add_option("--repeats", repeats, "Timed runs per pair (median)")->check(CLI::Range(1, 100));
  app.add_option("--seed", seed, "World and offset seed");
  app.add_flag("--exact-depth", exact_depth, "Depth without stereo noise");
  CLI11_PARSE(app, argc, argv);

  // The map: two laps, true poses.
  const sim::World world = sim::generateWorld("carpark", seed);
  const sim::RayCaster caster(world.mesh);
  sim::DepthCameraConfig camera_config;
  if (exact_depth) camera_config.disparity_sigma_px = 0.0;
  const sim::DepthCamera camera(camera_config);
  const auto& loop = world.routes.front().waypoints_world;
  manifold::PrivatePatchManager lap1(0, manifold::PrivateMapConfig{});
  manifold::PrivatePatchManager lap2(1, manifold::PrivateMapConfig{});
  const auto t0 = std::chrono::steady_clock::now();
  driveLap(lap1, caster, camera, loop, frames_per_lap, 0.0, 0.0, 1000);
  driveLap(lap2, caster, camera, loop, frames_per_lap, 1.3, 1.0, 5000);
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "carpark (seed %llu): 2 laps of %.1f m, %d frames each, in %.1f s; %zu + %zu patches\n",
      static_cast<unsigned long long>(seed), routeLength(loop), frames_per_lap, build_s,
      lap1.size(), lap2.size());

  // Pairs by the largest world-box overlap (Algorithm 1), sampled in the overlap.
  std::mt19937 rng(std::uint32_t(seed) * 7919u + 17u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  align::SurfaceSamplingConfig source_sampling, target_sampling;
  source_sampling.downsample_cell_m = downsample_m;
  std::vector<Pair> pairs;
  for (const auto& [key, source] : lap2.patches()) {
    const manifold::Patch* best = nullptr;
    double best_volume = 0.0;
    for (const auto& [other_key, target] : lap1.patches()) {
      const double v = source->worldBounds().intersection(target->worldBounds()).volume();
      if (v > best_volume) {
        best_volume = v;
        best = target.get();
      }
    }
    if (best == nullptr) continue;
    const Aabb overlap_world = source->worldBounds().intersection(best->worldBounds());
    Pair pair{source.get(),
              best,
              align::surfaceSamplesInWorldBox(*source, overlap_world, source_sampling),
              align::surfaceSamplesInWorldBox(*best, overlap_world, target_sampling),
              best->T_world_patch.inverse() * source->T_world_patch,
              Transform::Identity()};
    if (pair.source_samples.size() < 500 || pair.target_samples.size() < 500) continue;
    for (const Vec3d& p : pair.source_samples.points) pair.centroid_source += p;
    pair.centroid_source /= double(pair.source_samples.size());
    // The offset: a rotation about the source centroid (world) and a shift, as drift.
    const Vec3d axis = Vec3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Vec3d direction = Vec3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Vec3d c_world = source->T_world_patch * pair.centroid_source;
    Transform offset_world = Transform::Identity();
    offset_world.linear() = Eigen::AngleAxisd(offset_deg * kDeg, axis).toRotationMatrix();
    offset_world.translation() = c_world + offset_m * direction - offset_world.linear() * c_world;
    pair.T_target_source_initial =
        best->T_world_patch.inverse() * offset_world * source->T_world_patch;
    pairs.push_back(std::move(pair));
  }

  std::vector<Column> columns;
  columns.push_back({"HOBOS (k-d tree built in the call)", {}, {}, {}, 0, 0});
  columns.push_back({"HOBOS (target reused)", {}, {}, {}, 0, 0});
#ifdef HOBOS_WITH_OPEN3D
  bench::setOpen3dThreads(threads);
  columns.push_back({"Open3D d = 0.5 m", {}, {}, {}, 0, 0});
  columns.push_back({"Open3D d = 0.5 m, then 0.1 m", {}, {}, {}, 0, 0});
#endif
  align::IcpConfig config;
  config.num_threads = threads;
  std::vector<double> source_sizes, target_sizes, ratios;
  std::printf("\n%-4s %6s %6s | %-23s %6s %5s %7s %7s %6s | %s\n", "pair", "source", "target",
              "HOBOS status", "ratio", "fit", "ms", "err mm", "deg",
              "Open3D 0.5 m: ms, mm, deg | 0.5 then 0.1 m: ms, mm, deg");
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pair& pair = pairs[i];
    source_sizes.push_back(double(pair.source_samples.size()));
    target_sizes.push_back(double(pair.target_samples.size()));
    align::IcpResult result;
    const double built_ms = timedMedianMs(repeats, [&] {
      result = align::alignPointToPlane(pair.source_samples, pair.target_samples,
                                        pair.T_target_source_initial, config);
    });
    const align::IcpTarget target(pair.target_samples);
    const double reused_ms = timedMedianMs(repeats, [&] {
      result = align::alignPointToPlane(pair.source_samples, target, pair.T_target_source_initial,
                                        config);
    });
    const Errors e = errorsOf(pair, result.T_target_source);
    columns[0].add(built_ms, e, result.ok());
    columns[1].add(reused_ms, e, result.ok());
    std::printf("%-4zu %6zu %6zu | %-23s %6.3f %5.2f %7.1f %7.1f %6.2f |", i,
                pair.source_samples.size(), pair.target_samples.size(),
                align::toString(result.status), result.eigenvalue_ratio, result.fitness, built_ms,
                1e3 * e.translation_m, e.rotation_rad / kDeg);
#ifdef HOBOS_WITH_OPEN3D
    for (int stages = 1; stages <= 2; ++stages) {
      const std::vector<double> distances =
          stages == 1 ? std::vector<double>{0.5} : std::vector<double>{0.5, 0.1};
      std::vector<double> ms;
      bench::Open3dIcpRun run;
      for (int r = 0; r < repeats; ++r) {
        run = bench::runOpen3dPointToPlane(pair.source_samples.points, pair.target_samples.points,
                                           pair.target_samples.normals,
                                           pair.T_target_source_initial, distances, 30);
        ms.push_back(run.milliseconds);
      }
      const Errors o = errorsOf(pair, run.T_target_source);
      columns[std::size_t(1 + stages)].add(median(ms), o, true);
      std::printf(" %6.1f %7.1f %6.2f%s", median(ms), 1e3 * o.translation_m, o.rotation_rad / kDeg,
                  stages == 1 ? " |" : "");
      if (stages == 2) ratios.push_back(built_ms / median(ms));
    }
#endif
    std::printf("\n");
  }

  std::printf(
      "\n%zu pairs; median %.0f source points (%.2f m cells), %.0f target points; %d "
      "thread(s); offset %.2f m and %.1f deg\n",
      pairs.size(), median(source_sizes), downsample_m, median(target_sizes), threads, offset_m,
      offset_deg);
  std::printf("%-36s %10s %12s %12s %12s %12s %10s %12s\n", "", "median ms", "median mm", "max mm",
              "median deg", "max deg", "ok", "<1cm,0.5deg");
  for (const Column& c : columns)
    std::printf("%-36s %10.1f %12.2f %12.2f %12.3f %12.3f %10s %9d/%zu\n", c.name.c_str(),
                median(c.ms), 1e3 * median(c.translation_m), 1e3 * maximum(c.translation_m),
                median(c.rotation_rad) / kDeg, maximum(c.rotation_rad) / kDeg,
                c.name.rfind("HOBOS", 0) == 0
                    ? (std::to_string(c.successes) + "/" + std::to_string(pairs.size())).c_str()
                    : "-",
                c.within, pairs.size());
#ifdef HOBOS_WITH_OPEN3D
  std::printf("Open3D %s; time ratio HOBOS (tree built) / Open3D (0.5 then 0.1 m): median %.2f\n",
              bench::open3dVersion(), median(ratios));
#else
  std::printf("built without Open3D: HOBOS only\n");
#endif
  return 0;
}
