#pragma once
// The Potts model's conditional at one square (HOBOS paper, Eq. 8), shared by the centralized
// sampler (potts_equalizer.h) and the distributed one (distributed_potts.h):
//   p(x_i = l | neighbours) ∝ exp(beta * #{x_j in N(x_i) : x_j = l}),
// over the labels present among the square's free 4-neighbours.

#include <array>
#include <cmath>

#include "hobos/deploy/floor_plan.h"

namespace hobos::deploy {

// The histogram of the labels in N(i); `border`: some neighbour's label is not `own`.
struct NeighbourLabels {
  std::array<int, 4> labels{};
  std::array<int, 4> counts{};
  int entries = 0;
  bool border = false;
};

// `label_of(square)`: a square's label, negative for none.
template <typename LabelOf>
[[nodiscard]] NeighbourLabels neighbourLabels(const FloorPlan& plan, int square, int own,
                                              LabelOf&& label_of) {
  NeighbourLabels h;
  plan.forEachFreeNeighbour(square, [&](int n) {
    const int l = label_of(n);
    if (l < 0) return;
    h.border = h.border || l != own;
    for (int e = 0; e < h.entries; ++e)
      if (h.labels[std::size_t(e)] == l) {
        ++h.counts[std::size_t(e)];
        return;
      }
    h.labels[std::size_t(h.entries)] = l;
    h.counts[std::size_t(h.entries++)] = 1;
  });
  return h;
}

// A label drawn from Eq. (8) with `uniform01` in [0, 1): the first label where the CDF exceeds
// it. `h` must hold at least one label.
[[nodiscard]] inline int drawPottsLabel(const NeighbourLabels& h, double beta, double uniform01) {
  std::array<double, 4> weight{};
  double total = 0.0;
  for (int e = 0; e < h.entries; ++e) {
    weight[std::size_t(e)] = std::exp(beta * h.counts[std::size_t(e)]);
    total += weight[std::size_t(e)];
  }
  const double r = uniform01 * total;
  double cdf = 0.0;
  for (int e = 0; e < h.entries; ++e) {
    cdf += weight[std::size_t(e)];
    if (cdf > r) return h.labels[std::size_t(e)];
  }
  return h.labels[std::size_t(h.entries - 1)];
}

}  // namespace hobos::deploy
