#include "hobos/explore/exploration_grid.h"

#include <algorithm>
#include <cmath>

#include "hobos/core/error.h"

namespace hobos::explore {

bool ExplorationGridConfig::isValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = "exploration grid: " + message;
    return false;
  };
  if (!box_world.min.allFinite() || !box_world.max.allFinite())
    return fail("the box must have finite corners");
  if ((box_world.max.array() <= box_world.min.array()).any())
    return fail("the box is empty (max must exceed min on every axis)");
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m))
    return fail("cell_size_m must be positive and finite");
  const Eigen::Array3d cells = (box_world.max - box_world.min).array() / cell_size_m;
  if ((cells > double(kMaxCells)).any() || cells.ceil().prod() > double(kMaxCells))
    return fail("the box holds more than " + std::to_string(kMaxCells) + " cells");
  return true;
}

Vec3i ExplorationGridConfig::dims() const {
  if (!isValid(nullptr)) return Vec3i::Zero();
  // The small tolerance keeps an extent that is a multiple of the cell size (10 m / 0.2 m)
  // from gaining a cell by rounding.
  const Eigen::Array3d cells = (box_world.max - box_world.min).array() / cell_size_m;
  return (cells - 1e-9).ceil().max(1.0).cast<int>().matrix();
}

ExplorationGrid::ExplorationGrid(const ExplorationGridConfig& config) : config_(config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  dims_ = config.dims();
  block_dims_ = (dims_.array() + kBlockCells - 1) / kBlockCells;
  const std::size_t n = std::size_t(dims_.x()) * dims_.y() * dims_.z();
  status_.assign(n, 0u);
  has_extended_.assign(n, false);
  block_generation_.assign(std::size_t(block_dims_.prod()), 0);
  for (int k = 0; k < kNumNeighbours; ++k) {
    const Vec3i o = neighbourOffset(k);
    neighbour_step_[k] =
        o.x() + std::int64_t(dims_.x()) * (o.y() + std::int64_t(dims_.y()) * o.z());
  }
}

bool ExplorationGrid::sameGeometry(const ExplorationGridConfig& other) const {
  return other.isValid(nullptr) && other.box_world.min == origin_world() &&
         other.cell_size_m == cellSize() && other.dims() == dims_;
}

bool ExplorationGrid::containsPoint(const Vec3d& p_world) const {
  if (!p_world.allFinite()) return false;
  const Vec3d g = toGridUnits(p_world);
  return (g.array() >= 0.0).all() && (g.array() <= dims_.cast<double>().array()).all();
}

std::optional<Vec3i> ExplorationGrid::cellOf(const Vec3d& p_world) const {
  if (!containsPoint(p_world)) return std::nullopt;
  const Vec3d g = toGridUnits(p_world);
  return g.array().floor().cast<int>().min(dims_.array() - 1).matrix();
}

template <typename F>
void ExplorationGrid::forEachNeighbour(CellId id, F&& f) const {
  const Vec3i c = cellAt(id);
  if (interior(c)) {
    for (int k = 0; k < kNumNeighbours; ++k) f(k, CellId(std::int64_t(id) + neighbour_step_[k]));
    return;
  }
  for (int k = 0; k < kNumNeighbours; ++k) {
    const Vec3i n = c + neighbourOffset(k);
    if (contains(n)) f(k, idOf(n));
  }
}

std::uint32_t ExplorationGrid::computeBorderBits(CellId id) const {
  const std::uint32_t s = status_[id];
  if (!(s & kExploredBit) || (s & kOccupiedBit)) return 0u;
  std::uint32_t bits = 0u;
  forEachNeighbour(id, [&](int k, CellId n) {
    if (!(status_[n] & kExploredBit)) bits |= borderBit(k);
  });
  return bits;
}

void ExplorationGrid::setBorderBits(CellId id, std::uint32_t bits) {
  std::uint32_t& s = status_[id];
  const std::uint32_t old = s & kBorderMask;
  if (old == bits) return;
  s = (s & ~kBorderMask) | bits;
  if (old == 0u) {
    border_slot_.emplace(id, std::uint32_t(border_cells_.size()));
    border_cells_.push_back(id);
  } else if (bits == 0u) {
    const auto it = border_slot_.find(id);
    const std::uint32_t slot = it->second;
    border_slot_.erase(it);
    const CellId last = border_cells_.back();
    border_cells_.pop_back();
    if (last != id) {
      border_cells_[slot] = last;
      border_slot_[last] = slot;
    }
  }
}

void ExplorationGrid::stamp(CellId id) {
  ++generation_;
  const Vec3i b = cellAt(id) / kBlockCells;
  block_generation_[std::size_t(b.x()) +
                    std::size_t(block_dims_.x()) *
                        (std::size_t(b.y()) + std::size_t(block_dims_.y()) * std::size_t(b.z()))] =
      generation_;
}

bool ExplorationGrid::markExplored(const Vec3i& cell) {
  return contains(cell) && markExplored(idOf(cell));
}

bool ExplorationGrid::markExplored(CellId id) {
  if (id >= status_.size() || (status_[id] & kExploredBit)) return false;
  status_[id] |= kExploredBit;
  ++num_explored_;
  stamp(id);
  // The 26 neighbours: an explored free neighbour loses the Border bit pointing here.
  forEachNeighbour(id, [&](int k, CellId n) {
    const std::uint32_t bit = borderBit(oppositeDirection(k));
    if (status_[n] & bit) setBorderBits(n, (status_[n] & kBorderMask) & ~bit);
  });
  setBorderBits(id, computeBorderBits(id));
  return true;
}

bool ExplorationGrid::setOccupied(const Vec3i& cell, bool occupied) {
  return contains(cell) && setOccupied(idOf(cell), occupied);
}

bool ExplorationGrid::setOccupied(CellId id, bool occupied) {
  if (id >= status_.size() || bool(status_[id] & kOccupiedBit) == occupied) return false;
  if (occupied) {
    markExplored(id);
    status_[id] |= kOccupiedBit;
    ++num_occupied_;
  } else {
    status_[id] &= ~kOccupiedBit;
    --num_occupied_;
  }
  stamp(id);
  // Only the cell's own Border bits depend on its occupancy.
  setBorderBits(id, computeBorderBits(id));
  return true;
}

bool ExplorationGrid::mergeStatus(CellId id, std::uint32_t received_status) {
  bool changed = false;
  if (received_status & kExploredBit) changed |= markExplored(id);
  if (received_status & kOccupiedBit) changed |= setOccupied(id, true);
  return changed;
}

// ---- Intentions ------------------------------------------------------------------------------

bool ExplorationGrid::hasIntention(CellId id, RobotId robot) const {
  if (id >= status_.size()) return false;
  if (robot < RobotId(kNumIntentionBits)) return status_[id] & intentionBit(int(robot));
  if (!has_extended_[id]) return false;
  const std::vector<RobotId>& robots = extended_intentions_.at(id);
  return std::binary_search(robots.begin(), robots.end(), robot);
}

bool ExplorationGrid::extendedHasOther(CellId id, RobotId robot) const {
  const std::vector<RobotId>& robots = extended_intentions_.at(id);
  return robots.size() > 1 || robots.front() != robot;
}

void ExplorationGrid::clearIntentionCells(RobotId robot, const std::vector<CellId>& cells) {
  if (robot < RobotId(kNumIntentionBits)) {
    for (const CellId id : cells) status_[id] &= ~intentionBit(int(robot));
    return;
  }
  for (const CellId id : cells) {
    const auto it = extended_intentions_.find(id);
    std::vector<RobotId>& robots = it->second;
    robots.erase(std::lower_bound(robots.begin(), robots.end(), robot));
    if (robots.empty()) {
      extended_intentions_.erase(it);
      has_extended_[id] = false;
    }
  }
}

void ExplorationGrid::setIntentionCells(RobotId robot, const std::vector<CellId>& cells) {
  if (robot < RobotId(kNumIntentionBits)) {
    for (const CellId id : cells) status_[id] |= intentionBit(int(robot));
    return;
  }
  for (const CellId id : cells) {
    std::vector<RobotId>& robots = extended_intentions_[id];
    robots.insert(std::lower_bound(robots.begin(), robots.end(), robot), robot);
    has_extended_[id] = true;
  }
}

std::uint64_t ExplorationGrid::setIntentions(RobotId robot, std::span<const Vec3i> cells) {
  std::vector<CellId> ids;
  ids.reserve(cells.size());
  for (const Vec3i& c : cells)
    if (contains(c)) ids.push_back(idOf(c));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  IntentionSet& set = intentions_[robot];
  clearIntentionCells(robot, set.cells);
  setIntentionCells(robot, ids);
  set.cells = std::move(ids);
  ++set.epoch;
  set.changed_generation = ++generation_;
  return set.epoch;
}

bool ExplorationGrid::mergeIntentions(RobotId robot, std::uint64_t epoch,
                                      std::span<const CellId> cells) {
  for (const CellId id : cells)
    if (id >= numCells())
      throw InputError("intention of robot " + std::to_string(robot) + " names cell " +
                       std::to_string(id) + " outside the grid");
  const auto it = intentions_.find(robot);
  const std::uint64_t local_epoch = it == intentions_.end() ? 0 : it->second.epoch;
  if (epoch == 0 || epoch < local_epoch) return false;
  std::vector<CellId> ids(cells.begin(), cells.end());
  if (epoch == local_epoch) ids.insert(ids.end(), it->second.cells.begin(), it->second.cells.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  IntentionSet& set = intentions_[robot];
  if (epoch == set.epoch && ids == set.cells) return false;
  clearIntentionCells(robot, set.cells);
  setIntentionCells(robot, ids);
  set.cells = std::move(ids);
  set.epoch = epoch;
  set.changed_generation = ++generation_;
  return true;
}

std::vector<Vec3i> ExplorationGrid::intentionsOf(RobotId robot) const {
  std::vector<Vec3i> cells;
  if (const auto it = intentions_.find(robot); it != intentions_.end())
    for (const CellId id : it->second.cells) cells.push_back(cellAt(id));
  return cells;
}

std::uint64_t ExplorationGrid::intentionEpoch(RobotId robot) const {
  const auto it = intentions_.find(robot);
  return it == intentions_.end() ? 0 : it->second.epoch;
}

// ---- Change tracking -------------------------------------------------------------------------

std::vector<CellId> ExplorationGrid::cellsChangedSince(std::uint64_t generation) const {
  std::vector<CellId> cells;
  for (int bz = 0; bz < block_dims_.z(); ++bz) {
    for (int by = 0; by < block_dims_.y(); ++by) {
      for (int bx = 0; bx < block_dims_.x(); ++bx) {
        const std::size_t b = std::size_t(bx) + std::size_t(block_dims_.x()) *
                                                    (by + std::size_t(block_dims_.y()) * bz);
        if (block_generation_[b] <= generation) continue;
        const Vec3i lo = Vec3i(bx, by, bz) * kBlockCells;
        const Vec3i hi = (lo.array() + kBlockCells).min(dims_.array()).matrix();
        for (int z = lo.z(); z < hi.z(); ++z)
          for (int y = lo.y(); y < hi.y(); ++y)
            for (int x = lo.x(); x < hi.x(); ++x) cells.push_back(idOf({x, y, z}));
      }
    }
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

}  // namespace hobos::explore
