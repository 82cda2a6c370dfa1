#pragma once
// Which locations neighbour each other, and the HMM's transition matrix built from it
// (HOBOS paper, "Hidden Markov Model", Eq. 4):
//   A(i, j) = P(L_t = l_i | L_{t-1} = l_j),
// "set to 1 if two locations are neighbors of each other. After construction, the matrix A is
// normalized by rows." A location is its own neighbour (the robot may stay).
//
// Normalizing by rows (as the paper says) makes row i sum to 1, so Eq. (3)'s prediction for
// l_i is the mean of the previous belief over l_i's neighbours; a conditional probability in
// the paper's index order would need its columns to sum to 1. The two differ only where
// locations have different numbers of neighbours, and the posterior is normalized either way.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hobos::vision {

class LocationGraph {
 public:
  LocationGraph() = default;
  // location_count locations, none linked yet (each is still its own neighbour).
  explicit LocationGraph(int location_count);
  // Consecutive locations of a mapping run linked: 0-1, 1-2, ...
  [[nodiscard]] static LocationGraph chain(int location_count);

  // Links a and b both ways (a != b, both in range; asserted).
  void link(int a, int b);
  [[nodiscard]] bool areNeighbours(int a, int b) const;

  [[nodiscard]] int locationCount() const { return int(neighbours_.size()); }
  // The locations linked to `location`, ascending, without itself.
  [[nodiscard]] const std::vector<int>& neighbours(int location) const {
    return neighbours_[std::size_t(location)];
  }

  // Eq. (4): 1 for neighbours and on the diagonal, then each row divided by its sum.
  [[nodiscard]] Eigen::MatrixXd transitionMatrix() const;

 private:
  std::vector<std::vector<int>> neighbours_;
};

}  // namespace hobos::vision
