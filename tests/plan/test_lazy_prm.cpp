// One-to-many Lazy-PRM* (HOBOS's LazyPrmStar and OMPL's LazyPRMstar behind OmplLazyPrm) on
// OMPL-style 2-D test maps built here: success rate over fixed seeds, lengths against a
// grid-Dijkstra reference, unreachable and invalid cases, roadmap reuse, and space that
// becomes free. LazyPrmStar also: its lazy search against an eager Dijkstra on its roadmap,
// determinism, and the per-goal budget.

#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <queue>
#include <vector>

#include "hobos/plan/lazy_prm_star.h"
#include "hobos/plan/ompl_lazy_prm.h"

namespace hobos::plan {
namespace {

struct Rect {
  double x0, y0, x1, y1;
  [[nodiscard]] bool contains(double x, double y) const {
    return x >= x0 && x <= x1 && y >= y0 && y <= y1;
  }
};

struct TestMap {
  double size_m = 10.0;
  std::vector<Rect> obstacles;
  // Free with a margin around obstacles (the planner's view; paths are checked without it).
  [[nodiscard]] bool free(const Vec3d& p, double margin = 0.0) const {
    if (p.x() < 0.0 || p.y() < 0.0 || p.x() > size_m || p.y() > size_m) return false;
    for (const Rect& r : obstacles) {
      if (Rect{r.x0 - margin, r.y0 - margin, r.x1 + margin, r.y1 + margin}.contains(p.x(), p.y())) {
        return false;
      }
    }
    return true;
  }
};

// A wall across the map at x = 5 with a 0.8 m gap, some boxes, and an enclosed pocket.
TestMap narrowPassageMap() {
  TestMap m;
  m.obstacles = {{4.9, 0.0, 5.1, 4.6},
                 {4.9, 5.4, 5.1, 10.0},
                 {1.5, 1.5, 3.0, 3.5},
                 {1.0, 6.0, 3.5, 7.0},
                 {6.5, 1.0, 8.0, 3.0},
                 {6.5, 6.0, 7.0, 9.0},
                 // pocket enclosing (8.75, 8.75)
                 {8.0, 8.0, 9.5, 8.2},
                 {8.0, 9.3, 9.5, 9.5},
                 {8.0, 8.0, 8.2, 9.5},
                 {9.3, 8.0, 9.5, 9.5}};
  return m;
}

// A maze: walls with gaps alternating between the two sides.
TestMap mazeMap() {
  TestMap m;
  m.obstacles = {{0.0, 2.0, 8.5, 2.2},  {1.5, 4.0, 10.0, 4.2}, {0.0, 6.0, 8.5, 6.2},
                 {1.5, 8.0, 10.0, 8.2}, {4.0, 2.2, 4.2, 3.2},  {6.0, 4.2, 6.2, 5.2}};
  return m;
}

LazyPrmConfig configFor(const TestMap& m) {
  LazyPrmConfig c;
  c.bounds_min_m = Vec3d(0.0, 0.0, 0.0);
  c.bounds_max_m = Vec3d(m.size_m, m.size_m, 1.0);
  c.plane_height_m = 0.3;
  return c;
}

// Shortest 8-connected grid path lengths from `start` (cells of `res`; an edge needs both
// cells free and, diagonally, both side cells free).
class GridDijkstra {
 public:
  GridDijkstra(const TestMap& m, const Vec3d& start, double res) : m_(m), res_(res) {
    n_ = static_cast<int>(std::round(m.size_m / res));
    free_.resize(static_cast<std::size_t>(n_ * n_));
    for (int j = 0; j < n_; ++j) {
      for (int i = 0; i < n_; ++i) free_[idx(i, j)] = m.free(center(i, j));
    }
    dist_.assign(free_.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    const std::size_t s = cellOf(start);
    dist_[s] = 0.0;
    open.push({0.0, s});
    while (!open.empty()) {
      const auto [d, c] = open.top();
      open.pop();
      if (d > dist_[c]) continue;
      const int ci = static_cast<int>(c) % n_;
      const int cj = static_cast<int>(c) / n_;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          const int ni = ci + di;
          const int nj = cj + dj;
          if (ni < 0 || nj < 0 || ni >= n_ || nj >= n_ || !free_[idx(ni, nj)]) continue;
          if (di != 0 && dj != 0 && (!free_[idx(ci + di, cj)] || !free_[idx(ci, cj + dj)])) {
            continue;
          }
          const double nd = d + res_ * std::hypot(di, dj);
          if (nd < dist_[idx(ni, nj)]) {
            dist_[idx(ni, nj)] = nd;
            open.push({nd, idx(ni, nj)});
          }
        }
      }
    }
  }
  // Grid distance to the goal's cell (infinity when not connected); the offsets of start and
  // goal from their cell centres are below res.
  [[nodiscard]] double distance(const Vec3d& goal) const { return dist_[cellOf(goal)]; }

 private:
  [[nodiscard]] std::size_t idx(int i, int j) const { return static_cast<std::size_t>(j * n_ + i); }
  [[nodiscard]] Vec3d center(int i, int j) const {
    return {(i + 0.5) * res_, (j + 0.5) * res_, 0.3};
  }
  [[nodiscard]] std::size_t cellOf(const Vec3d& p) const {
    const int i = std::clamp(static_cast<int>(p.x() / res_), 0, n_ - 1);
    const int j = std::clamp(static_cast<int>(p.y() / res_), 0, n_ - 1);
    return idx(i, j);
  }
  const TestMap& m_;
  double res_;
  int n_ = 0;
  std::vector<bool> free_;
  std::vector<double> dist_;
};

// How each planner is seeded, and how far over its 1 ms a goal may run (OMPL's inner search
// does not poll its budget; with the roadmap cap an enclosed goal was observed at 0.7-1.7 s,
// and at 6.5 s beside four other jobs on two cores: a hang guard, not a timing test).
template <typename Planner>
struct Traits;

template <>
struct Traits<OmplLazyPrm> {
  static std::unique_ptr<OmplLazyPrm> make(LazyPrmConfig c, PositionValidityFn f, unsigned s) {
    // OMPL's seed is process-wide: re-seeding after the first RNG exists logs an error but
    // still makes the following planners deterministic.
    ompl::RNG::setSeed(1000U + s);
    return std::make_unique<OmplLazyPrm>(c, std::move(f));
  }
  static constexpr double kGoalBound_s = 30.0;
  // For the success-rate tests: wide enough that a loaded machine does not turn a slow goal
  // into a failure (the 1 ms budget is measured in bench/lazy_prm_bench).
  static constexpr PlanBudget kWideBudget{1.0, 0.01};
};

template <>
struct Traits<LazyPrmStar> {
  static std::unique_ptr<LazyPrmStar> make(LazyPrmConfig c, PositionValidityFn f, unsigned s) {
    c.seed = 1000U + s;
    return std::make_unique<LazyPrmStar>(c, std::move(f));
  }
  // 1 ms plus one edge check and the clock's granularity, with a wide margin for a loaded
  // machine (this is a hang guard, not a timing test: bench/lazy_prm_bench measures it).
  static constexpr double kGoalBound_s = 0.05;
  static constexpr PlanBudget kWideBudget{5.0, 0.1};
};

template <typename Planner>
std::unique_ptr<Planner> makePlanner(const TestMap& map, unsigned seed, double margin = 0.0) {
  return Traits<Planner>::make(
      configFor(map), [&map, margin](const Vec3d& p) { return map.free(p, margin); }, seed);
}

template <typename Planner>
class LazyPrmTest : public ::testing::Test {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
};

using Planners = ::testing::Types<LazyPrmStar, OmplLazyPrm>;
TYPED_TEST_SUITE(LazyPrmTest, Planners);

struct Stats {
  int attempts = 0;
  int successes = 0;
  double worst_ratio = 0.0;
  double sum_ratio = 0.0;
  double worst_raw_ratio = 0.0;
  double first_goal_s = 0.0;
  double extra_goal_s = 0.0;
  int extra_goals = 0;
  int collisions = 0;  // dense samples of returned paths inside obstacles
};

template <typename Planner>
Stats runSeeds(const TestMap& map, const Vec3d& start, const std::vector<Vec3d>& goals, int seeds) {
  const GridDijkstra grid(map, start, 0.05);
  Stats st;
  for (int s = 0; s < seeds; ++s) {
    const auto prm = makePlanner<Planner>(map, static_cast<unsigned>(s), 0.03);
    const MultiGoalResult r = prm->planToGoals(start, goals, Traits<Planner>::kWideBudget);
    EXPECT_TRUE(r.start_valid);
    for (std::size_t g = 0; g < goals.size(); ++g) {
      const double ref = grid.distance(goals[g]);
      EXPECT_TRUE(std::isfinite(ref)) << "test goal not reachable on the grid";
      if (!std::isfinite(ref)) continue;
      const GoalResult& gr = r.goals[g];
      ++st.attempts;
      (g == 0 ? st.first_goal_s : st.extra_goal_s) += gr.solve_time_s;
      if (g > 0) ++st.extra_goals;
      if (!gr.reachable) continue;
      ++st.successes;
      const double ratio = gr.simplified_length_m / ref;
      st.worst_ratio = std::max(st.worst_ratio, ratio);
      st.sum_ratio += ratio;
      st.worst_raw_ratio = std::max(st.worst_raw_ratio, gr.length_m / ref);
      // The path is collision-free at dense samples and joins start and goal.
      EXPECT_LT((gr.path.front() - Vec3d(start.x(), start.y(), 0.3)).norm(), 1e-9);
      EXPECT_LT((gr.path.back() - Vec3d(goals[g].x(), goals[g].y(), 0.3)).norm(), 1e-3);
      for (std::size_t i = 1; i < gr.simplified_path.size(); ++i) {
        const Vec3d a = gr.simplified_path[i - 1];
        const Vec3d b = gr.simplified_path[i];
        const int n = static_cast<int>(std::ceil((b - a).norm() / 0.01)) + 1;
        for (int k = 0; k <= n; ++k) {
          if (!map.free(a + (static_cast<double>(k) / n) * (b - a))) ++st.collisions;
        }
      }
    }
  }
  std::printf(
      "  success %d/%d (%.1f%%), simplified/grid mean %.3f worst %.3f, raw/grid worst %.3f, "
      "first goal %.3f s, extra goals %.2f ms each (%s)\n",
      st.successes, st.attempts, 100.0 * st.successes / st.attempts,
      st.sum_ratio / std::max(st.successes, 1), st.worst_ratio, st.worst_raw_ratio,
      st.first_goal_s / seeds, 1e3 * st.extra_goal_s / std::max(st.extra_goals, 1),
      makePlanner<Planner>(map, 0)->name().c_str());
  return st;
}

void checkStats(const Stats& st) {
  EXPECT_EQ(st.collisions, 0);
  EXPECT_GE(st.successes, static_cast<int>(std::ceil(0.97 * st.attempts)));
  // An 8-connected grid path is up to 8% longer than the true shortest path; the PRM path
  // after shortcutting is within 20% of the grid's.
  EXPECT_LE(st.worst_ratio, 1.2);
}

TYPED_TEST(LazyPrmTest, NarrowPassageMapOverThirtySeeds) {
  const TestMap map = narrowPassageMap();
  const std::vector<Vec3d> goals = {{8.5, 5.0, 0}, {9.0, 1.0, 0}, {4.0, 9.0, 0},
                                    {8.0, 4.0, 0}, {6.0, 9.5, 0}, {2.0, 5.0, 0}};
  checkStats(runSeeds<TypeParam>(map, Vec3d(0.5, 0.5, 0.0), goals, 30));
}

TYPED_TEST(LazyPrmTest, MazeMapOverThirtySeeds) {
  const TestMap map = mazeMap();
  const std::vector<Vec3d> goals = {
      {9.0, 9.0, 0}, {1.0, 7.0, 0}, {5.0, 5.0, 0}, {9.5, 3.0, 0}, {0.5, 9.5, 0}};
  checkStats(runSeeds<TypeParam>(map, Vec3d(0.5, 0.5, 0.0), goals, 30));
}

TYPED_TEST(LazyPrmTest, EnclosedGoalIsUnreachableWithinBudget) {
  const TestMap map = narrowPassageMap();
  const auto prm = makePlanner<TypeParam>(map, 7);
  const MultiGoalResult r = prm->planToGoals({0.5, 0.5, 0}, {{2.0, 9.0, 0}, {8.75, 8.75, 0}});
  ASSERT_EQ(r.goals.size(), 2U);
  EXPECT_TRUE(r.goals[0].reachable);
  EXPECT_FALSE(r.goals[1].reachable);
  EXPECT_TRUE(std::isinf(r.goals[1].length_m));
  std::printf("  enclosed goal answered in %.4f s (%s)\n", r.goals[1].solve_time_s,
              prm->name().c_str());
  EXPECT_LT(r.goals[1].solve_time_s, Traits<TypeParam>::kGoalBound_s);
  // The enclosed goal first: at most the whole first budget, then stop.
  const MultiGoalResult r2 = prm->planToGoals({0.5, 0.5, 0}, {{8.75, 8.75, 0}});
  EXPECT_FALSE(r2.goals[0].reachable);
  EXPECT_LT(r2.total_time_s, 1.0 + Traits<TypeParam>::kGoalBound_s);
}

TYPED_TEST(LazyPrmTest, InvalidStartOrGoalIsUnreachableImmediately) {
  const TestMap map = narrowPassageMap();
  const auto prm = makePlanner<TypeParam>(map, 3);
  const std::vector<Vec3d> goals = {{8.5, 5.0, 0}, {2.0, 9.0, 0}};
  for (const Vec3d& bad :
       {Vec3d(2.0, 2.0, 0), Vec3d(-1.0, 0.5, 0), Vec3d(std::nan(""), 0.5, 0), Vec3d(5.0, 2.0, 0)}) {
    const MultiGoalResult r = prm->planToGoals(bad, goals);
    EXPECT_FALSE(r.start_valid);
    for (const GoalResult& g : r.goals) EXPECT_FALSE(g.reachable);
    EXPECT_LT(r.total_time_s, 0.01);
  }
  const MultiGoalResult r =
      prm->planToGoals({0.5, 0.5, 0}, {{2.0, 2.0, 0}, {std::nan(""), 1.0, 0}, {11.0, 1.0, 0}});
  for (const GoalResult& g : r.goals) EXPECT_FALSE(g.reachable);
  EXPECT_TRUE(prm->planToGoals({0.5, 0.5, 0}, {}).goals.empty());
}

TYPED_TEST(LazyPrmTest, OtherRobotsBlockThePassage) {
  const TestMap map = narrowPassageMap();
  const auto prm = makePlanner<TypeParam>(map, 11);
  const Vec3d start(0.5, 0.5, 0);
  const Vec3d goal(8.5, 5.0, 0);
  EXPECT_TRUE(prm->planToGoals(start, {goal}).goals[0].reachable);
  prm->setOtherRobots({Vec3d(5.0, 5.0, 1.0)});  // in the gap; its z is ignored in 2-D
  EXPECT_FALSE(prm->isFree({5.3, 5.0, 0}));
  const MultiGoalResult blocked = prm->planToGoals(start, {goal, {4.6, 5.0, 0}});
  EXPECT_FALSE(blocked.goals[0].reachable);
  EXPECT_FALSE(blocked.goals[1].reachable);  // inside the robot's disc: never planned
  prm->setOtherRobots({});
  EXPECT_TRUE(prm->planToGoals(start, {goal}).goals[0].reachable);
}

TYPED_TEST(LazyPrmTest, SpaceThatBecomesFreeIsUsedAfterMarkSpaceChanged) {
  TestMap map;  // a full wall: the right half is unknown/blocked at first
  map.obstacles = {{4.9, 0.0, 5.1, 10.0}};
  bool wall = true;
  const auto prm = Traits<TypeParam>::make(
      configFor(map),
      [&map, &wall](const Vec3d& p) {
        return map.free(p) || (!wall && p.x() > 0.0 && p.x() < 10.0 && p.y() > 0.0 && p.y() < 10.0);
      },
      5);
  const Vec3d start(1.0, 5.0, 0);
  const Vec3d goal(9.0, 5.0, 0);
  const MultiGoalResult before = prm->planToGoals(start, {goal}, PlanBudget{0.3, 1e-3});
  EXPECT_FALSE(before.goals[0].reachable);
  wall = false;
  prm->markSpaceChanged();  // edges through the wall were found invalid: check again
  const MultiGoalResult after = prm->planToGoals(start, {goal});
  ASSERT_TRUE(after.goals[0].reachable);
  EXPECT_NEAR(after.goals[0].simplified_length_m, 8.0, 0.8);

  // The same through setValidityChecker with a new function.
  const auto prm2 = makePlanner<TypeParam>(map, 6);
  EXPECT_FALSE(prm2->planToGoals(start, {goal}, PlanBudget{0.3, 1e-3}).goals[0].reachable);
  TestMap opened = map;
  opened.obstacles = {{4.9, 0.0, 5.1, 4.0}, {4.9, 6.0, 5.1, 10.0}};
  prm2->setValidityChecker([opened](const Vec3d& p) { return opened.free(p); });
  EXPECT_TRUE(prm2->planToGoals(start, {goal}).goals[0].reachable);
}

TYPED_TEST(LazyPrmTest, RoadmapIsReusedAcrossGoals) {
  const TestMap map = narrowPassageMap();
  const auto prm = makePlanner<TypeParam>(map, 9);
  std::vector<Vec3d> goals;
  for (int i = 0; i < 40; ++i) goals.emplace_back(0.5 + 0.2 * i, 9.8 - 0.05 * i, 0.0);
  const MultiGoalResult r = prm->planToGoals({0.5, 0.5, 0}, goals, Traits<TypeParam>::kWideBudget);
  const std::size_t vertices = prm->roadmapVertexCount();
  int reachable = 0;
  double extra_s = 0.0;
  int extra = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (!prm->isFree(goals[i])) continue;
    reachable += r.goals[i].reachable ? 1 : 0;
    if (i > 0) {
      extra_s += r.goals[i].solve_time_s;
      ++extra;
    }
  }
  std::printf("  roadmap %zu vertices; %d/%d free goals reached; first %.3f s, then %.3f ms (%s)\n",
              vertices, reachable, extra + 1, r.goals[0].solve_time_s,
              1e3 * extra_s / std::max(extra, 1), prm->name().c_str());
  EXPECT_GT(vertices, 100U);
  EXPECT_GE(reachable, static_cast<int>(0.9 * (extra + 1)));
  EXPECT_LT(r.total_time_s,
            5.0 + 0.1 * static_cast<double>(goals.size()) +
                Traits<TypeParam>::kGoalBound_s * static_cast<double>(goals.size()));
}

// A second implementation: Dijkstra with every edge checked up front, on LazyPrmStar's own
// roadmap plus the start's and the goal's arcs (k nearest milestones within 2r, and the
// direct arc within 2r). The lazy search must find the same lengths.
double eagerRoadmapDistance(const Roadmap& map, const FreeSpace& free, const Vec3d& start,
                            const Vec3d& goal) {
  const int n = static_cast<int>(map.milestones.size());
  const auto attach = [&](const Vec3d& p) {
    std::vector<std::pair<double, int>> near;
    for (int i = 0; i < n; ++i) {
      const double d = (map.milestones[static_cast<std::size_t>(i)] - p).norm();
      if (d <= 2.0 * map.connection_radius_m) near.emplace_back(d, i);
    }
    std::sort(near.begin(), near.end());
    near.resize(std::min<std::size_t>(near.size(), static_cast<std::size_t>(map.neighbours_k)));
    return near;
  };
  // Nodes: milestones 0..n-1, start n, goal n+1.
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<std::size_t>(n + 2));
  const auto node = [&](int i) {
    return i == n ? start : i == n + 1 ? goal : map.milestones[static_cast<std::size_t>(i)];
  };
  const auto link = [&](int a, int b) {
    if (!free.isMotionFree(node(a), node(b))) return;
    const double d = (node(a) - node(b)).norm();
    adj[static_cast<std::size_t>(a)].emplace_back(b, d);
    adj[static_cast<std::size_t>(b)].emplace_back(a, d);
  };
  for (const auto& [a, b] : map.edges) link(a, b);
  for (const auto& [d, i] : attach(start)) link(n, i);
  for (const auto& [d, i] : attach(goal)) link(n + 1, i);
  if ((goal - start).norm() <= 2.0 * map.connection_radius_m) link(n, n + 1);
  std::vector<double> dist(adj.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[static_cast<std::size_t>(n)] = 0.0;
  open.push({0.0, n});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(v)]) continue;
    for (const auto& [w, len] : adj[static_cast<std::size_t>(v)]) {
      if (d + len < dist[static_cast<std::size_t>(w)]) {
        dist[static_cast<std::size_t>(w)] = d + len;
        open.push({d + len, w});
      }
    }
  }
  return dist[static_cast<std::size_t>(n + 1)];
}

TEST(LazyPrmStarTest, LazySearchEqualsEagerDijkstraOnItsRoadmap) {
  const TestMap map = mazeMap();
  LazyPrmConfig config = configFor(map);
  config.max_roadmap_vertices = 400;
  config.simplify = false;
  const auto valid = [&map](const Vec3d& p) { return map.free(p, 0.03); };
  LazyPrmStar prm(config, valid);
  const FreeSpace free(config, valid);
  const Vec3d start(0.5, 0.5, 0.3);
  std::vector<Vec3d> goals;
  for (int i = 0; i < 60; ++i) goals.emplace_back(0.3 + 0.157 * i, 9.7 - 0.155 * i, 0.3);
  const MultiGoalResult r = prm.planToGoals(start, goals, PlanBudget{10.0, 10.0});
  const Roadmap roadmap = prm.roadmap();
  int compared = 0, reachable = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (!free.isFree(goals[i])) continue;
    const double eager = eagerRoadmapDistance(roadmap, free, start, goals[i]);
    ++compared;
    EXPECT_FALSE(r.goals[i].budget_exhausted);
    if (std::isinf(eager)) {
      EXPECT_FALSE(r.goals[i].reachable) << i;
    } else {
      ++reachable;
      ASSERT_TRUE(r.goals[i].reachable) << i;
      EXPECT_NEAR(r.goals[i].length_m, eager, 1e-9) << i;
    }
  }
  // Most edges were never checked: that is the point of the lazy search.
  const auto checked = std::count_if(roadmap.edge_validity.begin(), roadmap.edge_validity.end(),
                                     [](signed char v) { return v != 0; });
  std::printf("  %d goals compared (%d reachable); %td of %zu edges checked\n", compared, reachable,
              checked, roadmap.edges.size());
  EXPECT_GT(compared, 30);
  EXPECT_GT(reachable, 30);
}

TEST(LazyPrmStarTest, SameSeedSameAnswer) {
  const TestMap map = narrowPassageMap();
  const auto valid = [&map](const Vec3d& p) { return map.free(p); };
  const std::vector<Vec3d> goals = {{8.5, 5.0, 0}, {9.0, 1.0, 0}, {4.0, 9.0, 0}};
  LazyPrmStar a(configFor(map), valid);
  LazyPrmStar b(configFor(map), valid);
  const MultiGoalResult ra = a.planToGoals({0.5, 0.5, 0}, goals, PlanBudget{10.0, 10.0});
  const MultiGoalResult rb = b.planToGoals({0.5, 0.5, 0}, goals, PlanBudget{10.0, 10.0});
  for (std::size_t i = 0; i < goals.size(); ++i) {
    ASSERT_TRUE(ra.goals[i].reachable);
    EXPECT_EQ(ra.goals[i].path, rb.goals[i].path);
  }
}

TEST(LazyPrmStarTest, ZeroBudgetGivesUpInsteadOfSearching) {
  const TestMap map = mazeMap();
  LazyPrmStar prm(configFor(map), [&map](const Vec3d& p) { return map.free(p); });
  // The roadmap and the first goal get their second; later goals none.
  const MultiGoalResult r =
      prm.planToGoals({0.5, 0.5, 0}, {{1.0, 0.5, 0}, {9.0, 9.0, 0}}, PlanBudget{1.0, 0.0});
  EXPECT_TRUE(r.goals[0].reachable);
  EXPECT_FALSE(r.goals[1].reachable);
  EXPECT_TRUE(r.goals[1].budget_exhausted);
  // With a budget the same far goal is found on the same roadmap.
  const MultiGoalResult r2 = prm.planToGoals({0.5, 0.5, 0}, {{9.0, 9.0, 0}});
  EXPECT_TRUE(r2.goals[0].reachable);
}

// 3-D: a floor-to-ceiling slab at x = 2 with one window high up; the path must climb to it.
TEST(LazyPrmStarTest, ThreeDimensionalPathThroughAWindow) {
  const auto valid = [](const Vec3d& p) {
    if (std::abs(p.x() - 2.0) > 0.1) return true;
    return (p - Vec3d(2.0, 2.0, 3.0)).cwiseAbs().maxCoeff() < 0.4;
  };
  LazyPrmConfig config;
  config.use_3d = true;
  config.bounds_min_m = Vec3d(0.0, 0.0, 0.0);
  config.bounds_max_m = Vec3d(4.0, 4.0, 4.0);
  config.max_roadmap_vertices = 3000;
  LazyPrmStar prm(config, valid);
  const Vec3d start(0.5, 2.0, 0.5), goal(3.5, 2.0, 0.5);
  const MultiGoalResult r = prm.planToGoals(start, {goal, {2.0, 2.0, 1.0}}, PlanBudget{10, 10});
  ASSERT_TRUE(r.goals[0].reachable);
  EXPECT_FALSE(r.goals[1].reachable);  // inside the slab
  // Up to the window (z about 3) and back down: at least the two slanted legs.
  const double lower_bound = 2.0 * std::hypot(1.5 - 0.4, 3.0 - 0.4 - 0.5);
  EXPECT_GT(r.goals[0].length_m, lower_bound);
  const auto& path = r.goals[0].simplified_path;
  for (std::size_t i = 1; i < path.size(); ++i)
    for (int k = 0; k <= 100; ++k)
      EXPECT_TRUE(valid(path[i - 1] + (path[i] - path[i - 1]) * (k / 100.0)));
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
}

TEST(LazyPrmConfigTest, RejectsBadConfigs) {
  LazyPrmConfig c;
  EXPECT_TRUE(c.isValid());
  c.check_resolution_m = 0.0;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_FALSE(error.empty());
  EXPECT_THROW(OmplLazyPrm(c, [](const Vec3d&) { return true; }), std::invalid_argument);
  EXPECT_THROW(OmplLazyPrm(LazyPrmConfig{}, nullptr), std::invalid_argument);
  EXPECT_THROW(LazyPrmStar(c, [](const Vec3d&) { return true; }), std::invalid_argument);
  EXPECT_THROW(LazyPrmStar(LazyPrmConfig{}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace hobos::plan
