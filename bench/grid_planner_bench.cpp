// grid_planner_bench: incremental repair (D* Lite, D*) against planning from scratch (D* Lite,
// D*, A*) on a random grid after a local change: a square of cells becomes blocked on the current
// path near the robot. Prints median times over repetitions and checks that the costs agree.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "hobos/plan/dstar.h"
#include "hobos/plan/dstar_lite.h"
#include "hobos/plan/grid_astar.h"

namespace {

using hobos::plan::Cell;
using hobos::plan::CellChange;
using hobos::plan::CellState;
using hobos::plan::GridMap;
using hobos::plan::GridPlanner;

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Result {
  double repair_s = 0.0;
  double scratch_s = 0.0;
  double repair_cost = 0.0;
  double scratch_cost = 0.0;
};

template <typename Planner>
Result measure(const GridMap& map, const GridMap& changed_map,
               const std::vector<CellChange>& changes, Cell start, Cell goal, int reps) {
  std::vector<double> repair;
  std::vector<double> scratch;
  Result r;
  for (int i = 0; i < reps; ++i) {
    Planner planner(map);
    planner.plan(start, goal);
    repair.push_back(seconds([&] { planner.update(changes); }));
    r.repair_cost = planner.cost();
    Planner fresh(changed_map);
    scratch.push_back(seconds([&] { fresh.plan(start, goal); }));
    r.scratch_cost = fresh.cost();
  }
  r.repair_s = median(repair);
  r.scratch_s = median(scratch);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Grid planners: incremental repair vs planning from scratch"};
  int size = 400;
  unsigned seed = 1;
  int reps = 9;
  double obstacles = 0.2;
  int square = 5;
  int distance = 15;
  app.add_option("--size", size, "grid side in cells")->check(CLI::Range(20, 4000));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--reps", reps, "repetitions (median reported)")->check(CLI::Range(1, 1000));
  app.add_option("--obstacles", obstacles, "obstacle fraction")->check(CLI::Range(0.0, 0.4));
  app.add_option("--square", square, "side of the blocked square")->check(CLI::Range(1, 50));
  app.add_option("--distance", distance, "path cells from the robot to the square")
      ->check(CLI::Range(3, 1000));
  CLI11_PARSE(app, argc, argv);

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<int> cost(1, 5);
  GridMap map(size, size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if (u01(rng) < obstacles) {
        map.set({x, y}, CellState::kOccupied);
      } else {
        map.set({x, y}, CellState::kFree, static_cast<double>(cost(rng)));
      }
    }
  }
  const Cell start{5, 5};
  const Cell goal{size - 6, size - 6};
  // Clear the surroundings of start and goal so that a path exists.
  for (const Cell c : {start, goal}) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) map.set({c.x + dx, c.y + dy}, CellState::kFree);
    }
  }
  hobos::plan::GridAStar probe(map);
  if (!probe.plan(start, goal) || static_cast<int>(probe.path().size()) <= distance + square) {
    std::fprintf(stderr, "no usable path on this grid (seed %u)\n", seed);
    return 1;
  }
  const Cell centre = probe.path()[static_cast<size_t>(distance)];
  std::vector<CellChange> changes;
  GridMap changed_map = map;
  for (int dy = -square / 2; dy < square - square / 2; ++dy) {
    for (int dx = -square / 2; dx < square - square / 2; ++dx) {
      const Cell c{centre.x + dx, centre.y + dy};
      if (!map.inBounds(c) || c == start || c == goal) continue;
      changes.push_back({c, CellState::kOccupied, 1.0});
      changed_map.set(c, CellState::kOccupied);
    }
  }
  std::printf("grid %dx%d, %.0f%% obstacles, costs 1-5, seed %u; start (%d,%d) goal (%d,%d)\n",
              size, size, obstacles * 100.0, seed, start.x, start.y, goal.x, goal.y);
  std::printf("change: %zu cells blocked around path cell %d (%d,%d); median of %d runs\n",
              changes.size(), distance, centre.x, centre.y, reps);

  const auto lite = measure<hobos::plan::DStarLite>(map, changed_map, changes, start, goal, reps);
  const auto dstar = measure<hobos::plan::DStar>(map, changed_map, changes, start, goal, reps);
  std::vector<double> astar_times;
  double astar_cost = 0.0;
  for (int i = 0; i < reps; ++i) {
    hobos::plan::GridAStar astar(changed_map);
    astar_times.push_back(seconds([&] { astar.plan(start, goal); }));
    astar_cost = astar.cost();
  }
  const double astar_s = median(astar_times);

  std::printf("%-8s %12s %12s %8s %14s %14s\n", "planner", "repair_ms", "scratch_ms", "ratio",
              "repair_cost", "scratch_cost");
  std::printf("%-8s %12.3f %12.3f %7.1fx %14.6f %14.6f\n", "D*Lite", lite.repair_s * 1e3,
              lite.scratch_s * 1e3, lite.scratch_s / lite.repair_s, lite.repair_cost,
              lite.scratch_cost);
  std::printf("%-8s %12.3f %12.3f %7.1fx %14.6f %14.6f\n", "D*", dstar.repair_s * 1e3,
              dstar.scratch_s * 1e3, dstar.scratch_s / dstar.repair_s, dstar.repair_cost,
              dstar.scratch_cost);
  std::printf("%-8s %12s %12.3f %8s %14s %14.6f\n", "A*", "-", astar_s * 1e3, "-", "-", astar_cost);
  const bool same = std::abs(lite.repair_cost - astar_cost) < 1e-9 &&
                    std::abs(lite.scratch_cost - astar_cost) < 1e-9 &&
                    std::abs(dstar.repair_cost - astar_cost) < 1e-9 &&
                    std::abs(dstar.scratch_cost - astar_cost) < 1e-9;
  std::printf("costs %s\n", same ? "equal (1e-9)" : "DIFFER");
  return same ? 0 : 2;
}
