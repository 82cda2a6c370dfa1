// Exploration grid speed (paper 000, Section V-C), and the cost of HOBOS's intentions for any
// robot id against the paper's four intention bits.
//
// A 20 x 20 x 3 m box at 0.2 m is partly explored by frustum marking along random poses. Then,
// for each robot set, every robot takes the cells of a random frontier view as its intentions
// (Algorithm 2), and robot `asking` (the first of the set) evaluates the utility U of
// `--views` frontier cells x 8 yaws. Robot sets: ids 0-3 (the paper's bits only), ids 4-7
// (the same four robots, all in the side table), ids 0-7 and ids 0-15 (mixed).
//
//   build/explore/bench/explore_grid_bench [--views 200] [--reps 5] [--seed 1]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hobos/explore/grid_codec.h"
#include "hobos/explore/grid_merge.h"
#include "hobos/explore/sensor_marking.h"
#include "hobos/explore/view_utility.h"

using namespace hobos;
using namespace hobos::explore;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median over `reps` runs of f, in seconds.
double timeIt(int reps, const std::function<void()>& f) {
  std::vector<double> times;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return median(times);
}

struct View {
  Vec3d position_world;
  double yaw_rad;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Exploration grid: marking, utility, intentions, merge and codec speed");
  int views = 200, reps = 5, explore_poses = 60;
  unsigned seed = 1;
  app.add_option("--views", views, "frontier cells evaluated (x 8 yaws)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--reps", reps, "repetitions (median reported)")->check(CLI::Range(1, 1000));
  app.add_option("--explore-poses", explore_poses, "frustums marked before timing")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);

  ExplorationGridConfig config;
  config.box_world.min = Vec3d(0, 0, 0);
  config.box_world.max = Vec3d(20, 20, 3);
  const SensorFrustum frustum;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(1.0, 19.0), yaw(-M_PI, M_PI);

  ExplorationGrid base(config);
  std::vector<Transform> poses;
  for (int i = 0; i < explore_poses; ++i)
    poses.push_back(viewPose(Vec3d(xy(rng) * 0.5 + 5.0, xy(rng) * 0.5 + 5.0, 0.45), yaw(rng)));
  const double mark_s = timeIt(1, [&] {
    for (const Transform& T : poses) (void)markFrustum(base, T, frustum);
  });
  for (int i = 0; i < 600; ++i) {  // some obstacles inside the explored part
    const CellId id = base.borderCells()[rng() % base.borderCells().size()];
    base.setOccupied(id, true);
  }
  std::printf(
      "grid %dx%dx%d cells (%zu) at %.2f m; %d frustums marked: %zu explored, %zu border, "
      "%zu occupied\n",
      base.dims().x(), base.dims().y(), base.dims().z(), base.numCells(), base.cellSize(),
      explore_poses, base.numExplored(), base.numBorder(), base.numOccupied());
  std::printf("markFrustum (70x58.5 deg, 0.5-5 m): %.1f us per frame (first marking)\n",
              mark_s / explore_poses * 1e6);

  // Candidate views: random frontier cells at the camera height, 8 yaws (the paper's tests).
  std::vector<View> candidates;
  const auto& border = base.borderCells();
  for (int i = 0; i < views; ++i) {
    Vec3d p = base.centerOf(base.cellAt(border[rng() % border.size()]));
    p.z() = 0.45;
    for (int k = 0; k < 8; ++k) candidates.push_back({p, -M_PI + k * M_PI / 4});
  }
  std::vector<View> intention_views;
  for (int i = 0; i < 16; ++i) intention_views.push_back(candidates[rng() % candidates.size()]);

  struct RobotSet {
    const char* name;
    std::vector<RobotId> robots;
  };
  const std::vector<RobotSet> sets = {
      {"none (1 robot)", {0}},
      {"4 robots, ids 0-3 (paper bits)", {0, 1, 2, 3}},
      {"4 robots, ids 4-7 (side table)", {4, 5, 6, 7}},
      {"8 robots, ids 0-7", {0, 1, 2, 3, 4, 5, 6, 7}},
      {"16 robots, ids 0-15", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}}};

  std::printf(
      "\nintentions: each robot takes the cells of a frontier view; robot `asking` queries\n");
  std::printf("%-32s %9s %12s %14s %14s %14s %10s\n", "robots", "cells/set", "set_us/robot",
              "others_ns/cell", "U_frustum_us", "U_visible_us", "U_sum");
  for (const RobotSet& set : sets) {
    ExplorationGrid grid = base;
    const bool alone = set.robots.size() == 1;
    std::vector<std::vector<Vec3i>> cells;
    std::size_t total = 0;
    for (std::size_t i = 0; i < set.robots.size(); ++i) {
      const View& v = intention_views[i];
      cells.push_back(
          alone ? std::vector<Vec3i>{}
                : cellsVisibleFrom(grid, v.position_world, v.yaw_rad, frustum, set.robots[i]));
      total += cells.back().size();
    }
    const double set_s = timeIt(reps, [&] {
      for (std::size_t i = 0; i < set.robots.size(); ++i)
        grid.setIntentions(set.robots[i], cells[i]);
    });
    const RobotId asking = set.robots.front();
    std::size_t others = 0;
    const double others_s = timeIt(reps, [&] {
      for (CellId id = 0; id < grid.numCells(); ++id)
        others += grid.hasIntentionOfOthers(id, asking);
    });
    std::size_t u_sum = 0, u_visible_sum = 0;
    const double u_s = timeIt(reps, [&] {
      u_sum = 0;
      for (const View& v : candidates)
        u_sum += countUnexploredVisible(grid, v.position_world, v.yaw_rad, frustum, asking);
    });
    const double uv_s = timeIt(std::max(1, reps / 2), [&] {
      u_visible_sum = 0;
      for (const View& v : candidates)
        u_visible_sum += countUnexploredVisible(grid, v.position_world, v.yaw_rad, frustum, asking,
                                                ViewMode::kVisibility);
    });
    std::printf("%-32s %9zu %12.1f %14.3f %14.1f %14.1f %10zu\n", set.name,
                total / set.robots.size(), set_s / double(set.robots.size()) * 1e6,
                others_s / double(grid.numCells()) * 1e9, u_s / double(candidates.size()) * 1e6,
                uv_s / double(candidates.size()) * 1e6, u_sum);
    (void)u_visible_sum;
    if (set.robots.back() == 3) {
      // The paper's test alone on the same grid: a mask on the status word (the compiler
      // vectorises this loop, hasIntentionOfOthers is called per cell).
      const auto statuses = grid.statuses();
      const std::uint32_t mask = kIntentionMask & ~intentionBit(0);
      std::size_t hits = 0;
      const double s = timeIt(reps, [&] {
        hits = 0;
        for (const std::uint32_t status : statuses) hits += (status & mask) != 0;
      });
      std::printf("%-32s %9s %12s %14.3f %14s %14s %10s   (%zu = %zu cells)\n",
                  "  same, bare 4-bit mask loop", "", "", s / double(statuses.size()) * 1e9, "", "",
                  "", hits, others / std::size_t(reps));
    }
  }

  // Depth-ray marking: a flat wall 3 m ahead filling the 640x512 image, every 4th pixel.
  {
    PinholeIntrinsics K;
    K.width_px = 640;
    K.height_px = 512;
    K.fx_px = K.fy_px = 320.0 / std::tan(35.0 * M_PI / 180.0);
    K.cx_px = 319.5;
    K.cy_px = 255.5;
    DepthImage depth(640, 512);
    for (float& d : depth.depth_m) d = 3.0f;
    const double s = timeIt(reps, [&] {
      ExplorationGrid grid(config);
      (void)markVisible(grid, depth, K, viewPose(Vec3d(10, 10, 0.45), 0.3));
    });
    std::printf("\nmarkVisible (wall at 3 m, 20480 rays): %.2f ms per frame, fresh grid\n",
                s * 1e3);
  }

  // Merge and codec: a second robot's grid explored elsewhere.
  ExplorationGrid other(config);
  for (int i = 0; i < explore_poses; ++i)
    (void)markFrustum(other, viewPose(Vec3d(xy(rng), xy(rng), 0.45), yaw(rng)), frustum);
  other.setIntentions(1, cellsVisibleFrom(other, candidates[0].position_world, 0.0, frustum, 1));
  const double merge_s = timeIt(reps, [&] {
    ExplorationGrid local = base;
    (void)mergeGrid(local, other);
  });
  const double copy_s = timeIt(reps, [&] { ExplorationGrid local = base; });
  std::vector<std::uint8_t> bytes;
  const double encode_s = timeIt(reps, [&] { bytes = encodeGrid(other); });
  const double decode_s = timeIt(reps, [&] { (void)decodeGrid(bytes); });
  const std::uint64_t g = other.generation();
  (void)markFrustum(other, viewPose(Vec3d(3, 3, 0.45), 0.5), frustum);
  const std::vector<std::uint8_t> delta = encodeGridDelta(collectDelta(other, g));
  std::printf("mergeGrid (whole grid): %.2f ms (a grid copy alone: %.2f ms)\n",
              (merge_s - copy_s) * 1e3, copy_s * 1e3);
  std::printf("encodeGrid: %zu bytes (%.3f bytes/cell) in %.2f ms; decodeGrid %.2f ms\n",
              bytes.size(), double(bytes.size()) / double(other.numCells()), encode_s * 1e3,
              decode_s * 1e3);
  std::printf("delta after one more frustum: %zu bytes\n", delta.size());
  return 0;
}
