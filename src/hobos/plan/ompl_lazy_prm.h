#pragma once
// One-to-many queries on OMPL's LazyPRMstar (paper 000 Section V-C, Algorithm 2): one
// persistent OMPL roadmap, one OMPL query per goal. HOBOS's own LazyPrmStar
// (lazy_prm_star.h) answers the same queries within the per-goal budget; this one is kept
// to compare against and for users who want OMPL's planner.
//
// Handling of OMPL's limits:
//  - One goal per query: planToGoals() loops over the goals; each goal gets a fresh
//    ProblemDefinition after LazyPRM::clearQuery(), which keeps the roadmap (vertices,
//    edges and their lazily found validity), so later goals reuse what the first grew.
//  - Edges found invalid are removed from the roadmap for good: the roadmap is only valid
//    for the validity function it was built with. Whenever that function changes (unknown
//    space became free, other robots moved), the roadmap is cleared and regrown: call
//    setValidityChecker(), setOtherRobots() or markSpaceChanged(); all three clear it.
//  - Determinism: OMPL's sampler seeds come from one process-wide RNG. Call
//    ompl::RNG::setSeed() once, before the first planner is created (tests do; the library
//    never touches the global seed).
//  - Never hangs, but may overrun: every solve runs under a time-based termination
//    condition and the roadmap size is capped (max_roadmap_vertices), yet OMPL's inner
//    search does not poll the condition, so a goal can take tens of ms over its 1 ms.

#include <memory>

#include "hobos/plan/free_space.h"

namespace hobos::plan {

class OmplLazyPrm final : public PathPlanner {
 public:
  // Throws std::invalid_argument on an invalid config or empty function.
  OmplLazyPrm(const LazyPrmConfig& config, PositionValidityFn validity);
  ~OmplLazyPrm() override;
  OmplLazyPrm(const OmplLazyPrm&) = delete;
  OmplLazyPrm& operator=(const OmplLazyPrm&) = delete;

  [[nodiscard]] std::string name() const override { return "ompl-lazy-prm-star"; }
  // The first goal the planner is asked for gets budget.first_goal_s (while the roadmap
  // grows), each further one budget.per_goal_s.
  MultiGoalResult planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                              const PlanBudget& budget = PlanBudget{}) override;
  // These three clear the roadmap.
  void setValidityChecker(PositionValidityFn validity) override;
  void setOtherRobots(std::vector<Vec3d> positions) override;
  void markSpaceChanged() override;
  [[nodiscard]] bool isFree(const Vec3d& p_world) const override;

  [[nodiscard]] std::size_t roadmapVertexCount() const;
  [[nodiscard]] const LazyPrmConfig& config() const { return config_; }

 private:
  struct Impl;
  LazyPrmConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hobos::plan
