// The next-best view of Algorithm 2 against a brute-force evaluation of Eq. (5) over every
// candidate and yaw, with a reference planner whose path lengths are exact (straight lines
// in a convex free region); the nearest-frontier baseline; other robots' intentions; and the
// answers when there is nothing to explore.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hobos/core/error.h"
#include "hobos/explore/next_best_view.h"

namespace hobos::explore {
namespace {

// Straight-line lengths to every goal in the free (explored, not occupied) region, which the
// tests keep convex, so they are the true shortest paths.
class StraightLinePlanner final : public plan::PathPlanner {
 public:
  explicit StraightLinePlanner(const ExplorationGrid& grid) : grid_(grid) {}
  [[nodiscard]] std::string name() const override { return "straight-line"; }
  plan::MultiGoalResult planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                                    const plan::PlanBudget&) override {
    ++calls;
    plan::MultiGoalResult r;
    r.start_valid = isFree(start);
    for (const Vec3d& g : goals) {
      plan::GoalResult out;
      out.reachable = r.start_valid && isFree(g);
      out.length_m = out.reachable ? (g - start).norm() : INFINITY;
      if (out.reachable) out.path = {start, g};
      r.goals.push_back(out);
    }
    return r;
  }
  void setValidityChecker(plan::PositionValidityFn) override {}
  void setOtherRobots(std::vector<Vec3d>) override {}
  void markSpaceChanged() override {}
  [[nodiscard]] bool isFree(const Vec3d& p) const override {
    const auto cell = grid_.cellOf(p);
    return cell && grid_.isExplored(*cell) && !grid_.isOccupied(*cell);
  }
  int calls = 0;

 private:
  const ExplorationGrid& grid_;
};

// A 8 x 6 x 2 m box at 0.2 m with the block x in [1, 3.4), y in [1, 3.4) explored at every
// height: a convex explored region whose sides are the frontier.
ExplorationGrid smallGrid() {
  ExplorationGridConfig c;
  c.box_world.min = Vec3d(0, 0, 0);
  c.box_world.max = Vec3d(8, 6, 2);
  c.cell_size_m = 0.2;
  ExplorationGrid grid(c);
  for (int z = 0; z < grid.dims().z(); ++z)
    for (int y = 5; y < 17; ++y)
      for (int x = 5; x < 17; ++x) grid.markExplored(Vec3i(x, y, z));
  return grid;
}

NbvConfig smallConfig() {
  NbvConfig c;
  c.candidate_spacing_m = 0.0;  // every frontier cell
  c.plane_height_m = 0.3;
  c.view_height_m = 0.45;
  c.beta_per_m = 0.5;
  return c;
}

TEST(NextBestViewTest, EqualsBruteForceOfEquationFive) {
  const ExplorationGrid grid = smallGrid();
  StraightLinePlanner planner(grid);
  const NbvConfig config = smallConfig();
  const SensorFrustum frustum;
  const Vec3d robot(2.0, 2.0, 0.0);
  const NbvResult nbv = computeNextBestView(grid, 0, robot, frustum, planner, config);
  ASSERT_TRUE(nbv.found) << nbv.why_not;
  EXPECT_EQ(planner.calls, 1);  // one one-to-many query
  // Brute force over every border cell's position and 8 yaws.
  double best = -1.0;
  const Vec3d start(robot.x(), robot.y(), config.plane_height_m);
  std::size_t candidates = 0;
  for (const Vec3d& p : frontierCandidates(grid, config)) {
    if ((p - start).head<2>().norm() < config.min_distance_m) continue;
    ++candidates;
    for (int k = 0; k < 8; ++k) {
      const double yaw = 2.0 * std::numbers::pi * k / 8;
      const std::size_t u =
          countUnexploredVisible(grid, Vec3d(p.x(), p.y(), 0.45), yaw, frustum, 0);
      if (u < config.min_utility_cells) continue;
      best = std::max(best, double(u) * std::exp(-0.5 * (p - start).norm()));
    }
  }
  EXPECT_EQ(nbv.candidates, candidates);
  EXPECT_EQ(nbv.reachable, candidates);
  EXPECT_EQ(nbv.views_evaluated, 8 * candidates);
  EXPECT_NEAR(nbv.view.score, best, 1e-9 * best);
  EXPECT_NEAR(nbv.view.score, double(nbv.view.utility_cells) * std::exp(-0.5 * nbv.view.cost_m),
              1e-9 * best);
  EXPECT_EQ(nbv.path_world.back(), nbv.view.position_world);
  // The chosen view looks out of the explored block.
  EXPECT_GT(nbv.view.utility_cells, 100U);
}

TEST(NextBestViewTest, NearestFrontierTakesTheShortestPath) {
  const ExplorationGrid grid = smallGrid();
  StraightLinePlanner planner(grid);
  NbvConfig config = smallConfig();
  config.strategy = ExploreStrategy::kNearestFrontier;
  const Vec3d robot(1.5, 2.2, 0.0);  // near the west side
  const NbvResult nbv = computeNextBestView(grid, 0, robot, SensorFrustum{}, planner, config);
  ASSERT_TRUE(nbv.found);
  double nearest = INFINITY;
  for (const Vec3d& p : frontierCandidates(grid, config)) {
    const double d = (p - Vec3d(1.5, 2.2, 0.3)).norm();
    if (d >= config.min_distance_m) nearest = std::min(nearest, d);
  }
  EXPECT_NEAR(nbv.view.cost_m, nearest, 1e-12);
  EXPECT_EQ(nbv.views_evaluated, 0U);  // no utility
  // It faces the unexplored side: west.
  EXPECT_NEAR(std::abs(std::remainder(nbv.view.yaw_rad - std::numbers::pi, 2.0 * std::numbers::pi)),
              0.0, 0.8);
}

TEST(NextBestViewTest, IntentionsOfOthersMoveTheChoice) {
  ExplorationGrid grid = smallGrid();
  StraightLinePlanner planner(grid);
  const NbvConfig config = smallConfig();
  const SensorFrustum frustum;
  const Vec3d robot(2.0, 2.0, 0.0);
  const NbvResult first = computeNextBestView(grid, 0, robot, frustum, planner, config);
  ASSERT_TRUE(first.found);
  // Robot 5 (beyond the paper's four bits) intends to see what robot 0's best view sees.
  const Vec3d eye(first.view.position_world.x(), first.view.position_world.y(), 0.45);
  grid.setIntentions(5, cellsVisibleFrom(grid, eye, first.view.yaw_rad, frustum, 0));
  const NbvResult second = computeNextBestView(grid, 0, robot, frustum, planner, config);
  ASSERT_TRUE(second.found);
  EXPECT_LT(second.view.score, first.view.score);
  EXPECT_LT(countUnexploredVisible(grid, eye, first.view.yaw_rad, frustum, 0),
            first.view.utility_cells / 4);
  // Robot 5's own view of the same cells is unchanged by its own intentions.
  EXPECT_EQ(countUnexploredVisible(grid, eye, first.view.yaw_rad, frustum, 5),
            first.view.utility_cells);
}

TEST(NextBestViewTest, NothingToExploreIsSaid) {
  ExplorationGridConfig c;
  c.box_world.min = Vec3d(0, 0, 0);
  c.box_world.max = Vec3d(2, 2, 1);
  ExplorationGrid grid(c);
  StraightLinePlanner planner(grid);
  const NbvConfig config = smallConfig();
  // Nothing explored: no frontier at all.
  NbvResult r = computeNextBestView(grid, 0, Vec3d(1, 1, 0), SensorFrustum{}, planner, config);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.why_not, "no frontier left");
  // Everything explored: no frontier either.
  for (int z = 0; z < grid.dims().z(); ++z)
    for (int y = 0; y < grid.dims().y(); ++y)
      for (int x = 0; x < grid.dims().x(); ++x) grid.markExplored(Vec3i(x, y, z));
  r = computeNextBestView(grid, 0, Vec3d(1, 1, 0), SensorFrustum{}, planner, config);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(grid.numBorder(), 0U);
  // A robot outside the explored space cannot plan.
  const ExplorationGrid block = smallGrid();
  StraightLinePlanner block_planner(block);
  r = computeNextBestView(block, 0, Vec3d(7.5, 5.5, 0), SensorFrustum{}, block_planner, config);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.why_not.find("not free"), std::string::npos);
  NbvConfig bad = config;
  bad.yaws = 0;
  EXPECT_THROW(
      (void)computeNextBestView(block, 0, Vec3d(2, 2, 0), SensorFrustum{}, block_planner, bad),
      InputError);
}

}  // namespace
}  // namespace hobos::explore
