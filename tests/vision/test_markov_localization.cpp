// Markov localization (HOBOS paper, Eqs. 1-4) on synthetic correspondence counts: the HMM
// against the naive best-view match through a long occlusion (the paper's Figs. 4 and 5), the
// cases the paper leaves open, and the transition matrix.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/vision/location_graph.h"
#include "hobos/vision/markov_localizer.h"
#include "hobos/vision/view_correspondences.h"

namespace hobos::vision {
namespace {

// The correspondences C(i) seen by a robot at `truth` on a chain of locations: its own
// location matches well, its neighbours partly, the rest by chance (0-3 keypoints).
std::vector<int> chainObservation(int truth, int location_count, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> chance(0, 3), own(35, 45), beside(10, 18);
  std::vector<int> C(static_cast<std::size_t>(location_count));
  for (int i = 0; i < location_count; ++i)
    C[std::size_t(i)] = i == truth                 ? own(rng)
                        : std::abs(i - truth) == 1 ? beside(rng)
                                                   : chance(rng);
  return C;
}

// Figs. 4 and 5: a robot drives along a chain of 12 locations, 6 frames in each. For 10 frames
// while it is in location 3 a chair hides its characteristic keypoints: its own location keeps
// 5-7 matches, its neighbours 1-3, and a distant location that looks alike (location 10)
// matches 20-24. The naive best-view match jumps to location 10 for the whole occlusion; the
// HMM stays in location 3, and both are right before and after.
struct OcclusionRun {
  int hmm_right = 0, naive_right = 0, occluded_frames = 0, naive_fooled = 0, hmm_fooled = 0;
};

OcclusionRun driveThroughTheOcclusion(const MarkovLocalizerConfig& config = {}) {
  constexpr int kLocations = 12, kFramesPerLocation = 6, kLookAlike = 10;
  std::mt19937_64 rng(42);
  MarkovLocalizer hmm(LocationGraph::chain(kLocations).transitionMatrix(), config);
  OcclusionRun run;
  auto& [hmm_right, naive_right, occluded_frames, naive_fooled, hmm_fooled] = run;
  int frame = 0;
  for (int truth = 0; truth < kLocations; ++truth)
    for (int k = 0; k < kFramesPerLocation; ++k, ++frame) {
      std::vector<int> C = chainObservation(truth, kLocations, rng);
      const bool occluded = truth >= 3 && occluded_frames < 10;
      if (occluded) {
        std::uniform_int_distribution<int> weak(5, 7), weaker(1, 3), alike(20, 24);
        C.assign(C.size(), 0);
        C[std::size_t(truth)] = weak(rng);
        C[std::size_t(truth - 1)] = weaker(rng);
        C[std::size_t(truth + 1)] = weaker(rng);
        C[kLookAlike] = alike(rng);
        ++occluded_frames;
      }
      const LocationEstimate estimate = hmm.update(C);
      const int naive = naiveBestLocation(C);
      EXPECT_EQ(estimate.use, ObservationUse::kFull);
      if (frame > 0) {  // the first frame starts from the uniform belief
        hmm_right += estimate.location == truth;
        naive_right += naive == truth;
      }
      if (occluded) {
        naive_fooled += naive == kLookAlike;
        hmm_fooled += estimate.location != truth;
      }
    }
  return run;
}

TEST(MarkovLocalizerTest, TheHmmStaysRightThroughAnOcclusionThatFoolsTheNaiveMatch) {
  const OcclusionRun run = driveThroughTheOcclusion();
  // The occlusion in location 3 lasts its 6 frames and 4 frames of location 4.
  EXPECT_EQ(run.occluded_frames, 10);
  EXPECT_EQ(run.naive_fooled, 10);
  EXPECT_EQ(run.hmm_fooled, 0);
  EXPECT_EQ(run.hmm_right, 12 * 6 - 1);
  EXPECT_EQ(run.naive_right, 12 * 6 - 1 - 10);
  // The price of a jump probability: the look-alike pulls the belief over, the sooner the
  // larger it is (a jump of 1e-4, 1e-3, 0.01, 0.1: fooled 0, 2, 5, 8 of the 10 frames).
  std::vector<int> fooled;
  for (const double jump : {1e-4, 1e-3, 0.01, 0.1}) {
    MarkovLocalizerConfig config;
    config.jump_probability = jump;
    fooled.push_back(driveThroughTheOcclusion(config).hmm_fooled);
  }
  EXPECT_EQ(fooled, (std::vector<int>{0, 2, 5, 8}));
}

// A full occlusion (nothing matches): the step is the prediction alone, so the belief spreads
// to the neighbours but the estimate stays where the robot was.
TEST(MarkovLocalizerTest, NoMatchAtAllIsAPredictionOnlyStep) {
  std::mt19937_64 rng(1);
  const LocationGraph graph = LocationGraph::chain(8);
  MarkovLocalizer hmm(graph.transitionMatrix());
  for (int k = 0; k < 5; ++k) (void)hmm.update(chainObservation(5, 8, rng));
  const Eigen::VectorXd before = hmm.belief();
  const std::vector<int> nothing(8, 0);
  EXPECT_EQ(naiveBestLocation(nothing), -1);
  const LocationEstimate blind = hmm.update(nothing);
  EXPECT_EQ(blind.use, ObservationUse::kPredictionOnly);
  EXPECT_EQ(blind.location, 5);
  const Eigen::VectorXd prediction = graph.transitionMatrix() * before;
  EXPECT_TRUE(hmm.belief().isApprox(prediction / prediction.sum(), 1e-12));
  EXPECT_NEAR(hmm.belief().sum(), 1.0, 1e-12);
  EXPECT_LT(hmm.belief()(5), before(5));  // it spread
  // A few blind frames in a row keep the estimate; a long blindness forgets it: A is
  // row-stochastic, so repeated prediction tends to the uniform belief.
  for (int k = 0; k < 2; ++k) EXPECT_EQ(hmm.update(nothing).location, 5);
  for (int k = 0; k < 400; ++k) (void)hmm.update(nothing);
  EXPECT_NEAR(hmm.belief().sum(), 1.0, 1e-12);
  EXPECT_LT(hmm.belief().maxCoeff() - hmm.belief().minCoeff(), 1e-3);
}

// Eqs. (1)-(3) by hand on three locations.
TEST(MarkovLocalizerTest, OneStepIsEquationsOneToThree) {
  const Eigen::MatrixXd A = LocationGraph::chain(3).transitionMatrix();
  MarkovLocalizer hmm(A);
  const std::vector<int> C{6, 3, 1};
  (void)hmm.update(C);
  const Eigen::Vector3d prior = A * Eigen::Vector3d::Constant(1.0 / 3.0);  // Eq. (3)
  const Eigen::Vector3d likelihood = Eigen::Vector3d(6, 3, 1) / 10.0;      // Eq. (2)
  const Eigen::Vector3d posterior = likelihood.cwiseProduct(prior);        // Eq. (1)
  EXPECT_TRUE(hmm.belief().isApprox(posterior / posterior.sum(), 1e-12));
}

// The observation matches only a location the prediction excludes (the robot was carried
// off): Eq. (1) is zero everywhere, and the belief restarts from the observation.
TEST(MarkovLocalizerTest, AnImpossibleObservationRestartsFromTheLikelihood) {
  MarkovLocalizer hmm(LocationGraph::chain(10).transitionMatrix());
  std::vector<int> at_zero(10, 0);
  at_zero[0] = 30;
  for (int k = 0; k < 3; ++k) (void)hmm.update(at_zero);
  EXPECT_EQ(hmm.belief()(8), 0.0);
  std::vector<int> at_eight(10, 0);
  at_eight[8] = 20;
  const LocationEstimate kidnapped = hmm.update(at_eight);
  EXPECT_EQ(kidnapped.use, ObservationUse::kRestarted);
  EXPECT_EQ(kidnapped.location, 8);
  EXPECT_DOUBLE_EQ(kidnapped.probability, 1.0);
  // With a likelihood floor, nothing reaches exactly 0 and the same observation is a full step.
  MarkovLocalizerConfig floored;
  floored.likelihood_floor = 0.01;
  MarkovLocalizer soft(LocationGraph::chain(10).transitionMatrix(), floored);
  for (int k = 0; k < 3; ++k) (void)soft.update(at_zero);
  EXPECT_GT(soft.belief()(8), 0.0);
  EXPECT_EQ(soft.update(at_eight).use, ObservationUse::kFull);
}

// A robot tracked along the chain's first locations is next seen far along it (a hunt's tour
// leaving the mapping run's order). By Eq. (3) the belief moves one neighbour per frame at most,
// towards locations that match by chance: it is not right once in the 16 frames after. With a
// jump probability of 1e-4, 1e-3 or 0.01 it is right from the fourth, third or third frame
// there (jump / 20 against the tracked location, times a likelihood ratio of about 40 / 1.5
// per frame).
TEST(MarkovLocalizerTest, AJumpProbabilityFindsARobotThatLeftTheChainsOrder) {
  constexpr int kLocations = 20, kFrames = 4;
  const std::vector<int> tour{0, 1, 2, 3, 14, 15, 16, 17};
  std::vector<int> first_right;  // frames after the jump
  for (const double jump : {0.0, 1e-4, 1e-3, 0.01}) {
    MarkovLocalizerConfig config;
    config.jump_probability = jump;
    MarkovLocalizer hmm(LocationGraph::chain(kLocations).transitionMatrix(), config);
    std::mt19937_64 rng(5);
    int frame = 0, right_before = 0, first_right_after = -1;
    for (const int truth : tour)
      for (int k = 0; k < kFrames; ++k, ++frame) {
        const bool right = hmm.update(chainObservation(truth, kLocations, rng)).location == truth;
        if (truth < 14) right_before += right && frame > 0;
        if (truth >= 14 && right && first_right_after < 0) first_right_after = frame - 16;
      }
    std::printf(
        "  jump probability %g: right in %d of the 15 frames before, first right %d "
        "frames after\n",
        config.jump_probability, right_before, first_right_after);
    EXPECT_EQ(right_before, 15);
    first_right.push_back(first_right_after);
  }
  EXPECT_EQ(first_right, (std::vector<int>{-1, 3, 2, 2}));
}

TEST(MarkovLocalizerTest, BadInputIsRefused) {
  EXPECT_THROW(MarkovLocalizer(Eigen::MatrixXd()), InputError);
  EXPECT_THROW(MarkovLocalizer(Eigen::MatrixXd::Ones(2, 3)), InputError);
  EXPECT_THROW(MarkovLocalizer(Eigen::MatrixXd::Zero(2, 2)), InputError);
  Eigen::MatrixXd negative = Eigen::MatrixXd::Identity(2, 2);
  negative(0, 1) = -0.5;
  EXPECT_THROW(MarkovLocalizer{negative}, InputError);
  MarkovLocalizerConfig bad;
  bad.likelihood_floor = 1.0;
  EXPECT_THROW(MarkovLocalizer(Eigen::MatrixXd::Identity(2, 2), bad), InputError);
  bad = {};
  bad.jump_probability = -0.1;
  EXPECT_THROW(MarkovLocalizer(Eigen::MatrixXd::Identity(2, 2), bad), InputError);
  MarkovLocalizer hmm(Eigen::MatrixXd::Identity(3, 3));
  EXPECT_THROW((void)hmm.update(std::vector<int>{1, 2}), InputError);
  EXPECT_THROW((void)hmm.update(std::vector<int>{1, -2, 0}), InputError);
}

// Eq. (4): 1 for neighbours and the diagonal, then normalized by rows.
TEST(LocationGraphTest, TransitionMatrixIsNeighboursNormalizedByRows) {
  LocationGraph graph = LocationGraph::chain(5);
  graph.link(0, 3);  // e.g. two locations whose views match across
  const Eigen::MatrixXd A = graph.transitionMatrix();
  ASSERT_EQ(A.rows(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(A.row(i).sum(), 1.0, 1e-12) << i;
    const int neighbours = int(graph.neighbours(i).size());
    for (int j = 0; j < 5; ++j) {
      const bool linked = i == j || graph.areNeighbours(i, j);
      EXPECT_DOUBLE_EQ(A(i, j), linked ? 1.0 / (neighbours + 1) : 0.0) << i << " " << j;
    }
  }
  EXPECT_EQ(graph.neighbours(0), (std::vector<int>{1, 3}));
  EXPECT_EQ(graph.neighbours(3), (std::vector<int>{0, 2, 4}));
  EXPECT_DOUBLE_EQ(A(1, 0), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(A(4, 3), 0.5);
  EXPECT_EQ(LocationGraph::chain(1).transitionMatrix(), Eigen::MatrixXd::Ones(1, 1));
}

// C(i) is the maximum over a location's views; the naive match is the best view overall.
TEST(ViewCorrespondencesTest, LocationCorrespondenceIsTheBestOfItsViews) {
  const std::vector<int> view_matches{3, 9, 4, 0, 12, 7};
  const std::vector<int> location_of_view{0, 0, 1, 1, 2, 2};
  const ViewMapCorrespondences c =
      correspondencesFromViewMatches(view_matches, location_of_view, 3);
  EXPECT_EQ(c.location_matches, (std::vector<int>{9, 4, 12}));
  EXPECT_EQ(c.best_view_of_location, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(c.best_view, 4);
  EXPECT_EQ(c.best_location, 2);
  EXPECT_EQ(naiveBestLocation(c.location_matches), 2);
  const ViewMapCorrespondences none =
      correspondencesFromViewMatches(std::vector<int>(6, 0), location_of_view, 3);
  EXPECT_FALSE(none.anyMatch());
  EXPECT_EQ(none.best_view_of_location, (std::vector<int>{-1, -1, -1}));
  EXPECT_THROW((void)correspondencesFromViewMatches(view_matches, location_of_view, 2), InputError);
  EXPECT_THROW((void)correspondencesFromViewMatches(std::vector<int>{1}, location_of_view, 3),
               InputError);
}

}  // namespace
}  // namespace hobos::vision
