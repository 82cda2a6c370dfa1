// B-spline smoothing never introduces a collision and does not lengthen the path; the
// pure-pursuit tracker follows a smoothed path in the simulator at 20 Hz and 0.4 m/s.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hobos/plan/bspline_smoother.h"
#include "hobos/plan/ompl_lazy_prm.h"
#include "hobos/plan/path_tracker.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::plan {
namespace {

struct Disc {
  double x, y, r;
};

// A polyline through a random disc field: a zig-zag whose vertices are free, made valid by
// construction (segments are checked densely; invalid random draws are redrawn).
struct RandomScene {
  std::vector<Disc> discs;
  std::vector<Vec3d> path;
  [[nodiscard]] bool free(const Vec3d& p) const {
    for (const Disc& d : discs) {
      if (std::hypot(p.x() - d.x, p.y() - d.y) < d.r) return false;
    }
    return true;
  }
  [[nodiscard]] bool segmentFree(const Vec3d& a, const Vec3d& b) const {
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.005)) + 1;
    for (int k = 0; k <= n; ++k) {
      if (!free(a + (static_cast<double>(k) / n) * (b - a))) return false;
    }
    return true;
  }
};

RandomScene makeScene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::uniform_real_distribution<double> ur(0.2, 0.8);
  RandomScene s;
  for (int i = 0; i < 25; ++i) s.discs.push_back({u(rng), u(rng), ur(rng)});
  Vec3d p(0.2, 0.2, 0.0);
  while (!s.free(p)) p = Vec3d(u(rng), u(rng), 0.0);
  s.path.push_back(p);
  int tries = 0;
  while (s.path.size() < 12 && tries++ < 5000) {
    const Vec3d q(u(rng), u(rng), 0.0);
    if ((q - s.path.back()).norm() < 0.5 || !s.free(q)) continue;
    if (s.segmentFree(s.path.back(), q)) s.path.push_back(q);
  }
  // Discs inscribed in the inside of some corners, nearly touching both segments: a curve
  // that cuts such a corner collides, so the repair is exercised.
  for (std::size_t i = 1; i + 1 < s.path.size(); i += 2) {
    const Vec3d a = (s.path[i - 1] - s.path[i]).normalized();
    const Vec3d b = (s.path[i + 1] - s.path[i]).normalized();
    const double half = 0.5 * std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    if (half < 0.2 || half > 1.3) continue;
    const double r = 0.25;
    const Vec3d c = s.path[i] + (r / std::sin(half) + 0.01) * (a + b).normalized();
    RandomScene with = s;
    with.discs.push_back({c.x(), c.y(), r});
    bool ok = true;
    for (std::size_t k = 1; k < with.path.size() && ok; ++k) {
      ok = with.segmentFree(with.path[k - 1], with.path[k]);
    }
    if (ok) s = with;
  }
  return s;
}

TEST(BSplineSmootherTest, NeverCollidesOverManySeeds) {
  const BSplineSmoother smoother;
  int smoothed = 0;
  double worst_ratio = 0.0;
  double sum_ratio = 0.0;
  int repairs = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    const RandomScene scene = makeScene(static_cast<unsigned>(seed));
    ASSERT_GE(scene.path.size(), 3U);
    const SmoothingResult r =
        smoother.smooth(scene.path, [&scene](const Vec3d& p) { return scene.free(p); });
    ASSERT_TRUE(r.all_samples_valid);
    EXPECT_LT((r.samples.front() - scene.path.front()).norm(), 1e-9);
    EXPECT_LT((r.samples.back() - scene.path.back()).norm(), 1e-9);
    // Denser than the smoother's own samples: the chords between samples are free too.
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      ASSERT_TRUE(scene.segmentFree(r.samples[i - 1], r.samples[i])) << "seed " << seed;
    }
    const double ratio = polylineLength(r.samples) / polylineLength(scene.path);
    worst_ratio = std::max(worst_ratio, ratio);
    sum_ratio += ratio;
    smoothed += r.smoothed ? 1 : 0;
    repairs += r.repairs;
    EXPECT_LE(ratio, 1.02) << "seed " << seed;
  }
  std::printf("  smoothed %d/%d, length ratio mean %.3f worst %.3f, %d corners pinned\n", smoothed,
              seeds, sum_ratio / seeds, worst_ratio, repairs);
  EXPECT_GE(smoothed, seeds * 9 / 10);
}

TEST(BSplineSmootherTest, SharpCornerAgainstAWallIsPinned) {
  // An L-shaped path hugging the inside of a block's corner: cutting the corner collides.
  const std::vector<Vec3d> path = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}};
  auto valid = [](const Vec3d& p) { return !(p.x() < 1.98 && p.y() > 0.02); };
  const SmoothingResult r = BSplineSmoother().smooth(path, valid);
  EXPECT_TRUE(r.all_samples_valid);
  EXPECT_GT(r.repairs, 0);
  for (const Vec3d& p : r.samples) EXPECT_TRUE(valid(p));
  // Degenerate inputs come back unchanged.
  EXPECT_EQ(BSplineSmoother().smooth({}, valid).samples.size(), 0U);
  EXPECT_EQ(BSplineSmoother().smooth({{1, 1, 0}, {3, 1, 0}}, valid).samples.size(), 2U);
  EXPECT_FALSE(BSplineSmoother().smooth(path, nullptr).smoothed);
}

TEST(PathTrackerTest, FollowsASmoothedPathInTheSimulator) {
  // A 6 m x 6 m room with a block in the middle; the path goes around it.
  sim::WorldMesh world = sim::boxMesh({-3, -3, 0}, {3, 3, 2.5}, "room", true);
  world.append(sim::boxMesh({-0.8, -0.8, 0}, {0.8, 0.8, 1.0}, "block"));
  const sim::RayCaster caster(world);
  auto valid = [](const Vec3d& p) {
    const bool in_room = std::abs(p.x()) < 2.6 && std::abs(p.y()) < 2.6;
    const bool in_block = std::abs(p.x()) < 1.2 && std::abs(p.y()) < 1.2;
    return in_room && !in_block;
  };
  const std::vector<Vec3d> path = {
      {-2.0, -2.0, 0}, {2.0, -2.0, 0}, {2.0, 2.0, 0}, {-2.0, 2.0, 0}, {-2.0, -0.5, 0}};
  const SmoothingResult smooth = BSplineSmoother().smooth(path, valid);
  ASSERT_TRUE(smooth.all_samples_valid);

  PathTracker tracker;
  tracker.setPath(smooth.samples);
  sim::DiffDriveRobot robot(sim::DiffDriveConfig{}, sim::Pose2d{-2.0, -2.0, 0.0});
  const double dt = 1.0 / tracker.config().rate_hz;
  double max_cross = 0.0;
  double max_speed = 0.0;
  int steps = 0;
  bool done = false;
  const double length = polylineLength(smooth.samples);
  const int max_steps = static_cast<int>(3.0 * length / 0.4 / dt);
  for (; steps < max_steps; ++steps) {
    const TrackingCommand cmd = tracker.update(robot.pose());
    if (cmd.done) {
      done = true;
      break;
    }
    max_cross = std::max(max_cross, cmd.cross_track_m);
    EXPECT_LE(std::abs(cmd.velocity.v_mps), 0.4 + 1e-9);
    EXPECT_LE(std::abs(cmd.velocity.w_rps), tracker.config().max_turn_rate_rps + 1e-9);
    const sim::StepResult step = robot.step(dt, cmd.velocity, caster);
    ASSERT_FALSE(step.collided) << "step " << steps;
    max_speed = std::max(max_speed, step.applied.v_mps);
  }
  const double t = steps * dt;
  std::printf("  path %.2f m in %.1f s (mean %.3f m/s), max cross-track %.3f m\n", length, t,
              length / t, max_cross);
  ASSERT_TRUE(done);
  EXPECT_LT(std::hypot(robot.pose().x_m - (-2.0), robot.pose().y_m - (-0.5)), 0.1);
  EXPECT_LT(max_cross, 0.1);
  EXPECT_GT(max_speed, 0.35);
  EXPECT_TRUE(tracker.done());
  EXPECT_TRUE(tracker.update(robot.pose()).done);
}

TEST(PathTrackerTest, TurnsInPlaceTowardsAPathBehind) {
  PathTracker tracker;
  tracker.setPath({{0, 0, 0}, {-2, 0, 0}});
  const TrackingCommand cmd = tracker.update(sim::Pose2d{0.0, 0.0, 0.0});
  EXPECT_FALSE(cmd.done);
  EXPECT_DOUBLE_EQ(cmd.velocity.v_mps, 0.0);
  EXPECT_GT(std::abs(cmd.velocity.w_rps), 0.0);
  PathTrackerConfig bad;
  bad.rate_hz = 0.0;
  EXPECT_FALSE(bad.isValid());
  EXPECT_THROW(PathTracker{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace hobos::plan
