#include "hobos/vision/location_graph.h"

#include <algorithm>
#include <cassert>

namespace hobos::vision {

LocationGraph::LocationGraph(int location_count)
    : neighbours_(std::size_t(std::max(location_count, 0))) {}

LocationGraph LocationGraph::chain(int location_count) {
  LocationGraph graph(location_count);
  for (int i = 0; i + 1 < location_count; ++i) graph.link(i, i + 1);
  return graph;
}

void LocationGraph::link(int a, int b) {
  assert(a != b && a >= 0 && b >= 0 && a < locationCount() && b < locationCount());
  auto insert = [](std::vector<int>& list, int value) {
    const auto it = std::lower_bound(list.begin(), list.end(), value);
    if (it == list.end() || *it != value) list.insert(it, value);
  };
  insert(neighbours_[std::size_t(a)], b);
  insert(neighbours_[std::size_t(b)], a);
}

bool LocationGraph::areNeighbours(int a, int b) const {
  const std::vector<int>& list = neighbours_[std::size_t(a)];
  return std::binary_search(list.begin(), list.end(), b);
}

Eigen::MatrixXd LocationGraph::transitionMatrix() const {
  const int n = locationCount();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    A(i, i) = 1.0;  // staying in a location
    for (const int j : neighbours_[std::size_t(i)]) A(i, j) = 1.0;
  }
  // Eq. (4): "the matrix A is normalized by rows".
  for (int i = 0; i < n; ++i) A.row(i) /= A.row(i).sum();
  return A;
}

}  // namespace hobos::vision
