#pragma once
// The floor plan that the fleet divides (HOBOS paper, "Optimal Deployment": "First, we convert
// the space into a grid"): a grid of squares, each free or blocked, 4-connected. Squares are
// numbered row-major, index = y * width + x.
//
// The planners' plan::GridMap is not reused: it is an 8-connected cost grid with unknown
// cells, and depending on it would put the whole mapping stack under deployment, which needs
// only free or blocked squares and their four neighbours.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hobos::deploy {

class FloorPlan {
 public:
  FloorPlan() = default;
  // A width x height plan with every square free (or blocked). Throws InputError for a
  // non-positive size.
  FloorPlan(int width, int height, bool free = true);

  // Parses rows of text, the first row at y = 0: `free_char` is a free square, `blocked_char`
  // a blocked one. Throws InputError, naming the row and column, for no rows, empty or ragged
  // rows and any other character.
  [[nodiscard]] static FloorPlan fromRows(std::span<const std::string> rows, char free_char = '.',
                                          char blocked_char = '#');
  // The plan as rows of text (the inverse of fromRows).
  [[nodiscard]] std::vector<std::string> toRows(char free_char = '.',
                                                char blocked_char = '#') const;

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] int size() const { return width_ * height_; }
  [[nodiscard]] int freeCount() const { return free_count_; }

  [[nodiscard]] bool inBounds(int x, int y) const {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }
  [[nodiscard]] int index(int x, int y) const { return y * width_ + x; }
  [[nodiscard]] int xOf(int square) const { return square % width_; }
  [[nodiscard]] int yOf(int square) const { return square / width_; }
  [[nodiscard]] bool isFree(int square) const {
    return free_[static_cast<std::size_t>(square)] != 0;
  }
  [[nodiscard]] bool isFree(int x, int y) const { return inBounds(x, y) && isFree(index(x, y)); }

  void setFree(int x, int y, bool free);

  // Calls f(neighbour) for each free 4-neighbour of a square.
  template <typename F>
  void forEachFreeNeighbour(int square, F&& f) const {
    const int x = xOf(square);
    const int y = yOf(square);
    if (x + 1 < width_ && isFree(square + 1)) f(square + 1);
    if (x > 0 && isFree(square - 1)) f(square - 1);
    if (y + 1 < height_ && isFree(square + width_)) f(square + width_);
    if (y > 0 && isFree(square - width_)) f(square - width_);
  }

 private:
  int width_ = 0;
  int height_ = 0;
  int free_count_ = 0;
  std::vector<std::uint8_t> free_;
};

}  // namespace hobos::deploy
