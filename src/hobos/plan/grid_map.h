#pragma once
// A 2-D grid of cell costs for the grid planners (A*, D* Lite, D*). 8-connected: the arc between
// two neighbours costs its length in cells (1 or sqrt 2) times the mean of the two cells' costs;
// an arc touching an obstacle, or a diagonal that cuts the corner of an obstacle, is infinite.
// Unknown cells cost what the exploration style says (HOBOS paper, "Path Planning"):
// optimistic (like a free cell of cost 1), pessimistic (an obstacle), or average (the mean cost
// of the known free cells in the coarser block around the cell).

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "hobos/core/types.h"

namespace hobos::plan {

inline constexpr double kInfiniteCost = std::numeric_limits<double>::infinity();
// Cost of a free cell when none is given; also the lowest allowed cell cost (the planners'
// heuristics assume every cell costs at least this much).
inline constexpr double kFreeCost = 1.0;

struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

enum class CellState : std::uint8_t { kFree, kOccupied, kUnknown };

// How unknown cells are costed.
enum class UnknownStyle : std::uint8_t { kOptimistic, kPessimistic, kAverage };

// Octile distance in cells: a lower bound of the path cost between two cells.
[[nodiscard]] double octileDistance(Cell a, Cell b);

class GridMap {
 public:
  GridMap() = default;
  // A width x height grid (negative sizes are taken as 0) with every cell in `initial` state
  // (free cells cost kFreeCost). `average_block` is the side in cells of the coarser blocks of
  // the average style (at least 1).
  GridMap(int width, int height, CellState initial = CellState::kFree,
          UnknownStyle style = UnknownStyle::kOptimistic, int average_block = 8);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] int size() const { return width_ * height_; }
  [[nodiscard]] UnknownStyle style() const { return style_; }
  [[nodiscard]] int averageBlock() const { return block_; }

  [[nodiscard]] bool inBounds(Cell c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  // Row-major index of a cell, -1 when out of range.
  [[nodiscard]] int index(Cell c) const { return inBounds(c) ? c.y * width_ + c.x : -1; }
  // Cell of an index in [0, size()).
  [[nodiscard]] Cell cell(int index) const { return {index % width_, index / width_}; }
  // Calls f(index) for every in-range cell of the 3x3 blocks around the given cells: the
  // ends of every arc whose cost a change of those cells can alter.
  template <typename F>
  void forEachArcEndAround(const std::vector<Cell>& changed, F&& f) const {
    for (const Cell& c : changed)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (const int i = index({c.x + dx, c.y + dy}); i >= 0) f(i);
  }

  // Metric placement: cell (0, 0) covers [origin, origin + resolution) on both axes.
  void setGeometry(double resolution_m, double origin_x_m, double origin_y_m);
  [[nodiscard]] double resolution() const { return resolution_; }
  // Cell containing a position in metres; nullopt for NaN, infinite or out-of-range positions.
  [[nodiscard]] std::optional<Cell> cellAt(double x_m, double y_m) const;
  // The centre of a cell in metres (x, y).
  [[nodiscard]] Eigen::Vector2d centerOf(Cell c) const {
    return {origin_x_ + (c.x + 0.5) * resolution_, origin_y_ + (c.y + 0.5) * resolution_};
  }

  // Sets a cell. A free cell's cost is clamped to at least kFreeCost; an infinite cost makes it
  // occupied. Returns false (and changes nothing) for an out-of-range cell or a NaN cost. When
  // `changed` is given, appends every cell whose effective cost may have changed (with the
  // average style, the unknown cells of the block as well).
  bool set(Cell c, CellState state, double cost = kFreeCost, std::vector<Cell>* changed = nullptr);

  // State of a cell; out-of-range cells are occupied.
  [[nodiscard]] CellState state(Cell c) const;
  // Effective cost of entering a cell under the exploration style; infinite for obstacles and
  // out-of-range cells.
  [[nodiscard]] double cellCost(Cell c) const;
  [[nodiscard]] bool traversable(Cell c) const { return cellCost(c) < kInfiniteCost; }
  // Cost of the arc between two 8-neighbours (symmetric); infinite when blocked, when the cells
  // are not neighbours, or when a diagonal cuts an obstacle's corner.
  [[nodiscard]] double arcCost(Cell a, Cell b) const;

 private:
  void updateBlockMean(Cell c);

  int width_ = 0;
  int height_ = 0;
  UnknownStyle style_ = UnknownStyle::kOptimistic;
  int block_ = 8;
  int blocks_x_ = 0;
  double resolution_ = 1.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<CellState> state_;
  std::vector<double> cost_;        // cost of known free cells
  std::vector<double> block_mean_;  // average style: mean known free cost per block
};

// The 8 neighbour offsets, orthogonal first.
inline constexpr int kNeighbourDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
inline constexpr int kNeighbourDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

}  // namespace hobos::plan
