#include "hobos/deploy/coverage_tour.h"

#include <limits>
#include <string>

#include "hobos/core/error.h"

namespace hobos::deploy {

std::vector<int> coverageTour(const FloorPlan& plan, const Partition& partition, int region,
                              int stride) {
  if (stride < 1) throw InputError("coverage tour: stride must be at least 1 square");
  if (region < 0 || region >= partition.regions)
    throw InputError("coverage tour: region " + std::to_string(region) + " of " +
                     std::to_string(partition.regions));
  if (int(partition.label.size()) != plan.size())
    throw InputError("coverage tour: the partition does not fit the floor plan");
  std::vector<int> tour;
  const int cells_x = (plan.width() + stride - 1) / stride;
  const int cells_y = (plan.height() + stride - 1) / stride;
  for (int cy = 0; cy < cells_y; ++cy) {
    const bool forward = cy % 2 == 0;
    for (int k = 0; k < cells_x; ++k) {
      const int cx = forward ? k : cells_x - 1 - k;
      // The lattice point: the cell's centre square.
      const int px = std::min(cx * stride + stride / 2, plan.width() - 1);
      const int py = std::min(cy * stride + stride / 2, plan.height() - 1);
      int best = -1;
      int best_d2 = std::numeric_limits<int>::max();
      for (int y = cy * stride; y < std::min((cy + 1) * stride, plan.height()); ++y)
        for (int x = cx * stride; x < std::min((cx + 1) * stride, plan.width()); ++x) {
          const int s = plan.index(x, y);
          if (partition.label[std::size_t(s)] != region) continue;
          const int d2 = (x - px) * (x - px) + (y - py) * (y - py);
          if (d2 < best_d2) {
            best_d2 = d2;
            best = s;
          }
        }
      if (best >= 0) tour.push_back(best);
    }
  }
  return tour;
}

}  // namespace hobos::deploy
