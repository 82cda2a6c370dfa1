#include "hobos/vision/markov_localizer.h"

#include <cmath>

#include "hobos/core/error.h"

namespace hobos::vision {

bool MarkovLocalizerConfig::isValid(std::string* error) const {
  if (!(likelihood_floor >= 0.0 && likelihood_floor < 1.0)) {
    if (error) *error = "MarkovLocalizerConfig: likelihood_floor must be in [0, 1)";
    return false;
  }
  if (!(jump_probability >= 0.0 && jump_probability < 1.0)) {
    if (error) *error = "MarkovLocalizerConfig: jump_probability must be in [0, 1)";
    return false;
  }
  return true;
}

MarkovLocalizer::MarkovLocalizer(Eigen::MatrixXd transition, const MarkovLocalizerConfig& config)
    : transition_(std::move(transition)), config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw InputError(error);
  if (transition_.rows() == 0 || transition_.rows() != transition_.cols())
    throw InputError("MarkovLocalizer: the transition matrix must be square and not empty (" +
                     std::to_string(transition_.rows()) + " x " +
                     std::to_string(transition_.cols()) + ")");
  if (!transition_.allFinite() || transition_.minCoeff() < 0.0)
    throw InputError("MarkovLocalizer: the transition matrix must be finite and non-negative");
  for (Eigen::Index i = 0; i < transition_.rows(); ++i)
    if (!(transition_.row(i).sum() > 0.0))
      throw InputError("MarkovLocalizer: row " + std::to_string(i) +
                       " of the transition matrix is zero");
  reset();
}

void MarkovLocalizer::reset() {
  belief_ = Eigen::VectorXd::Constant(transition_.rows(), 1.0 / double(transition_.rows()));
}

LocationEstimate MarkovLocalizer::update(std::span<const int> location_correspondences) {
  const Eigen::Index n = belief_.size();
  if (Eigen::Index(location_correspondences.size()) != n)
    throw InputError("MarkovLocalizer::update: " + std::to_string(location_correspondences.size()) +
                     " correspondences for " + std::to_string(n) + " locations");
  double total = 0.0;
  for (const int c : location_correspondences) {
    if (c < 0) throw InputError("MarkovLocalizer::update: a negative correspondence count");
    total += double(c);
  }

  // Eq. (3): the prediction by the neighbourhood constraints, and the optional jump anywhere.
  Eigen::VectorXd prediction = transition_ * belief_;
  if (config_.jump_probability > 0.0)
    prediction = (1.0 - config_.jump_probability) * prediction / prediction.sum() +
                 Eigen::VectorXd::Constant(n, config_.jump_probability / double(n));
  LocationEstimate estimate;
  if (total == 0.0) {
    // No match at all: Eq. (2) is undefined, the observation says nothing; predict only.
    belief_ = prediction / prediction.sum();
    estimate.use = ObservationUse::kPredictionOnly;
  } else {
    // Eq. (2): the observation likelihood C(i) / sum_j C(j), with the optional floor.
    Eigen::VectorXd likelihood(n);
    for (Eigen::Index i = 0; i < n; ++i)
      likelihood(i) = (1.0 - config_.likelihood_floor) *
                          double(location_correspondences[std::size_t(i)]) / total +
                      config_.likelihood_floor / double(n);
    // Eq. (1): posterior ∝ likelihood x prediction.
    const Eigen::VectorXd posterior = likelihood.cwiseProduct(prediction);
    const double mass = posterior.sum();
    if (mass > 0.0) {
      belief_ = posterior / mass;
    } else {
      belief_ = likelihood / likelihood.sum();
      estimate.use = ObservationUse::kRestarted;
    }
  }
  Eigen::Index best = 0;
  estimate.probability = belief_.maxCoeff(&best);
  estimate.location = int(best);
  return estimate;
}

int naiveBestLocation(std::span<const int> location_correspondences) {
  int best = -1, best_count = 0;
  for (std::size_t i = 0; i < location_correspondences.size(); ++i)
    if (location_correspondences[i] > best_count) {
      best_count = location_correspondences[i];
      best = int(i);
    }
  return best;
}

}  // namespace hobos::vision
