#include "hobos/deploy/partition.h"

#include <cstddef>

namespace hobos::deploy {

std::vector<int> Partition::areas() const {
  std::vector<int> area(static_cast<std::size_t>(regions), 0);
  for (const int l : label)
    if (l >= 0 && l < regions) ++area[static_cast<std::size_t>(l)];
  return area;
}

}  // namespace hobos::deploy
