// The PathPlanner interface over the grid planners: A*, D* Lite and D* give the same path
// lengths on the same validity function; D* Lite and D* repair a followed goal after the
// space changes (and agree with A* planning from scratch); the interface swaps planners.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hobos/plan/grid_path_planner.h"
#include "hobos/plan/lazy_prm_star.h"

namespace hobos::plan {
namespace {

// A 10 m square with a wall at x = 5 that has a door at y in [4, 6] while `door_open`.
struct DoorWorld {
  bool door_open = true;
  [[nodiscard]] bool free(const Vec3d& p) const {
    if (std::abs(p.x() - 5.0) > 0.2) return true;
    return door_open && p.y() > 4.0 && p.y() < 6.0;
  }
};

GridPathPlannerConfig gridConfig(GridAlgorithm algorithm) {
  GridPathPlannerConfig c;
  c.space.bounds_min_m = Vec3d(0.0, 0.0, 0.0);
  c.space.bounds_max_m = Vec3d(10.0, 10.0, 1.0);
  c.resolution_m = 0.1;
  c.algorithm = algorithm;
  return c;
}

TEST(GridPathPlannerTest, AllAlgorithmsAgreeAndRepairAfterAChange) {
  DoorWorld world;
  const auto valid = [&world](const Vec3d& p) { return world.free(p); };
  std::vector<std::unique_ptr<GridPathPlanner>> planners;
  for (GridAlgorithm a : {GridAlgorithm::kAStar, GridAlgorithm::kDStarLite, GridAlgorithm::kDStar})
    planners.push_back(std::make_unique<GridPathPlanner>(gridConfig(a), valid));
  const Vec3d start(1.05, 1.05, 0.0);
  const Vec3d goal(9.05, 9.05, 0.0);
  std::vector<double> through_door, around;
  for (const auto& p : planners) {
    const MultiGoalResult r = p->planToGoals(start, {goal});
    ASSERT_TRUE(r.goals[0].reachable) << p->name();
    through_door.push_back(r.goals[0].length_m);
  }
  // Close the door and open a gap at the top: the followed goal is repaired.
  world.door_open = false;
  const auto valid_top = [&world](const Vec3d& p) { return world.free(p) || p.y() > 9.3; };
  for (const auto& p : planners) {
    p->setValidityChecker(valid_top);
    const MultiGoalResult r = p->planToGoals(start, {goal});
    ASSERT_TRUE(r.goals[0].reachable) << p->name();
    around.push_back(r.goals[0].length_m);
    // The path avoids the closed wall.
    for (const Vec3d& q : r.goals[0].path) EXPECT_TRUE(valid_top(q)) << p->name();
  }
  EXPECT_EQ(planners[0]->repairs(), 0);
  EXPECT_EQ(planners[1]->repairs(), 1);
  EXPECT_EQ(planners[2]->repairs(), 1);
  for (std::size_t i = 1; i < planners.size(); ++i) {
    EXPECT_NEAR(through_door[i], through_door[0], 1e-9) << planners[i]->name();
    EXPECT_NEAR(around[i], around[0], 1e-9) << planners[i]->name();
  }
  EXPECT_GT(around[0], through_door[0] + 2.0);
  // Fully closed: no path, for all of them.
  for (const auto& p : planners) {
    p->setValidityChecker(valid);
    EXPECT_FALSE(p->planToGoals(start, {goal}).goals[0].reachable) << p->name();
  }
}

TEST(GridPathPlannerTest, InterfaceSwapsPlannersOnManyGoals) {
  DoorWorld world;
  const auto valid = [&world](const Vec3d& p) { return world.free(p); };
  std::vector<std::unique_ptr<PathPlanner>> planners;
  planners.push_back(std::make_unique<GridPathPlanner>(gridConfig(GridAlgorithm::kAStar), valid));
  LazyPrmConfig prm = gridConfig(GridAlgorithm::kAStar).space;
  prm.simplify = false;
  planners.push_back(std::make_unique<LazyPrmStar>(prm, valid));
  const std::vector<Vec3d> goals = {{9.0, 1.0, 0}, {5.0, 5.0, 0}, {5.0, 1.0, 0}, {2.0, 8.0, 0}};
  const Vec3d start(1.0, 1.0, 0.0);
  std::vector<MultiGoalResult> results;
  for (const auto& p : planners) results.push_back(p->planToGoals(start, goals));
  for (std::size_t g = 0; g < goals.size(); ++g) {
    // Goal 2 is inside the wall.
    EXPECT_EQ(results[0].goals[g].reachable, g != 2);
    EXPECT_EQ(results[1].goals[g].reachable, g != 2);
    if (g == 2) continue;
    // The roadmap's straight edges are at most a little longer than the 8-connected grid
    // path, which is itself up to 8% longer than the shortest path.
    EXPECT_LT(results[1].goals[g].length_m, 1.1 * results[0].goals[g].length_m);
    EXPECT_GT(results[1].goals[g].length_m, 0.9 * results[0].goals[g].length_m);
  }
}

TEST(GridPathPlannerTest, RejectsBadConfigs) {
  GridPathPlannerConfig c = gridConfig(GridAlgorithm::kAStar);
  c.resolution_m = 0.0;
  EXPECT_FALSE(c.isValid());
  c = gridConfig(GridAlgorithm::kAStar);
  c.space.use_3d = true;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("2-D"), std::string::npos);
  EXPECT_THROW(GridPathPlanner(c, [](const Vec3d&) { return true; }), std::invalid_argument);
  EXPECT_THROW(GridPathPlanner(gridConfig(GridAlgorithm::kAStar), nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace hobos::plan
