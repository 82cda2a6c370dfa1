#include "hobos/plan/lazy_prm_star.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <unordered_map>

namespace hobos::plan {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr signed char kInvalid = -1, kUnchecked = 0, kValid = 1;
constexpr int kFromStart = -1, kNoParent = -2;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Clock::time_point after(Clock::time_point t0, double seconds) {
  return t0 + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(std::max(seconds, 0.0)));
}

// Points in cubes of side `cell` (a radius search visits the 3^d cubes around a point).
class PointBuckets {
 public:
  void build(const std::vector<Vec3d>& points, double cell) {
    cell_ = cell;
    buckets_.clear();
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      buckets_[key(cubeOf(points[static_cast<std::size_t>(i)]))].push_back(i);
    }
  }
  // Indices of the points within `radius` of p, nearest first, at most k.
  [[nodiscard]] std::vector<std::pair<double, int>> nearest(const std::vector<Vec3d>& points,
                                                            const Vec3d& p, double radius,
                                                            int k) const {
    std::vector<std::pair<double, int>> found;
    const Vec3i c = cubeOf(p);
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const auto it = buckets_.find(key(c + Vec3i(dx, dy, dz)));
          if (it == buckets_.end()) continue;
          for (const int i : it->second) {
            const double d = (points[static_cast<std::size_t>(i)] - p).norm();
            if (d <= radius) found.emplace_back(d, i);
          }
        }
    const auto count = std::min<std::size_t>(found.size(), static_cast<std::size_t>(k));
    std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(count),
                      found.end());
    found.resize(count);
    return found;
  }

 private:
  [[nodiscard]] Vec3i cubeOf(const Vec3d& p) const {
    return (p / cell_).array().floor().cast<int>().matrix();
  }
  static std::int64_t key(const Vec3i& c) {
    return (std::int64_t{c.x()} & 0x1FFFFF) | ((std::int64_t{c.y()} & 0x1FFFFF) << 21) |
           ((std::int64_t{c.z()} & 0x1FFFFF) << 42);
  }
  double cell_ = 1.0;
  std::unordered_map<std::int64_t, std::vector<int>> buckets_;
};

}  // namespace

struct LazyPrmStar::Impl {
  struct Arc {
    int to;
    int edge;
    double length_m;
  };
  // A candidate for closing milestone `to`: reached over `edge` from `from` at cost g.
  struct Entry {
    double g;
    int to;
    int from;  // kFromStart: the arc from the start, checked when popped
    int edge;
    bool operator>(const Entry& o) const { return g > o.g; }
  };

  Impl(const LazyPrmConfig& c, PositionValidityFn validity)
      : config(c), free(c, std::move(validity)), rng(c.seed) {}

  LazyPrmConfig config;
  FreeSpace free;
  std::mt19937_64 rng;
  // Every sample drawn, valid or not, so a change of space can re-check them.
  std::vector<Vec3d> samples;
  std::vector<signed char> sample_validity;
  bool dirty = true;  // samples not (re-)checked, or the roadmap not built from them
  // The roadmap.
  Roadmap map;
  std::vector<std::vector<Arc>> arcs;
  PointBuckets buckets;
  // The search from the current start.
  bool searching = false;
  Vec3d start = Vec3d::Zero();
  std::vector<double> dist;
  std::vector<int> parent;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;

  [[nodiscard]] int dims() const { return free.dimensions(); }
  [[nodiscard]] int maxSamples() const { return 50 * config.max_roadmap_vertices; }

  Vec3d drawSample() {
    Vec3d p;
    for (int i = 0; i < 3; ++i) {
      std::uniform_real_distribution<double> u(config.bounds_min_m[i], config.bounds_max_m[i]);
      p[i] = u(rng);
    }
    return free.project(p);
  }

  // Re-checks the samples, draws more until there are max_roadmap_vertices valid ones (or
  // the deadline), and joins the first that many valid samples into the roadmap.
  void build(Clock::time_point deadline) {
    int valid = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      sample_validity[i] = free.isFree(samples[i]) ? kValid : kInvalid;
      valid += sample_validity[i] == kValid;
    }
    while (valid < config.max_roadmap_vertices && static_cast<int>(samples.size()) < maxSamples()) {
      if ((samples.size() & 63U) == 0 && Clock::now() >= deadline) break;
      samples.push_back(drawSample());
      sample_validity.push_back(free.isFree(samples.back()) ? kValid : kInvalid);
      valid += sample_validity.back() == kValid;
    }
    map = Roadmap{};
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (sample_validity[i] != kValid) continue;
      if (static_cast<int>(map.milestones.size()) >= config.max_roadmap_vertices) break;
      map.milestones.push_back(samples[i]);
    }
    connect();
    dirty = valid < config.max_roadmap_vertices && static_cast<int>(samples.size()) < maxSamples();
    searching = false;
  }

  // PRM*: k = e (1 + 1/d) ln n nearest within r = gamma (ln n / n)^(1/d), where gamma is
  // 1.1 times Karaman and Frazzoli's bound 2 (1 + 1/d)^(1/d) (mu_free / zeta_d)^(1/d).
  void connect() {
    const auto n = static_cast<double>(map.milestones.size());
    arcs.assign(map.milestones.size(), {});
    if (n < 2) return;
    const double d = dims();
    double box = 1.0;
    for (int i = 0; i < dims(); ++i) box *= config.bounds_max_m[i] - config.bounds_min_m[i];
    const double valid_fraction =
        static_cast<double>(std::count(sample_validity.begin(), sample_validity.end(), kValid)) /
        static_cast<double>(samples.size());
    const double zeta = dims() == 2 ? std::numbers::pi : 4.0 / 3.0 * std::numbers::pi;
    const double gamma = 1.1 * 2.0 * std::pow(1.0 + 1.0 / d, 1.0 / d) *
                         std::pow(box * valid_fraction / zeta, 1.0 / d);
    map.connection_radius_m = gamma * std::pow(std::log(n) / n, 1.0 / d);
    map.neighbours_k = static_cast<int>(std::ceil(std::numbers::e * (1.0 + 1.0 / d) * std::log(n)));
    buckets.build(map.milestones, map.connection_radius_m);
    std::unordered_map<std::int64_t, int> edge_of;  // (low, high) -> edge
    for (int a = 0; a < static_cast<int>(map.milestones.size()); ++a) {
      for (const auto& [length, b] :
           buckets.nearest(map.milestones, map.milestones[static_cast<std::size_t>(a)],
                           map.connection_radius_m, map.neighbours_k + 1)) {
        if (b == a) continue;
        const std::int64_t key = (std::int64_t{std::min(a, b)} << 32) | std::max(a, b);
        if (!edge_of.emplace(key, static_cast<int>(map.edges.size())).second) continue;
        const int e = static_cast<int>(map.edges.size());
        map.edges.emplace_back(std::min(a, b), std::max(a, b));
        arcs[static_cast<std::size_t>(a)].push_back({b, e, length});
        arcs[static_cast<std::size_t>(b)].push_back({a, e, length});
      }
    }
    map.edge_validity.assign(map.edges.size(), kUnchecked);
  }

  // Milestones a start or goal joins: the k nearest within 2r.
  [[nodiscard]] std::vector<std::pair<double, int>> attachments(const Vec3d& p) const {
    if (map.milestones.empty()) return {};
    return buckets.nearest(map.milestones, p, 2.0 * map.connection_radius_m,
                           std::max(map.neighbours_k, 1));
  }

  void beginSearch(const Vec3d& s) {
    start = s;
    searching = true;
    dist.assign(map.milestones.size(), kInf);
    parent.assign(map.milestones.size(), kNoParent);
    open = {};
    for (const auto& [length, v] : attachments(s)) open.push({length, v, kFromStart, -1});
  }

  [[nodiscard]] bool closed(int v) const {
    return parent[static_cast<std::size_t>(v)] != kNoParent;
  }

  // Pops entries until one closes a milestone (returned) or the open list is empty (-1).
  int closeNext() {
    while (!open.empty()) {
      const Entry e = open.top();
      open.pop();
      if (closed(e.to)) continue;
      const Vec3d& to = map.milestones[static_cast<std::size_t>(e.to)];
      if (e.from == kFromStart) {
        if (!free.isMotionFree(start, to)) continue;
      } else {
        signed char& validity = map.edge_validity[static_cast<std::size_t>(e.edge)];
        if (validity == kUnchecked) {
          validity = free.isMotionFree(map.milestones[static_cast<std::size_t>(e.from)], to)
                         ? kValid
                         : kInvalid;
        }
        if (validity == kInvalid) continue;
      }
      dist[static_cast<std::size_t>(e.to)] = e.g;
      parent[static_cast<std::size_t>(e.to)] = e.from;
      for (const Arc& arc : arcs[static_cast<std::size_t>(e.to)]) {
        if (closed(arc.to) || map.edge_validity[static_cast<std::size_t>(arc.edge)] == kInvalid)
          continue;
        open.push({e.g + arc.length_m, arc.to, e.to, arc.edge});
      }
      return e.to;
    }
    return -1;
  }

  // The shortest roadmap path from the start to `goal` through its attachments, searching
  // no longer than the deadline.
  void planGoal(const Vec3d& goal, Clock::time_point deadline, GoalResult* out) {
    struct Candidate {
      double length_m;
      int v;
      bool tried = false;
    };
    std::vector<Candidate> candidates;
    for (const auto& [length, v] : attachments(goal)) candidates.push_back({length, v});
    double best = kInf;
    int best_v = kNoParent;
    const double direct = (goal - start).norm();
    if (direct <= 2.0 * map.connection_radius_m && free.isMotionFree(start, goal)) {
      best = direct;
      best_v = kFromStart;
    }
    // Tries the goal arcs of closed candidates, cheapest total first, that can still win.
    const auto tryClosed = [&] {
      std::vector<Candidate*> ready;
      for (Candidate& c : candidates)
        if (!c.tried && closed(c.v)) ready.push_back(&c);
      std::sort(ready.begin(), ready.end(), [&](const Candidate* a, const Candidate* b) {
        return dist[static_cast<std::size_t>(a->v)] + a->length_m <
               dist[static_cast<std::size_t>(b->v)] + b->length_m;
      });
      for (Candidate* c : ready) {
        c->tried = true;
        const double total = dist[static_cast<std::size_t>(c->v)] + c->length_m;
        if (total >= best) continue;
        if (free.isMotionFree(map.milestones[static_cast<std::size_t>(c->v)], goal)) {
          best = total;
          best_v = c->v;
        }
      }
    };
    tryClosed();
    while (!open.empty()) {
      // An open candidate costs at least the open list's lowest key plus its goal arc.
      double bound = kInf;
      for (const Candidate& c : candidates)
        if (!closed(c.v)) bound = std::min(bound, open.top().g + c.length_m);
      if (bound >= best) break;
      if (Clock::now() >= deadline) {
        out->budget_exhausted = true;
        break;
      }
      const int v = closeNext();
      if (v < 0) break;
      if (std::any_of(candidates.begin(), candidates.end(),
                      [v](const Candidate& c) { return c.v == v; }))
        tryClosed();
    }
    if (best_v == kNoParent) return;
    out->reachable = true;
    out->budget_exhausted = false;
    out->path = {goal};
    for (int v = best_v; v != kFromStart; v = parent[static_cast<std::size_t>(v)]) {
      out->path.push_back(map.milestones[static_cast<std::size_t>(v)]);
    }
    out->path.push_back(start);
    std::reverse(out->path.begin(), out->path.end());
    out->length_m = polylineLength(out->path);
  }

  [[nodiscard]] std::vector<Vec3d> shortcut(const std::vector<Vec3d>& path,
                                            Clock::time_point deadline) const {
    if (path.size() < 3) return path;
    std::vector<Vec3d> out = {path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
      std::size_t next = i + 1;
      if (Clock::now() < deadline) {
        for (std::size_t j = path.size() - 1; j > i + 1; --j) {
          if (free.isMotionFree(path[i], path[j])) {
            next = j;
            break;
          }
        }
      }
      out.push_back(path[next]);
      i = next;
    }
    return out;
  }
};

LazyPrmStar::LazyPrmStar(const LazyPrmConfig& config, PositionValidityFn validity)
    : config_(config), impl_(std::make_unique<Impl>(config, std::move(validity))) {}

LazyPrmStar::~LazyPrmStar() = default;

MultiGoalResult LazyPrmStar::planToGoals(const Vec3d& start, const std::vector<Vec3d>& goals,
                                         const PlanBudget& budget) {
  const auto t0 = Clock::now();
  MultiGoalResult result;
  result.goals.resize(goals.size());
  for (GoalResult& g : result.goals) g.length_m = g.simplified_length_m = kInf;
  result.start_valid = impl_->free.isFree(start);
  if (!result.start_valid) return result;
  const auto first_deadline = after(t0, budget.first_goal_s);
  if (impl_->dirty) impl_->build(first_deadline);
  const Vec3d s = impl_->free.project(start);
  if (!impl_->searching || impl_->start != s) impl_->beginSearch(s);
  bool first = true;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (!impl_->free.isFree(goals[i])) continue;  // unreachable without searching
    // The first goal's time includes growing the roadmap, as in OMPL's planner.
    const auto tg = first ? t0 : Clock::now();
    const auto deadline = first ? first_deadline : after(tg, budget.per_goal_s);
    first = false;
    GoalResult& out = result.goals[i];
    impl_->planGoal(impl_->free.project(goals[i]), deadline, &out);
    if (out.reachable) {
      out.simplified_path = config_.simplify ? impl_->shortcut(out.path, deadline) : out.path;
      out.simplified_length_m = polylineLength(out.simplified_path);
    }
    out.solve_time_s = secondsSince(tg);
  }
  result.total_time_s = secondsSince(t0);
  return result;
}

void LazyPrmStar::setValidityChecker(PositionValidityFn validity) {
  impl_->free.setValidity(std::move(validity));
  markSpaceChanged();
}

void LazyPrmStar::setOtherRobots(std::vector<Vec3d> positions) {
  impl_->free.setOtherRobots(std::move(positions));
  markSpaceChanged();
}

void LazyPrmStar::markSpaceChanged() {
  impl_->dirty = true;
  impl_->searching = false;
}

bool LazyPrmStar::isFree(const Vec3d& p_world) const { return impl_->free.isFree(p_world); }

std::vector<Vec3d> LazyPrmStar::shortcut(const std::vector<Vec3d>& path) const {
  return impl_->shortcut(path, Clock::time_point::max());
}

Roadmap LazyPrmStar::roadmap() const { return impl_->map; }

std::size_t LazyPrmStar::roadmapVertexCount() const { return impl_->map.milestones.size(); }

}  // namespace hobos::plan
