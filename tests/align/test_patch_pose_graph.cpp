// The pose graph over patches (patch_pose_graph.h) against ground truth: a square loop driven
// with drifting odometry, closed by one revisit.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hobos/align/patch_pose_graph.h"

namespace hobos::align {
namespace {

Transform planar(double x, double y, double yaw_rad) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  T.translation() = Vec3d(x, y, 0.0);
  return T;
}

// A 10 m square driven counter-clockwise from (0, 0), a patch every 2.5 m, back to the start:
// 17 poses, the last where the first was.
std::vector<Transform> squareLoop() {
  std::vector<Transform> out;
  Transform T = Transform::Identity();
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 4; ++k) {
      out.push_back(T);
      T = T * planar(2.5, 0.0, 0.0);
    }
    T = T * planar(0.0, 0.0, M_PI / 2);
  }
  out.push_back(T);
  return out;
}

// Odometry with a 2% scale error and 0.6 degree of heading error per step.
std::vector<Transform> drifted(const std::vector<Transform>& truth) {
  std::vector<Transform> out = {truth.front()};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    Transform step = truth[i - 1].inverse() * truth[i];
    step.translation() *= 1.02;
    out.push_back(out.back() * step * planar(0.0, 0.0, 0.0105));
  }
  return out;
}

PatchKey key(std::size_t i) { return {2, PatchId(i)}; }

PatchPoseGraph graphOf(const std::vector<Transform>& raw, const std::vector<Transform>& initial,
                       PatchPoseGraphConfig config = {}) {
  PatchPoseGraph graph(config);
  for (std::size_t i = 0; i < raw.size(); ++i) graph.addPatch(key(i), raw[i], initial[i]);
  return graph;
}

double distance(const Transform& a, const Transform& b) {
  return (a.translation() - b.translation()).norm();
}

TEST(PatchPoseGraphTest, ARevisitSpreadsTheLoopsDriftOverIt) {
  const std::vector<Transform> truth = squareLoop();
  const std::vector<Transform> raw = drifted(truth);
  PatchPoseGraph graph = graphOf(raw, raw);
  ASSERT_GT(distance(raw.back(), truth.back()), 1.0);  // the loop ends more than 1 m off
  double raw_error = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i) raw_error += distance(raw[i], truth[i]);

  // ICP found the last patch where the first is.
  graph.addRevisit(key(0), key(truth.size() - 1), truth.front().inverse() * truth.back());
  const PoseGraphSolve solve = graph.optimize();
  ASSERT_TRUE(solve.solved);
  EXPECT_LT(solve.final_cost, 0.05 * solve.initial_cost);

  // The heading drift is gone; what remains is the scale error, which a loop cannot see (a
  // square 2% larger closes too): 5 cm a step, at most 0.25 m at the far corner.
  double error = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double e = distance(graph.node(key(i)).T_world_patch, truth[i]);
    error += e;
    largest = std::max(largest, e);
  }
  EXPECT_LT(distance(graph.node(key(truth.size() - 1)).T_world_patch, truth.back()), 0.05);
  EXPECT_LT(largest, 0.3);
  EXPECT_LT(error, 0.4 * raw_error);  // every patch of the loop moves, not just the last
  EXPECT_EQ(graph.node(key(0)).T_world_patch.matrix(), raw[0].matrix());  // held fixed
  // The corrections move what was estimated in a patch with it.
  const Transform C = graph.correctionOf(key(8));
  EXPECT_TRUE((C * raw[8]).isApprox(graph.node(key(8)).T_world_patch, 1e-12));
}

TEST(PatchPoseGraphTest, ConsistentMeasurementsKeepTheTruth) {
  const std::vector<Transform> truth = squareLoop();
  PatchPoseGraph graph = graphOf(truth, truth);
  graph.addRevisit(key(0), key(truth.size() - 1), truth.front().inverse() * truth.back());
  graph.addRevisit(key(3), key(5), truth[3].inverse() * truth[5]);
  ASSERT_TRUE(graph.optimize().solved);
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_LT(distance(graph.node(key(i)).T_world_patch, truth[i]), 1e-6) << i;
}

TEST(PatchPoseGraphTest, TheRobustLossLimitsAWrongMatch) {
  // Exact odometry; the last three patches matched where they are, and a fourth "revisit"
  // that puts patch 13 0.8 m from where it is (a repeated structure matched to the wrong copy).
  const std::vector<Transform> truth = squareLoop();
  const std::size_t n = truth.size();
  auto largestMove = [&](double robust_scale) {
    PatchPoseGraphConfig config;
    config.match_robust_scale = robust_scale;
    PatchPoseGraph graph = graphOf(truth, truth, config);
    for (std::size_t k = 0; k < 3; ++k)
      graph.addRevisit(key(k), key(n - 1 - k), truth[k].inverse() * truth[n - 1 - k]);
    graph.addRevisit(key(3), key(n - 4), truth[3].inverse() * planar(0.8, 0.3, 0.0) * truth[n - 4]);
    EXPECT_TRUE(graph.optimize().solved);
    double largest = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      largest = std::max(largest, distance(graph.node(key(i)).T_world_patch, truth[i]));
    return largest;
  };
  const double plain = largestMove(0.0), robust = largestMove(3.0);
  EXPECT_GT(plain, 0.2);
  EXPECT_LT(robust, 0.6 * plain);  // 0.17 against 0.35 m: odometry is loose, it still bends
}

TEST(PatchPoseGraphTest, AnAnchorPullsThePatchInTheRatioOfTheVariances) {
  const PatchPoseGraphConfig config{.match_robust_scale = 0.0};
  PatchPoseGraph graph(config);
  graph.addPatch(key(0), planar(0, 0, 0), planar(0, 0, 0));
  graph.addPatch(key(1), planar(2, 0, 0), planar(2, 0, 0));
  const Transform T_world_anchor = planar(2.2, -0.1, 0.01);
  graph.addAnchor(key(1), T_world_anchor);
  ASSERT_TRUE(graph.optimize().solved);
  // Between odometry and the anchor, in the ratio of their variances (the translations'
  // residuals are linear in them here). The anchor's sigma holds the other robot's error.
  const double sigma_odometry_m = config.odometry_sigma_m + config.odometry_sigma_per_m * 2.0;
  const double sigma_match_m = std::hypot(config.match_sigma_m, config.anchor_extra_sigma_m);
  const double share = sigma_odometry_m * sigma_odometry_m /
                       (sigma_odometry_m * sigma_odometry_m + sigma_match_m * sigma_match_m);
  const Vec3d expected = Vec3d(2, 0, 0) + share * Vec3d(0.2, -0.1, 0.0);
  EXPECT_LT((graph.node(key(1)).T_world_patch.translation() - expected).norm(), 0.005);
}

TEST(PatchPoseGraphTest, ChangingTheFrameCommutesWithSolving) {
  const std::vector<Transform> truth = squareLoop();
  const std::vector<Transform> raw = drifted(truth);
  const Transform T_new_old = planar(5.0, -3.0, 1.2);
  PatchPoseGraph before = graphOf(raw, raw), after = graphOf(raw, raw);
  for (PatchPoseGraph* g : {&before, &after}) {
    g->addRevisit(key(0), key(truth.size() - 1), Transform::Identity());
    g->addAnchor(key(6), truth[6]);
  }
  ASSERT_TRUE(before.optimize().solved);
  before.changeFrame(T_new_old);
  after.changeFrame(T_new_old);
  ASSERT_TRUE(after.optimize().solved);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT(distance(before.node(key(i)).T_world_patch, after.node(key(i)).T_world_patch), 1e-5);
    EXPECT_TRUE(before.correctionOf(key(i)).isApprox(after.correctionOf(key(i)), 1e-5));
  }
}

TEST(PatchPoseGraphTest, BadUseIsRejected) {
  PatchPoseGraphConfig config;
  std::string error;
  EXPECT_TRUE(config.isValid(&error)) << error;
  config.match_sigma_m = 0.0;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("match"), std::string::npos);
  EXPECT_THROW(PatchPoseGraph{config}, std::invalid_argument);

  PatchPoseGraph graph;
  graph.addPatch(key(0), Transform::Identity(), Transform::Identity());
  EXPECT_THROW(graph.addPatch(key(0), Transform::Identity(), Transform::Identity()),
               std::invalid_argument);
  EXPECT_THROW(graph.addRevisit(key(0), key(7), Transform::Identity()), std::invalid_argument);
  EXPECT_THROW(graph.addAnchor(key(7), Transform::Identity()), std::invalid_argument);
  EXPECT_THROW((void)graph.node(key(7)), std::invalid_argument);
  EXPECT_FALSE(graph.optimize().solved);  // one node: nothing to solve

  // A measurement that is not a number leaves every pose as it was.
  graph.addPatch(key(1), planar(1, 0, 0), planar(1, 0, 0));
  Transform nan = Transform::Identity();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  graph.addAnchor(key(1), nan);
  EXPECT_FALSE(graph.optimize().solved);
  EXPECT_EQ(graph.node(key(1)).T_world_patch.matrix(), planar(1, 0, 0).matrix());
}

}  // namespace
}  // namespace hobos::align
