#include "hobos/plan/ompl_lazy_prm.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace hobos::plan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

struct OmplLazyPrm::Impl {
  Impl(const LazyPrmConfig& c, PositionValidityFn validity)
      : config(c), free(c, std::move(validity)) {}
  LazyPrmConfig config;
  FreeSpace free;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<og::LazyPRMstar> planner;

  [[nodiscard]] Vec3d toPosition(const ob::State* state) const {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    return {s->values[0], s->values[1], config.use_3d ? s->values[2] : config.plane_height_m};
  }

  void toState(const Vec3d& p, ob::State* state) const {
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    s->values[0] = p.x();
    s->values[1] = p.y();
    if (config.use_3d) s->values[2] = p.z();
  }

  void build() {
    const unsigned dims = config.use_3d ? 3U : 2U;
    space = std::make_shared<ob::RealVectorStateSpace>(dims);
    ob::RealVectorBounds bounds(dims);
    for (unsigned i = 0; i < dims; ++i) {
      bounds.setLow(i, config.bounds_min_m[static_cast<int>(i)]);
      bounds.setHigh(i, config.bounds_max_m[static_cast<int>(i)]);
    }
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(
        [this](const ob::State* state) { return free.isFree(toPosition(state)); });
    // The resolution is a fraction of the space's extent (its largest distance).
    si->setStateValidityCheckingResolution(
        std::min(1.0, config.check_resolution_m / space->getMaximumExtent()));
    si->setup();
    planner = std::make_shared<og::LazyPRMstar>(si);
  }

  void clearRoadmap() {
    if (planner) planner->clear();
  }

  // One query on the shared roadmap. Returns whether an exact path was found.
  bool solveOne(const Vec3d& start, const Vec3d& goal, double budget_s, GoalResult* out) {
    planner->clearQuery();  // keeps the roadmap
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> s(space);
    ob::ScopedState<> g(space);
    toState(start, s.get());
    toState(goal, g.get());
    pdef->setStartAndGoalStates(s, g, config.goal_tolerance_m);
    planner->setProblemDefinition(pdef);
    if (!planner->isSetup()) planner->setup();
    // Time-based, plus the roadmap cap (after a short grace so a capped roadmap still
    // searches for this goal).
    const auto t0 = Clock::now();
    const double budget = std::max(budget_s, 0.0);
    const double grace = std::min(budget, 2e-4);
    const auto cap = static_cast<unsigned>(config.max_roadmap_vertices);
    const ob::PlannerTerminationCondition ptc([this, t0, budget, grace, cap]() {
      const double t = secondsSince(t0);
      return t >= budget || (t >= grace && planner->milestoneCount() >= cap);
    });
    const ob::PlannerStatus status = planner->solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return false;
    auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
    if (!path || path->getStateCount() < 2) return false;
    out->path.clear();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) {
      out->path.push_back(toPosition(path->getState(i)));
    }
    out->length_m = polylineLength(out->path);
    if (config.simplify) {
      og::PathGeometric copy(*path);
      og::PathSimplifier simplifier(si);
      simplifier.shortcutPath(copy);
      for (std::size_t i = 0; i < copy.getStateCount(); ++i) {
        out->simplified_path.push_back(toPosition(copy.getState(i)));
      }
    } else {
      out->simplified_path = out->path;
    }
    out->simplified_length_m = polylineLength(out->simplified_path);
    out->reachable = true;
    return true;
  }
};

OmplLazyPrm::OmplLazyPrm(const LazyPrmConfig& config, PositionValidityFn validity)
    : config_(config), impl_(std::make_unique<Impl>(config, std::move(validity))) {
  impl_->build();
}

OmplLazyPrm::~OmplLazyPrm() = default;

MultiGoalResult OmplLazyPrm::planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                                         const PlanBudget& budget) {
  const auto t0 = Clock::now();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MultiGoalResult result;
  result.goals.resize(goals.size());
  for (GoalResult& g : result.goals) {
    g.length_m = kInf;
    g.simplified_length_m = kInf;
  }
  result.start_valid = impl_->free.isFree(start);
  if (result.start_valid) {
    bool first = true;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      if (!impl_->free.isFree(goals[i])) continue;  // unreachable without asking the planner
      const auto tg = Clock::now();
      const double goal_budget = first ? budget.first_goal_s : budget.per_goal_s;
      first = false;
      GoalResult& out = result.goals[i];
      if (!impl_->solveOne(impl_->free.project(start), impl_->free.project(goals[i]), goal_budget,
                           &out)) {
        out = GoalResult{};
        out.length_m = kInf;
        out.simplified_length_m = kInf;
      }
      out.solve_time_s = secondsSince(tg);
      out.budget_exhausted = !out.reachable && out.solve_time_s >= goal_budget;
    }
    impl_->planner->clearQuery();
  }
  result.total_time_s = secondsSince(t0);
  return result;
}

void OmplLazyPrm::setValidityChecker(PositionValidityFn validity) {
  impl_->free.setValidity(std::move(validity));
  impl_->clearRoadmap();
}

void OmplLazyPrm::setOtherRobots(std::vector<Vec3d> positions) {
  impl_->free.setOtherRobots(std::move(positions));
  impl_->clearRoadmap();
}

void OmplLazyPrm::markSpaceChanged() { impl_->clearRoadmap(); }

bool OmplLazyPrm::isFree(const Vec3d& p) const { return impl_->free.isFree(p); }

std::size_t OmplLazyPrm::roadmapVertexCount() const {
  ob::PlannerData data(impl_->si);
  impl_->planner->getPlannerData(data);
  return data.numVertices();
}

}  // namespace hobos::plan
