#pragma once
// Markov localization over the view map's locations (HOBOS paper, "Hidden Markov Model",
// Eqs. 1-4, after Kosecka, Li & Yang 2005):
//   (1) P(L_t = l_i | o_1:t) ∝ p(o_t | L_t = l_i) P(L_t = l_i | o_1:t-1)
//   (2) p(o_t | L_t = l_i) = C(i) / sum_j C(j)
//   (3) P(L_t = l_i | o_1:t-1) = sum_j A(i, j) P(L_t-1 = l_j | o_1:t-1)
//   (4) A(i, j) = P(L_t = l_i | L_t-1 = l_j) (location_graph.h)
//
// Two cases the paper leaves open:
//  - No keypoint matched any location (all C = 0, e.g. the camera fully occluded): Eq. (2) is
//    0 / 0. The observation carries no information, so the step is the prediction (3) alone,
//    normalized.
//  - The observation matches only locations the prediction gives probability 0 (the robot was
//    carried off, or the belief was wrong): Eq. (1) is 0 everywhere. The belief restarts from
//    the observation likelihood (2).
// Not in the paper: likelihood_floor mixes a uniform term into Eq. (2), so one bad frame cannot
// set a location's probability to exactly 0. The default 0 is the paper's Eq. (2). And
// jump_probability mixes a uniform term into the prediction (3): a robot that leaves the
// mapping run's order (a scavenger hunt's tour does) is found again within a few frames,
// where by Eq. (3) alone the belief creeps one neighbour per frame towards it. The price: a
// long occlusion by a place that looks alike can pull the belief there. The default 0 is Eq. (3).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

namespace hobos::vision {

struct MarkovLocalizerConfig {
  // p(o | l_i) = (1 - f) C(i) / sum_j C(j) + f / N; 0 is Eq. (2).
  double likelihood_floor = 0.0;
  // P(L_t | L_t-1) = (1 - e) A + e / N, the prediction normalized first; 0 is Eq. (3).
  double jump_probability = 0.0;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

enum class ObservationUse : std::uint8_t {
  kFull,            // Eqs. (1)-(3)
  kPredictionOnly,  // all C = 0: Eq. (3) alone
  kRestarted,       // the posterior was 0 everywhere: restarted from Eq. (2)
};

struct LocationEstimate {
  int location = -1;         // the most probable location (ties: the lowest index)
  double probability = 0.0;  // its posterior
  ObservationUse use = ObservationUse::kFull;
};

class MarkovLocalizer {
 public:
  // transition: the matrix A of Eq. (4), square and non-negative with no zero row. The belief
  // starts uniform. Throws InputError otherwise or for an invalid config.
  explicit MarkovLocalizer(Eigen::MatrixXd transition, const MarkovLocalizerConfig& config = {});

  // One time step with the correspondences C(i) of the new observation (one per location,
  // non-negative; InputError otherwise).
  LocationEstimate update(std::span<const int> location_correspondences);

  [[nodiscard]] const Eigen::VectorXd& belief() const { return belief_; }
  [[nodiscard]] int locationCount() const { return int(belief_.size()); }
  void reset();  // back to the uniform belief

 private:
  Eigen::MatrixXd transition_;
  MarkovLocalizerConfig config_;
  Eigen::VectorXd belief_;
};

// The naive best-view match for comparison: the location of the view with the most matched
// keypoints, argmax_i C(i) (ties: the lowest index); -1 if nothing matched.
[[nodiscard]] int naiveBestLocation(std::span<const int> location_correspondences);

}  // namespace hobos::vision
