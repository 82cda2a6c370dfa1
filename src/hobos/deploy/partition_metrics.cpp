#include "hobos/deploy/partition_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "hobos/deploy/connectivity.h"

namespace hobos::deploy {

PartitionMetrics measurePartition(const FloorPlan& plan, const Partition& partition) {
  PartitionMetrics m;
  m.areas = partition.areas();
  if (!m.areas.empty()) {
    const auto [lo, hi] = std::minmax_element(m.areas.begin(), m.areas.end());
    m.min_area = *lo;
    m.max_area = *hi;
    double sum = 0.0;
    for (const int a : m.areas) {
      sum += a;
      m.sum_squared_areas += static_cast<double>(a) * a;
    }
    m.mean_area = sum / static_cast<double>(m.areas.size());
    double variance = 0.0;
    for (const int a : m.areas) variance += (a - m.mean_area) * (a - m.mean_area);
    variance /= static_cast<double>(m.areas.size());
    m.area_cv = m.mean_area > 0.0 ? std::sqrt(variance) / m.mean_area : 0.0;
    m.imbalance = m.min_area > 0 ? static_cast<double>(m.max_area) / m.min_area
                                 : std::numeric_limits<double>::infinity();
  }
  const std::vector<int> pieces = countRegionPieces(plan, partition);
  m.fragmented_regions =
      static_cast<int>(std::count_if(pieces.begin(), pieces.end(), [](int p) { return p != 1; }));
  m.contiguous = partition.regions > 0 && m.fragmented_regions == 0;
  for (int s = 0; s < plan.size(); ++s) {
    if (!plan.isFree(s)) continue;
    const int l = partition.label[static_cast<std::size_t>(s)];
    if (l == kUnclaimed) {
      ++m.unclaimed_free_squares;
      continue;
    }
    // Count each edge once: from its left or upper square.
    const int x = plan.xOf(s);
    const int y = plan.yOf(s);
    for (const int n :
         {x + 1 < plan.width() ? s + 1 : -1, y + 1 < plan.height() ? s + plan.width() : -1}) {
      if (n < 0 || !plan.isFree(n)) continue;
      const int ln = partition.label[static_cast<std::size_t>(n)];
      if (ln != kUnclaimed && ln != l) ++m.boundary_length;
    }
  }
  return m;
}

}  // namespace hobos::deploy
