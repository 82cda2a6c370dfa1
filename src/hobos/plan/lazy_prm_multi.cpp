#include "hobos/plan/lazy_prm_multi.h"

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

bool finite(const Vec3d& p) { return p.allFinite(); }

}  // namespace

bool LazyPrmConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!finite(bounds_min_m) || !finite(bounds_max_m)) return fail("bounds must be finite");
  const int dims = use_3d ? 3 : 2;
  for (int i = 0; i < dims; ++i) {
    if (!(bounds_max_m[i] > bounds_min_m[i])) return fail("bounds_max must exceed bounds_min");
  }
  if (!std::isfinite(plane_height_m)) return fail("plane_height_m must be finite");
  if (!(check_resolution_m > 0.0) || !std::isfinite(check_resolution_m)) {
    return fail("check_resolution_m must be positive");
  }
  if (!(robot_obstacle_radius_m >= 0.0) || !std::isfinite(robot_obstacle_radius_m)) {
    return fail("robot_obstacle_radius_m must be non-negative");
  }
  if (max_roadmap_vertices < 10) return fail("max_roadmap_vertices must be at least 10");
  if (!(goal_tolerance_m > 0.0) || !std::isfinite(goal_tolerance_m)) {
    return fail("goal_tolerance_m must be positive");
  }
  return true;
}

double polylineLength(const std::vector<Vec3d>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

struct LazyPrmMulti::Impl {
  LazyPrmConfig config;
  PositionValidityFn validity;
  std::vector<Vec3d> robots;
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

  [[nodiscard]] Vec3d project(const Vec3d& p) const {
    return config.use_3d ? p : Vec3d(p.x(), p.y(), config.plane_height_m);
  }

  [[nodiscard]] bool isFree(const Vec3d& raw) const {
    if (!finite(raw)) return false;
    const Vec3d p = project(raw);
    const int dims = config.use_3d ? 3 : 2;
    for (int i = 0; i < dims; ++i) {
      if (p[i] < config.bounds_min_m[i] || p[i] > config.bounds_max_m[i]) return false;
    }
    const double r2 = config.robot_obstacle_radius_m * config.robot_obstacle_radius_m;
    for (const Vec3d& robot : robots) {
      const Vec3d d = p - project(robot);
      if (d.squaredNorm() < r2) return false;
    }
    return validity(p);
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
        [this](const ob::State* state) { return isFree(toPosition(state)); });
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

LazyPrmMulti::LazyPrmMulti(const LazyPrmConfig& config, PositionValidityFn validity)
    : config_(config), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument("LazyPrmConfig: " + error);
  if (!validity) throw std::invalid_argument("LazyPrmMulti: empty validity function");
  impl_->config = config;
  impl_->validity = std::move(validity);
  impl_->build();
}

LazyPrmMulti::~LazyPrmMulti() = default;
LazyPrmMulti::LazyPrmMulti(LazyPrmMulti&&) noexcept = default;
LazyPrmMulti& LazyPrmMulti::operator=(LazyPrmMulti&&) noexcept = default;

MultiGoalResult LazyPrmMulti::planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                                          const PlanBudget& budget) {
  const auto t0 = Clock::now();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MultiGoalResult result;
  result.goals.resize(goals.size());
  for (GoalResult& g : result.goals) {
    g.length_m = kInf;
    g.simplified_length_m = kInf;
  }
  result.start_valid = impl_->isFree(start);
  if (result.start_valid) {
    bool first = true;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      if (!impl_->isFree(goals[i])) continue;  // unreachable without asking the planner
      const auto tg = Clock::now();
      const double goal_budget = first ? budget.first_goal_s : budget.per_goal_s;
      first = false;
      GoalResult& out = result.goals[i];
      if (!impl_->solveOne(impl_->project(start), impl_->project(goals[i]), goal_budget, &out)) {
        out = GoalResult{};
        out.length_m = kInf;
        out.simplified_length_m = kInf;
      }
      out.solve_time_s = secondsSince(tg);
    }
    impl_->planner->clearQuery();
  }
  result.total_time_s = secondsSince(t0);
  return result;
}

void LazyPrmMulti::setValidityChecker(PositionValidityFn validity) {
  if (!validity) throw std::invalid_argument("LazyPrmMulti: empty validity function");
  impl_->validity = std::move(validity);
  impl_->clearRoadmap();
}

void LazyPrmMulti::setOtherRobots(std::vector<Vec3d> positions) {
  impl_->robots = std::move(positions);
  impl_->clearRoadmap();
}

void LazyPrmMulti::markSpaceChanged() { impl_->clearRoadmap(); }

bool LazyPrmMulti::isFree(const Vec3d& p) const { return impl_->isFree(p); }

std::size_t LazyPrmMulti::roadmapVertexCount() const {
  ob::PlannerData data(impl_->si);
  impl_->planner->getPlannerData(data);
  return data.numVertices();
}

}  // namespace hobos::plan
