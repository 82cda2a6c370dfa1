#include "hobos/plan/grid_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace hobos::plan {

double octileDistance(Cell a, Cell b) {
  const int dx = std::abs(a.x - b.x);
  const int dy = std::abs(a.y - b.y);
  return static_cast<double>(std::max(dx, dy) - std::min(dx, dy)) +
         std::sqrt(2.0) * static_cast<double>(std::min(dx, dy));
}

GridMap::GridMap(int width, int height, CellState initial, UnknownStyle style, int average_block)
    : width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      style_(style),
      block_(std::max(average_block, 1)) {
  if (width_ == 0 || height_ == 0) width_ = height_ = 0;
  state_.assign(static_cast<size_t>(size()), initial);
  cost_.assign(static_cast<size_t>(size()), kFreeCost);
  blocks_x_ = (width_ + block_ - 1) / block_;
  const int blocks_y = (height_ + block_ - 1) / block_;
  block_mean_.assign(static_cast<size_t>(blocks_x_ * blocks_y), kFreeCost);
}

void GridMap::setGeometry(double resolution_m, double origin_x_m, double origin_y_m) {
  if (std::isfinite(resolution_m) && resolution_m > 0.0) resolution_ = resolution_m;
  if (std::isfinite(origin_x_m)) origin_x_ = origin_x_m;
  if (std::isfinite(origin_y_m)) origin_y_ = origin_y_m;
}

std::optional<Cell> GridMap::cellAt(double x_m, double y_m) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return std::nullopt;
  const double fx = std::floor((x_m - origin_x_) / resolution_);
  const double fy = std::floor((y_m - origin_y_) / resolution_);
  if (fx < 0.0 || fy < 0.0 || fx >= width_ || fy >= height_) return std::nullopt;
  return Cell{static_cast<int>(fx), static_cast<int>(fy)};
}

bool GridMap::set(Cell c, CellState state, double cost, std::vector<Cell>* changed) {
  const int i = index(c);
  if (i < 0 || std::isnan(cost)) return false;
  if (state == CellState::kFree && cost == kInfiniteCost) state = CellState::kOccupied;
  state_[static_cast<size_t>(i)] = state;
  cost_[static_cast<size_t>(i)] = std::max(cost, kFreeCost);
  if (changed != nullptr) changed->push_back(c);
  if (style_ == UnknownStyle::kAverage) {
    const size_t b = static_cast<size_t>((c.y / block_) * blocks_x_ + c.x / block_);
    const double old_mean = block_mean_[b];
    updateBlockMean(c);
    if (changed != nullptr && block_mean_[b] != old_mean) {
      const int x0 = (c.x / block_) * block_;
      const int y0 = (c.y / block_) * block_;
      for (int y = y0; y < std::min(y0 + block_, height_); ++y) {
        for (int x = x0; x < std::min(x0 + block_, width_); ++x) {
          if (state_[static_cast<size_t>(y * width_ + x)] == CellState::kUnknown &&
              Cell{x, y} != c) {
            changed->push_back({x, y});
          }
        }
      }
    }
  }
  return true;
}

void GridMap::updateBlockMean(Cell c) {
  const int x0 = (c.x / block_) * block_;
  const int y0 = (c.y / block_) * block_;
  double sum = 0.0;
  int count = 0;
  for (int y = y0; y < std::min(y0 + block_, height_); ++y) {
    for (int x = x0; x < std::min(x0 + block_, width_); ++x) {
      const size_t i = static_cast<size_t>(y * width_ + x);
      if (state_[i] == CellState::kFree) {
        sum += cost_[i];
        ++count;
      }
    }
  }
  block_mean_[static_cast<size_t>((c.y / block_) * blocks_x_ + c.x / block_)] =
      count > 0 ? sum / count : kFreeCost;
}

CellState GridMap::state(Cell c) const {
  const int i = index(c);
  return i < 0 ? CellState::kOccupied : state_[static_cast<size_t>(i)];
}

double GridMap::cellCost(Cell c) const {
  const int i = index(c);
  if (i < 0) return kInfiniteCost;
  switch (state_[static_cast<size_t>(i)]) {
    case CellState::kFree:
      return cost_[static_cast<size_t>(i)];
    case CellState::kOccupied:
      return kInfiniteCost;
    case CellState::kUnknown:
      switch (style_) {
        case UnknownStyle::kOptimistic:
          return kFreeCost;
        case UnknownStyle::kPessimistic:
          return kInfiniteCost;
        case UnknownStyle::kAverage:
          return block_mean_[static_cast<size_t>((c.y / block_) * blocks_x_ + c.x / block_)];
      }
  }
  return kInfiniteCost;
}

double GridMap::arcCost(Cell a, Cell b) const {
  const int dx = b.x - a.x;
  const int dy = b.y - a.y;
  if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0)) return kInfiniteCost;
  const double ca = cellCost(a);
  const double cb = cellCost(b);
  if (ca == kInfiniteCost || cb == kInfiniteCost) return kInfiniteCost;
  if (dx != 0 && dy != 0) {
    if (!traversable({a.x + dx, a.y}) || !traversable({a.x, a.y + dy})) return kInfiniteCost;
    return std::sqrt(2.0) * 0.5 * (ca + cb);
  }
  return 0.5 * (ca + cb);
}

}  // namespace hobos::plan
