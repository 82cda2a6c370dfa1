// Grid planners (A*, D* Lite, D*) against a brute-force Dijkstra on random grids, before and
// after random changes; bad input; the exploration styles for unknown cells.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <queue>
#include <random>
#include <vector>

#include "hobos/plan/dstar.h"
#include "hobos/plan/dstar_lite.h"
#include "hobos/plan/grid_astar.h"
#include "hobos/plan/grid_map.h"

namespace hobos::plan {
namespace {

// Reference: Dijkstra from start over every cell.
double dijkstra(const GridMap& map, Cell start, Cell goal) {
  const int s = map.index(start);
  const int t = map.index(goal);
  if (s < 0 || t < 0) return kInfiniteCost;
  std::vector<double> dist(static_cast<size_t>(map.size()), kInfiniteCost);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[static_cast<size_t>(s)] = 0.0;
  open.push({0.0, s});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[static_cast<size_t>(u)]) continue;
    const Cell cu = map.cell(u);
    for (int k = 0; k < 8; ++k) {
      const Cell cv{cu.x + kNeighbourDx[k], cu.y + kNeighbourDy[k]};
      const int v = map.index(cv);
      if (v < 0) continue;
      const double dv = d + map.arcCost(cu, cv);
      if (dv < dist[static_cast<size_t>(v)]) {
        dist[static_cast<size_t>(v)] = dv;
        open.push({dv, v});
      }
    }
  }
  return dist[static_cast<size_t>(t)];
}

// The planner's path joins start to goal through finite arcs summing to its cost.
void expectConsistentPath(const GridPlanner& planner, const char* name) {
  SCOPED_TRACE(name);
  if (!planner.hasPath()) {
    EXPECT_TRUE(planner.path().empty());
    return;
  }
  const std::vector<Cell>& path = planner.path();
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), planner.start());
  EXPECT_EQ(path.back(), planner.goal());
  double sum = 0.0;
  for (size_t i = 1; i < path.size(); ++i) sum += planner.map().arcCost(path[i - 1], path[i]);
  EXPECT_NEAR(sum, planner.cost(), 1e-9);
}

Cell randomFreeCell(const GridMap& map, std::mt19937& rng) {
  std::uniform_int_distribution<int> ux(0, map.width() - 1);
  std::uniform_int_distribution<int> uy(0, map.height() - 1);
  for (int tries = 0; tries < 10000; ++tries) {
    const Cell c{ux(rng), uy(rng)};
    if (map.state(c) == CellState::kFree) return c;
  }
  return {0, 0};
}

CellChange randomChange(Cell c, std::mt19937& rng, int max_cost) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<int> cost(1, max_cost);
  const int k = kind(rng);
  if (k < 4) return {c, CellState::kOccupied, kFreeCost};
  if (k < 5) return {c, CellState::kUnknown, kFreeCost};
  return {c, CellState::kFree, static_cast<double>(cost(rng))};
}

// Cell costs 1..max_cost; with max_cost 1 many paths tie, which is where rounding in the
// planners' keys matters.
GridMap randomGrid(std::mt19937& rng, UnknownStyle style, int max_cost) {
  std::uniform_int_distribution<int> size(20, 60);
  std::uniform_real_distribution<double> obstacle_fraction(0.10, 0.35);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<int> cost(1, max_cost);
  const int w = size(rng);
  const int h = size(rng);
  const double p = obstacle_fraction(rng);
  GridMap map(w, h, CellState::kFree, style, 8);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double r = u01(rng);
      if (r < p) {
        map.set({x, y}, CellState::kOccupied);
      } else if (r < p + 0.05) {
        map.set({x, y}, CellState::kUnknown);
      } else {
        map.set({x, y}, CellState::kFree, static_cast<double>(cost(rng)));
      }
    }
  }
  return map;
}

TEST(GridPlanners, EqualDijkstraOnRandomGridsBeforeAndAfterChanges) {
  int with_path = 0;
  int checks = 0;
  for (unsigned seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    const UnknownStyle style = static_cast<UnknownStyle>(seed % 3);
    const int max_cost = seed % 2 == 0 ? 5 : 1;
    const GridMap map = randomGrid(rng, style, max_cost);
    const Cell start = randomFreeCell(map, rng);
    const Cell goal = randomFreeCell(map, rng);
    std::vector<std::unique_ptr<GridPlanner>> planners;
    planners.push_back(std::make_unique<GridAStar>(map));
    planners.push_back(std::make_unique<DStarLite>(map));
    planners.push_back(std::make_unique<DStar>(map));
    const char* names[] = {"A*", "D* Lite", "D*"};
    const double expected = dijkstra(map, start, goal);
    for (size_t p = 0; p < planners.size(); ++p) {
      SCOPED_TRACE(names[p]);
      EXPECT_EQ(planners[p]->plan(start, goal), expected < kInfiniteCost);
      if (expected < kInfiniteCost) {
        EXPECT_NEAR(planners[p]->cost(), expected, 1e-9);
      } else {
        EXPECT_FALSE(planners[p]->hasPath());
      }
      expectConsistentPath(*planners[p], names[p]);
    }
    if (expected < kInfiniteCost) ++with_path;

    std::uniform_int_distribution<int> ux(0, map.width() - 1);
    std::uniform_int_distribution<int> uy(0, map.height() - 1);
    for (int round = 0; round < 5; ++round) {
      SCOPED_TRACE(::testing::Message() << "round " << round);
      std::vector<CellChange> changes;
      for (int i = 0; i < 8; ++i)
        changes.push_back(randomChange({ux(rng), uy(rng)}, rng, max_cost));
      // Cells on the current path (never the start or the goal themselves, mostly).
      const std::vector<Cell> path = planners[1]->path();
      for (int i = 0; i < 3 && path.size() > 2; ++i) {
        std::uniform_int_distribution<size_t> on(1, path.size() - 2);
        changes.push_back(randomChange(path[on(rng)], rng, max_cost));
      }
      // Every other round, the robot also moves two cells along its path.
      Cell new_start = planners[0]->start();
      if (round % 2 == 1 && path.size() > 3) new_start = path[2];
      // The last round, it jumps to any free cell (possibly never searched).
      if (round == 4) new_start = randomFreeCell(planners[0]->map(), rng);
      for (auto& planner : planners) {
        planner->moveStart(new_start);
        planner->update(changes);
      }
      const GridMap& changed = planners[0]->map();
      const double expected_after = dijkstra(changed, new_start, goal);
      for (size_t p = 0; p < planners.size(); ++p) {
        SCOPED_TRACE(names[p]);
        EXPECT_EQ(planners[p]->hasPath(), expected_after < kInfiniteCost);
        if (expected_after < kInfiniteCost) {
          EXPECT_NEAR(planners[p]->cost(), expected_after, 1e-9);
        }
        expectConsistentPath(*planners[p], names[p]);
        ++checks;
      }
    }
  }
  EXPECT_GT(with_path, 200);  // most random grids connect start and goal
  EXPECT_EQ(checks, 300 * 5 * 3);
}

// Repairs are incremental: after blocking cells near the robot, D* Lite and D* expand far fewer
// states than a search from scratch on the changed grid (a count, not a time).
TEST(GridPlanners, LocalRepairExpandsFewerStatesThanScratch) {
  GridMap map(120, 120);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cost(1, 5);
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 120; ++x) map.set({x, y}, CellState::kFree, cost(rng));
  }
  const Cell start{5, 5};
  const Cell goal{110, 110};
  std::vector<CellChange> changes;
  for (int y = 8; y < 13; ++y) {
    for (int x = 8; x < 13; ++x) changes.push_back({{x, y}, CellState::kOccupied, 1.0});
  }
  GridMap changed = map;
  for (const CellChange& c : changes) changed.set(c.cell, c.state);
  const double expected = dijkstra(changed, start, goal);

  DStarLite lite(map);
  ASSERT_TRUE(lite.plan(start, goal));
  const long lite_initial = lite.expansions();
  ASSERT_TRUE(lite.update(changes));
  EXPECT_NEAR(lite.cost(), expected, 1e-9);
  DStarLite lite_scratch(changed);
  ASSERT_TRUE(lite_scratch.plan(start, goal));
  EXPECT_LT(10 * (lite.expansions() - lite_initial), lite_scratch.expansions());

  DStar dstar(map);
  ASSERT_TRUE(dstar.plan(start, goal));
  const long dstar_initial = dstar.expansions();
  ASSERT_TRUE(dstar.update(changes));
  EXPECT_NEAR(dstar.cost(), expected, 1e-9);
  DStar dstar_scratch(changed);
  ASSERT_TRUE(dstar_scratch.plan(start, goal));
  EXPECT_LT(10 * (dstar.expansions() - dstar_initial), dstar_scratch.expansions());
}

TEST(GridPlanners, NoPathForBadInput) {
  GridMap map(30, 30);
  // A closed ring of obstacles around (20, 20).
  for (int i = 17; i <= 23; ++i) {
    for (const Cell c : {Cell{i, 17}, Cell{i, 23}, Cell{17, i}, Cell{23, i}}) {
      map.set(c, CellState::kOccupied);
    }
  }
  map.set({5, 5}, CellState::kOccupied);
  std::vector<std::unique_ptr<GridPlanner>> planners;
  planners.push_back(std::make_unique<GridAStar>(map));
  planners.push_back(std::make_unique<DStarLite>(map));
  planners.push_back(std::make_unique<DStar>(map));
  for (auto& planner : planners) {
    EXPECT_FALSE(planner->plan({1, 1}, {20, 20}));  // unreachable
    EXPECT_FALSE(planner->hasPath());
    EXPECT_TRUE(planner->path().empty());
    EXPECT_EQ(planner->cost(), kInfiniteCost);
    EXPECT_FALSE(planner->plan({20, 20}, {1, 1}));  // start enclosed
    EXPECT_FALSE(planner->plan({5, 5}, {1, 1}));    // start in an obstacle
    EXPECT_FALSE(planner->plan({1, 1}, {5, 5}));    // goal in an obstacle
    EXPECT_FALSE(planner->plan({-1, 1}, {1, 1}));   // out of range
    EXPECT_FALSE(planner->plan({1, 1}, {1, 30}));
    EXPECT_FALSE(planner->replan());
    // Opening the ring makes the goal reachable again after a repair.
    ASSERT_FALSE(planner->plan({1, 1}, {20, 20}));
    planner->updateCell({{17, 20}, CellState::kFree, 1.0});
    EXPECT_TRUE(planner->replan());
    EXPECT_NEAR(planner->cost(), dijkstra(planner->map(), {1, 1}, {20, 20}), 1e-9);
    // A goal freed after plan() works too.
    ASSERT_FALSE(planner->plan({1, 1}, {5, 5}));
    planner->updateCell({{5, 5}, CellState::kFree, 1.0});
    EXPECT_TRUE(planner->replan());
    EXPECT_NEAR(planner->cost(), 4.0 * std::sqrt(2.0), 1e-9);
    // Start equal to goal.
    EXPECT_TRUE(planner->plan({3, 3}, {3, 3}));
    EXPECT_EQ(planner->cost(), 0.0);
    EXPECT_EQ(planner->path().size(), 1u);
  }
  // An empty map.
  DStarLite empty(GridMap(0, 0));
  EXPECT_FALSE(empty.plan({0, 0}, {0, 0}));
}

TEST(GridMap, IndexCostsAndBadInput) {
  GridMap map(10, 5);
  EXPECT_EQ(map.size(), 50);
  EXPECT_EQ(map.index({3, 2}), 23);
  EXPECT_EQ(map.cell(23), (Cell{3, 2}));
  EXPECT_EQ(map.index({10, 0}), -1);
  EXPECT_EQ(map.index({0, -1}), -1);
  EXPECT_EQ(map.cellCost({-1, 0}), kInfiniteCost);
  EXPECT_EQ(map.state({0, 5}), CellState::kOccupied);
  EXPECT_FALSE(map.set({0, 5}, CellState::kFree));
  EXPECT_FALSE(map.set({0, 0}, CellState::kFree, std::nan("")));
  EXPECT_TRUE(map.set({0, 0}, CellState::kFree, 0.2));  // clamped to the lowest cost
  EXPECT_EQ(map.cellCost({0, 0}), kFreeCost);
  EXPECT_TRUE(map.set({1, 0}, CellState::kFree, kInfiniteCost));
  EXPECT_EQ(map.state({1, 0}), CellState::kOccupied);
  map.set({1, 0}, CellState::kFree, 3.0);
  EXPECT_DOUBLE_EQ(map.arcCost({0, 0}, {1, 0}), 2.0);
  EXPECT_DOUBLE_EQ(map.arcCost({1, 1}, {2, 2}), std::sqrt(2.0));
  EXPECT_EQ(map.arcCost({0, 0}, {2, 0}), kInfiniteCost);  // not neighbours
  map.set({2, 1}, CellState::kOccupied);
  EXPECT_EQ(map.arcCost({1, 1}, {2, 2}), kInfiniteCost);  // cuts the corner of (2, 1)
  EXPECT_EQ(map.arcCost({2, 1}, {3, 1}), kInfiniteCost);
  map.setGeometry(0.2, -1.0, 0.0);
  EXPECT_EQ(map.cellAt(-0.9, 0.5), (Cell{0, 2}));
  EXPECT_EQ(map.cellAt(std::nan(""), 0.5), std::nullopt);
  EXPECT_EQ(map.cellAt(1.0, 0.5), std::nullopt);
  EXPECT_EQ(map.cellAt(-1.1, 0.5), std::nullopt);
}

TEST(GridMap, AverageStyleUsesTheBlockMeanOfKnownCosts) {
  GridMap map(16, 8, CellState::kUnknown, UnknownStyle::kAverage, 8);
  EXPECT_EQ(map.cellCost({3, 3}), kFreeCost);  // nothing known yet
  std::vector<Cell> changed;
  map.set({0, 0}, CellState::kFree, 2.0, &changed);
  EXPECT_EQ(changed.size(), 64u);  // the cell and the block's 63 unknown cells
  map.set({1, 0}, CellState::kFree, 4.0);
  map.set({2, 0}, CellState::kOccupied);  // obstacles are not costs
  EXPECT_DOUBLE_EQ(map.cellCost({5, 5}), 3.0);
  EXPECT_EQ(map.cellCost({12, 5}), kFreeCost);  // another block
  EXPECT_EQ(map.cellCost({2, 0}), kInfiniteCost);
}

// A band of unknown cells between start and goal (known cells cost 2): the optimistic path
// crosses it, the pessimistic one goes around, the average one follows the blocks' known costs.
TEST(GridPlanners, ExplorationStylesForUnknownCells) {
  auto build = [](UnknownStyle style, double known_cost) {
    GridMap map(40, 24, CellState::kFree, style, 8);
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 40; ++x) map.set({x, y}, CellState::kFree, known_cost);
    }
    for (int y = 0; y < 16; ++y) {
      for (int x = 16; x < 24; ++x) map.set({x, y}, CellState::kUnknown);
    }
    return map;
  };
  const Cell start{4, 8};
  const Cell goal{35, 8};
  auto crossesUnknown = [](const GridPlanner& planner) {
    for (const Cell& c : planner.path()) {
      if (planner.map().state(c) == CellState::kUnknown) return true;
    }
    return false;
  };
  for (int which = 0; which < 3; ++which) {
    SCOPED_TRACE(which);
    auto make = [&](UnknownStyle style, double known_cost) -> std::unique_ptr<GridPlanner> {
      if (which == 0) return std::make_unique<GridAStar>(build(style, known_cost));
      if (which == 1) return std::make_unique<DStarLite>(build(style, known_cost));
      return std::make_unique<DStar>(build(style, known_cost));
    };
    auto optimistic = make(UnknownStyle::kOptimistic, 2.0);
    auto pessimistic = make(UnknownStyle::kPessimistic, 2.0);
    ASSERT_TRUE(optimistic->plan(start, goal));
    ASSERT_TRUE(pessimistic->plan(start, goal));
    EXPECT_TRUE(crossesUnknown(*optimistic));
    EXPECT_FALSE(crossesUnknown(*pessimistic));
    EXPECT_GT(pessimistic->cost(), optimistic->cost());
    EXPECT_NEAR(optimistic->cost(), dijkstra(optimistic->map(), start, goal), 1e-9);
    EXPECT_NEAR(pessimistic->cost(), dijkstra(pessimistic->map(), start, goal), 1e-9);
    // Average: the band's two blocks hold no known cell, so their unknown cells cost kFreeCost
    // and the band is crossed; once a known cell of cost 9 lies in each of them, their unknown
    // cells cost 9 and the path goes around.
    auto average = make(UnknownStyle::kAverage, 2.0);
    ASSERT_TRUE(average->plan(start, goal));
    EXPECT_TRUE(crossesUnknown(*average));
    std::vector<CellChange> expensive;
    for (int y = 0; y < 16; y += 8) expensive.push_back({{16, y}, CellState::kFree, 9.0});
    EXPECT_TRUE(average->update(expensive));
    EXPECT_DOUBLE_EQ(average->map().cellCost({20, 8}), 9.0);
    EXPECT_FALSE(crossesUnknown(*average));
    EXPECT_NEAR(average->cost(), dijkstra(average->map(), start, goal), 1e-9);
  }
}

}  // namespace
}  // namespace hobos::plan
