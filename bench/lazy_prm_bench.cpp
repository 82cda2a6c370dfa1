// One-to-many planning in the carpark (paper 000, Algorithm 2): from a robot's start to many
// goals, against the paper's budget of 1 s for the first goal and 1 ms for each further one,
// for every PathPlanner: HOBOS's Lazy-PRM*, OMPL's LazyPRMstar, and grid A* (10 cm) as the
// baseline. Validity: a 10 cm floor-plan grid of the world's ground truth at the robot's
// heights, obstacles grown by the robot's radius. Lengths are compared with grid A*'s.
//
//   build/release/bench/lazy_prm_bench [--goals 200] [--seed 1]

#include <ompl/util/Console.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <random>

#include "hobos/plan/grid_path_planner.h"
#include "hobos/plan/lazy_prm_star.h"
#include "hobos/plan/ompl_lazy_prm.h"
#include "hobos/sim/occupancy_truth.h"
#include "hobos/sim/world_generators.h"

int main(int argc, char** argv) {
  int goal_count = 200;
  std::uint64_t seed = 1;
  CLI::App app{"Lazy-PRM* from one start to many goals in the carpark"};
  app.add_option("--goals", goal_count, "Goals (frontier-like points in free space)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "World and goal seed");
  CLI11_PARSE(app, argc, argv);

  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  using namespace hobos;
  const sim::World world = sim::generateWorld("carpark", seed);
  const double cell = 0.1, radius = 0.25;
  Aabb band = world.mesh.bounds();
  band.min.z() = 0.05;
  band.max.z() = 0.5;
  const sim::OccupancyGrid grid = sim::voxelizeSurface(world.mesh, band, cell);
  // Floor plan: a column is blocked if any voxel of the robot's height band is occupied.
  const int nx = grid.size.x(), ny = grid.size.y();
  std::vector<std::uint8_t> blocked(std::size_t(nx) * ny, 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      for (int z = 0; z < grid.size.z(); ++z)
        if (grid.isOccupied(Vec3i(x, y, z))) blocked[std::size_t(y) * nx + x] = 1;
  const int grow = int(std::ceil(radius / cell));
  std::vector<std::uint8_t> inflated = blocked;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      if (blocked[std::size_t(y) * nx + x])
        for (int dy = -grow; dy <= grow; ++dy)
          for (int dx = -grow; dx <= grow; ++dx)
            if (dx * dx + dy * dy <= grow * grow && x + dx >= 0 && y + dy >= 0 && x + dx < nx &&
                y + dy < ny)
              inflated[std::size_t(y + dy) * nx + (x + dx)] = 1;
  auto valid = [&](const Vec3d& p) {
    const int x = int(std::floor((p.x() - grid.origin_world.x()) / cell));
    const int y = int(std::floor((p.y() - grid.origin_world.y()) / cell));
    return x >= 0 && y >= 0 && x < nx && y < ny && !inflated[std::size_t(y) * nx + x];
  };

  plan::LazyPrmConfig config;
  config.bounds_min_m = Vec3d(world.mesh.bounds().min.x(), world.mesh.bounds().min.y(), 0.0);
  config.bounds_max_m = Vec3d(world.mesh.bounds().max.x(), world.mesh.bounds().max.y(), 2.0);
  config.seed = seed;
  config.simplify = false;  // the agent shortens only the chosen path
  const Vec3d start(world.robot_starts.front().position_world.x(),
                    world.robot_starts.front().position_world.y(), config.plane_height_m);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(config.bounds_min_m.x(), config.bounds_max_m.x());
  std::uniform_real_distribution<double> uy(config.bounds_min_m.y(), config.bounds_max_m.y());
  std::vector<Vec3d> goals;
  while (int(goals.size()) < goal_count) {
    const Vec3d g(ux(rng), uy(rng), config.plane_height_m);
    if (valid(g)) goals.push_back(g);
  }

  plan::GridPathPlannerConfig grid_config;
  grid_config.space = config;
  grid_config.resolution_m = cell;
  std::vector<std::unique_ptr<plan::PathPlanner>> planners;
  planners.push_back(std::make_unique<plan::LazyPrmStar>(config, valid));
  planners.push_back(std::make_unique<plan::OmplLazyPrm>(config, valid));
  planners.push_back(std::make_unique<plan::GridPathPlanner>(grid_config, valid));
  std::vector<plan::MultiGoalResult> results;
  for (const auto& planner : planners) {
    results.push_back(planner->planToGoals(start, goals, plan::PlanBudget{}));
  }
  const plan::MultiGoalResult& reference = results.back();  // grid A*
  std::printf("carpark seed %llu, %d goals from (%.2f, %.2f):\n",
              static_cast<unsigned long long>(seed), goal_count, start.x(), start.y());
  for (std::size_t p = 0; p < planners.size(); ++p) {
    const plan::MultiGoalResult& result = results[p];
    std::vector<double> later_ms, ratios;
    int reachable = 0, over_budget = 0;
    for (std::size_t i = 0; i < result.goals.size(); ++i) {
      const plan::GoalResult& g = result.goals[i];
      reachable += g.reachable;
      if (i > 0) {
        later_ms.push_back(1000.0 * g.solve_time_s);
        over_budget += g.solve_time_s > 1e-3;
      }
      if (g.reachable && reference.goals[i].reachable && reference.goals[i].length_m > 0.5)
        ratios.push_back(g.length_m / reference.goals[i].length_m);
    }
    std::sort(later_ms.begin(), later_ms.end());
    std::sort(ratios.begin(), ratios.end());
    const auto at = [](const std::vector<double>& v, double q) {
      return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
    };
    std::printf(
        "  %-20s reachable %3d; first goal %.4f s; further goals median %.3f ms, p90 %.3f ms, "
        "max %.3f ms, over 1 ms %d; total %.3f s; length / grid A* median %.3f max %.3f\n",
        planners[p]->name().c_str(), reachable,
        result.goals.empty() ? 0.0 : result.goals[0].solve_time_s, at(later_ms, 0.5),
        at(later_ms, 0.9), later_ms.empty() ? 0.0 : later_ms.back(), over_budget,
        result.total_time_s, at(ratios, 0.5), ratios.empty() ? 0.0 : ratios.back());
  }
  return 0;
}
