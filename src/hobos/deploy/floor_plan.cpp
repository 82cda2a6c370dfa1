#include "hobos/deploy/floor_plan.h"

#include "hobos/core/error.h"

namespace hobos::deploy {

FloorPlan::FloorPlan(int width, int height, bool free) : width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw InputError("floor plan: the size must be positive, got " + std::to_string(width) + " x " +
                     std::to_string(height));
  free_.assign(static_cast<std::size_t>(size()), free ? 1 : 0);
  free_count_ = free ? size() : 0;
}

FloorPlan FloorPlan::fromRows(std::span<const std::string> rows, char free_char,
                              char blocked_char) {
  if (rows.empty()) throw InputError("floor plan: no rows");
  const std::size_t width = rows.front().size();
  if (width == 0) throw InputError("floor plan: row 0 is empty");
  FloorPlan plan(static_cast<int>(width), static_cast<int>(rows.size()), false);
  for (std::size_t y = 0; y < rows.size(); ++y) {
    const std::string& row = rows[y];
    if (row.size() != width)
      throw InputError("floor plan: row " + std::to_string(y) + " has " +
                       std::to_string(row.size()) + " squares, row 0 has " + std::to_string(width));
    for (std::size_t x = 0; x < width; ++x) {
      if (row[x] == free_char) {
        plan.setFree(static_cast<int>(x), static_cast<int>(y), true);
      } else if (row[x] != blocked_char) {
        throw InputError("floor plan: row " + std::to_string(y) + ", column " + std::to_string(x) +
                         ": '" + std::string(1, row[x]) + "' is neither free ('" +
                         std::string(1, free_char) + "') nor blocked ('" +
                         std::string(1, blocked_char) + "')");
      }
    }
  }
  return plan;
}

std::vector<std::string> FloorPlan::toRows(char free_char, char blocked_char) const {
  std::vector<std::string> rows(static_cast<std::size_t>(height_),
                                std::string(static_cast<std::size_t>(width_), blocked_char));
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      if (isFree(index(x, y)))
        rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = free_char;
  return rows;
}

void FloorPlan::setFree(int x, int y, bool free) {
  if (!inBounds(x, y)) return;
  std::uint8_t& square = free_[static_cast<std::size_t>(index(x, y))];
  if ((square != 0) == free) return;
  square = free ? 1 : 0;
  free_count_ += free ? 1 : -1;
}

}  // namespace hobos::deploy
