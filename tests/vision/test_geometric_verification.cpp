// Geometric verification: of matches where some follow one similarity transform and the rest
// are scattered, exactly the consistent ones are kept; too few consistent matches give none.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hobos/core/error.h"
#include "hobos/vision/geometric_verification.h"

namespace hobos::vision {
namespace {

struct Scene {
  ImageFeatures query, train;
  std::vector<FeatureMatch> matches;
  std::vector<bool> consistent;
};

// `inliers` query keys mapped by a rotation of 0.4 rad, scale 0.6 and a shift into the train
// image, then `outliers` matches to random train points.
Scene makeScene(int inliers, int outliers) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 600.0f);
  Scene s;
  const float c = 0.6f * std::cos(0.4f), si = 0.6f * std::sin(0.4f);
  for (int i = 0; i < inliers + outliers; ++i) {
    const float x = u(rng) / 2, y = u(rng) / 2;
    s.query.keypoints.push_back({x, y, 4.0f});
    const bool in = i < inliers;
    const float tx = in ? c * x - si * y + 200.0f : u(rng),
                ty = in ? si * x + c * y + 50.0f : u(rng);
    s.train.keypoints.push_back({tx, ty, 2.4f});
    s.matches.push_back({i, i, 1.0f, 2.0f});
    s.consistent.push_back(in);
  }
  return s;
}

TEST(GeometricVerification, KeepsExactlyTheMatchesOfOnePose) {
  const Scene s = makeScene(20, 30);
  const std::vector<FeatureMatch> kept = consistentMatches(s.query, s.train, s.matches);
  ASSERT_EQ(kept.size(), 20U);
  for (const FeatureMatch& m : kept) EXPECT_TRUE(s.consistent[std::size_t(m.query_index)]);
}

TEST(GeometricVerification, TooFewConsistentMatchesGiveNoneAndBadInputIsRefused) {
  const Scene s = makeScene(4, 30);  // below min_inliers = 6
  EXPECT_TRUE(consistentMatches(s.query, s.train, s.matches).empty());
  VerificationConfig bad;
  bad.min_inliers = 1;
  EXPECT_THROW((void)consistentMatches(s.query, s.train, s.matches, bad), InputError);
  std::vector<FeatureMatch> wrong = s.matches;
  wrong[0].train_index = 999;
  EXPECT_THROW((void)consistentMatches(s.query, s.train, wrong), InputError);
}

}  // namespace
}  // namespace hobos::vision
