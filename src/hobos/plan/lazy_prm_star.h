#pragma once
// HOBOS's one-to-many Lazy-PRM* (paper 000 Section V-C, Algorithm 2; Bohlin and Kavraki's
// lazy PRM with PRM*'s connection radius): one roadmap, one lazy single-source search from
// the start that every goal shares, and a per-goal budget that is held.
//
// Written here rather than used from OMPL (ompl_lazy_prm.h) because, for this query, ours is
// measurably better (docs/benchmarks.md, lazy_prm_bench): OMPL answers one goal per query
// with an inner A* that does not poll its termination condition (goals overrun 1 ms by up to
// ~100x), deletes edges found invalid for good (the roadmap must be regrown when space that
// was unknown becomes free), and seeds from a process-wide RNG.
//
//  - Roadmap: uniform samples in the box (seeded), each checked once; the valid ones become
//    milestones until there are max_roadmap_vertices of them. Milestones closer than the
//    PRM* radius r = gamma (log n / n)^(1/d) (gamma from the free volume) are joined by
//    edges that are not checked until a search needs them.
//  - Search: Dijkstra from the start in which an edge is checked only when it would close
//    its end milestone (lazy weighted search); the result is the shortest path on the
//    roadmap's valid edges. The search is resumed goal by goal and stops at each goal's
//    deadline, so a goal costs its edge checks to nearby milestones plus the part of the
//    search it needs.
//  - Goals join the roadmap through the nearest milestones within 2r.
//  - markSpaceChanged() forgets every validity result and re-checks the samples (nothing is
//    deleted), so space that became free is used again.

#include <memory>

#include "hobos/plan/free_space.h"

namespace hobos::plan {

// The roadmap as plain data (for tests and viewers).
struct Roadmap {
  std::vector<Vec3d> milestones;           // valid samples
  std::vector<std::pair<int, int>> edges;  // milestone index pairs, each once
  std::vector<signed char> edge_validity;  // per edge: -1 invalid, 0 unchecked, 1 valid
  double connection_radius_m = 0.0;        // r: milestones join their k nearest within r
  int neighbours_k = 0;                    // k = ceil(e (1 + 1/d) ln n)
};

class LazyPrmStar final : public PathPlanner {
 public:
  // Throws std::invalid_argument on an invalid config or an empty function.
  LazyPrmStar(const LazyPrmConfig& config, PositionValidityFn validity);
  ~LazyPrmStar() override;
  LazyPrmStar(const LazyPrmStar&) = delete;
  LazyPrmStar& operator=(const LazyPrmStar&) = delete;

  [[nodiscard]] std::string name() const override { return "lazy-prm-star"; }
  // The roadmap is grown (or re-checked after a change) within budget.first_goal_s, which
  // also covers the first goal; every further goal gets budget.per_goal_s.
  MultiGoalResult planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                              const PlanBudget& budget = PlanBudget{}) override;
  void setValidityChecker(PositionValidityFn validity) override;
  void setOtherRobots(std::vector<Vec3d> positions) override;
  void markSpaceChanged() override;
  [[nodiscard]] bool isFree(const Vec3d& p_world) const override;

  // Shortens a path by straight shortcuts that stay free (greedy, farthest first).
  [[nodiscard]] std::vector<Vec3d> shortcut(const std::vector<Vec3d>& path) const;

  [[nodiscard]] Roadmap roadmap() const;
  [[nodiscard]] std::size_t roadmapVertexCount() const;
  [[nodiscard]] const LazyPrmConfig& config() const { return config_; }

 private:
  struct Impl;
  LazyPrmConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hobos::plan
