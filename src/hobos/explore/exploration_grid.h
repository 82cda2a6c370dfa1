#pragma once
// The exploration grid of paper 000, Section V-C: a dense 3-D grid over the axis-aligned box to
// cover ("the only prior information available"), one 32-bit status per cell (cell_status.h).
// It tracks the exploration progress, the frontier, the occupancy and the robots' intentions.
//
// - Border set: kept incrementally, "by updating the 26 neighbours (in 3D) of a cell when it
//   becomes explored"; the border cells are also kept in an explicit list, so iterating the
//   frontier never scans the grid.
// - Intentions: robots 0..3 use the paper's bits 27..30. Any other robot id (HOBOS runs any
//   number of robots) is kept in a sparse side table cell -> robot ids, with one extra bit per
//   cell that says "this cell has an entry", so queries on cells without one cost a bit test.
//   Each robot's intention set carries an epoch its owner raises on every change; merges keep
//   the set with the highest epoch (grid_merge.h).
// - Change tracking: every change raises the grid's generation and stamps the 8x8x8 block of
//   the cell (and the intention set) with it, so the cells changed after any generation can be
//   sent as a delta (grid_delta.h) at 8 bytes per 512 cells of memory.
//
// Cells are addressed by integer coordinates (Vec3i, cell (0, 0, 0) at the box's min corner)
// or by their linear id x + nx (y + ny z). Out-of-range cells and ids: queries answer
// "unexplored, no flags" and mutators change nothing and return false (idOf and cellAt assert
// their argument is in range).

#include <array>
#include <cassert>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "hobos/core/aabb.h"
#include "hobos/core/ids.h"
#include "hobos/core/types.h"
#include "hobos/explore/cell_status.h"

namespace hobos::explore {

using CellId = std::uint32_t;

struct ExplorationGridConfig {
  Aabb box_world;            // the box to cover; the grid starts at its min corner
  double cell_size_m = 0.2;  // 20 cm, as the occupancy grid of the paper's Fig. 11
  // Refuses grids larger than this (512 MiB of statuses).
  static constexpr std::uint64_t kMaxCells = std::uint64_t{1} << 27;

  [[nodiscard]] bool isValid(std::string* error) const;
  // Cells per axis: ceil(extent / cell size), the last cell may stick out of the box; zero
  // for an invalid config.
  [[nodiscard]] Vec3i dims() const;
};

// One robot's intentions: the cells its current next-best view will observe.
struct IntentionSet {
  std::uint64_t epoch = 0;               // raised by the owner on every change; 0: never set
  std::vector<CellId> cells;             // sorted, unique
  std::uint64_t changed_generation = 0;  // local bookkeeping: when this grid last changed it
};

class ExplorationGrid {
 public:
  static constexpr int kBlockCells = 8;  // change tracking granularity, per axis

  // Throws InputError with the validator's message if the config is invalid.
  explicit ExplorationGrid(const ExplorationGridConfig& config);

  // Geometry.
  [[nodiscard]] const ExplorationGridConfig& config() const { return config_; }
  [[nodiscard]] double cellSize() const { return config_.cell_size_m; }
  [[nodiscard]] const Vec3d& origin_world() const { return config_.box_world.min; }
  [[nodiscard]] const Vec3i& dims() const { return dims_; }
  [[nodiscard]] std::size_t numCells() const { return status_.size(); }
  // Same origin, cell size and cell counts (the boxes may differ inside the last cells).
  [[nodiscard]] bool sameGeometry(const ExplorationGridConfig& other) const;
  [[nodiscard]] bool sameGeometry(const ExplorationGrid& other) const {
    return sameGeometry(other.config());
  }

  [[nodiscard]] bool contains(const Vec3i& cell) const {
    return (cell.array() >= 0).all() && (cell.array() < dims_.array()).all();
  }
  // Whether a point lies in the grid's closed box [origin, origin + dims * cell size].
  [[nodiscard]] bool containsPoint(const Vec3d& p_world) const;
  // Cell containing a point; nullopt for NaN or points outside the grid's closed box (a point
  // on the upper face belongs to the last cell).
  [[nodiscard]] std::optional<Vec3i> cellOf(const Vec3d& p_world) const;
  // Centre of a cell (any integer coordinates, also outside the grid).
  [[nodiscard]] Vec3d centerOf(const Vec3i& cell) const {
    return origin_world() + (cell.cast<double>().array() + 0.5).matrix() * cellSize();
  }
  // Point in grid units: cell (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1).
  [[nodiscard]] Vec3d toGridUnits(const Vec3d& p_world) const {
    return (p_world - origin_world()) / cellSize();
  }
  [[nodiscard]] CellId idOf(const Vec3i& cell) const {
    assert(contains(cell));
    return CellId(cell.x()) +
           CellId(dims_.x()) * (CellId(cell.y()) + CellId(dims_.y()) * CellId(cell.z()));
  }
  [[nodiscard]] Vec3i cellAt(CellId id) const {
    assert(id < numCells());
    const int x = int(id % CellId(dims_.x()));
    const CellId yz = id / CellId(dims_.x());
    return {x, int(yz % CellId(dims_.y())), int(yz / CellId(dims_.y()))};
  }

  // Status words (the paper's 32-bit vectors).
  [[nodiscard]] std::uint32_t status(const Vec3i& cell) const {
    return contains(cell) ? status_[idOf(cell)] : 0u;
  }
  [[nodiscard]] std::uint32_t status(CellId id) const {
    return id < status_.size() ? status_[id] : 0u;
  }
  [[nodiscard]] std::span<const std::uint32_t> statuses() const { return status_; }
  [[nodiscard]] bool isExplored(const Vec3i& cell) const { return status(cell) & kExploredBit; }
  [[nodiscard]] bool isOccupied(const Vec3i& cell) const { return status(cell) & kOccupiedBit; }
  [[nodiscard]] bool isBorder(const Vec3i& cell) const { return status(cell) & kBorderMask; }

  // Counts.
  [[nodiscard]] std::size_t numExplored() const { return num_explored_; }
  [[nodiscard]] std::size_t numOccupied() const { return num_occupied_; }
  [[nodiscard]] std::size_t numBorder() const { return border_cells_.size(); }
  // The border (frontier) cells, in no particular order.
  [[nodiscard]] const std::vector<CellId>& borderCells() const { return border_cells_; }

  // Marks a cell explored and updates its own and its 26 neighbours' Border bits. Returns
  // whether the cell changed (false if already explored or out of range).
  bool markExplored(const Vec3i& cell);
  bool markExplored(CellId id);
  // Sets or clears Occupied. Setting it also marks the cell explored (occupied implies
  // explored). Returns whether the cell changed.
  bool setOccupied(const Vec3i& cell, bool occupied);
  bool setOccupied(CellId id, bool occupied);
  // Merge primitive: ORs the Explored and Occupied bits of a received status into the cell
  // (other bits are ignored). Returns whether the cell changed.
  bool mergeStatus(CellId id, std::uint32_t received_status);

  // Intentions (Algorithm 2: "clean the old and set the new self-intentions in 3D grid").
  // Replaces `robot`'s intentions by the in-range cells among `cells` (duplicates allowed) and
  // raises its epoch. Returns the new epoch.
  std::uint64_t setIntentions(RobotId robot, std::span<const Vec3i> cells);
  // Merge primitive: adopts `cells` (ids, any order) as `robot`'s intentions if `epoch` is
  // higher than the local one, or their union with the local ones if equal (a join, so merges
  // commute). Throws InputError for out-of-range ids. Returns whether anything changed.
  bool mergeIntentions(RobotId robot, std::uint64_t epoch, std::span<const CellId> cells);

  [[nodiscard]] bool hasIntention(CellId id, RobotId robot) const;
  [[nodiscard]] bool hasIntention(const Vec3i& cell, RobotId robot) const {
    return contains(cell) && hasIntention(idOf(cell), robot);
  }
  // Whether a robot other than `robot` intends to observe the cell.
  [[nodiscard]] bool hasIntentionOfOthers(CellId id, RobotId robot) const {
    if (id >= status_.size()) return false;
    std::uint32_t others = kIntentionMask;
    if (robot < RobotId(kNumIntentionBits)) others &= ~intentionBit(int(robot));
    if (status_[id] & others) return true;
    return has_extended_[id] && extendedHasOther(id, robot);
  }
  [[nodiscard]] bool hasIntentionOfOthers(const Vec3i& cell, RobotId robot) const {
    return contains(cell) && hasIntentionOfOthers(idOf(cell), robot);
  }
  // Every robot's intention set, by robot id.
  [[nodiscard]] const std::map<RobotId, IntentionSet>& intentions() const { return intentions_; }
  [[nodiscard]] std::vector<Vec3i> intentionsOf(RobotId robot) const;
  [[nodiscard]] std::uint64_t intentionEpoch(RobotId robot) const;

  // Change tracking. The generation starts at 1 and rises with every change.
  [[nodiscard]] std::uint64_t generation() const { return generation_; }
  // The cells of every block changed after `generation`, in increasing id order: a superset of
  // the cells whose Explored or Occupied bit changed since then.
  [[nodiscard]] std::vector<CellId> cellsChangedSince(std::uint64_t generation) const;

 private:
  [[nodiscard]] std::uint32_t computeBorderBits(CellId id) const;
  void setBorderBits(CellId id, std::uint32_t bits);
  void stamp(CellId id);
  [[nodiscard]] bool interior(const Vec3i& cell) const {
    return (cell.array() > 0).all() && (cell.array() < dims_.array() - 1).all();
  }
  template <typename F>
  void forEachNeighbour(CellId id, F&& f) const;
  void clearIntentionCells(RobotId robot, const std::vector<CellId>& cells);
  void setIntentionCells(RobotId robot, const std::vector<CellId>& cells);
  [[nodiscard]] bool extendedHasOther(CellId id, RobotId robot) const;

  ExplorationGridConfig config_;
  Vec3i dims_ = Vec3i::Zero();
  Vec3i block_dims_ = Vec3i::Zero();
  std::array<std::int64_t, kNumNeighbours> neighbour_step_{};  // id offsets of the neighbours
  std::vector<std::uint32_t> status_;
  std::size_t num_explored_ = 0;
  std::size_t num_occupied_ = 0;
  std::vector<CellId> border_cells_;
  std::unordered_map<CellId, std::uint32_t> border_slot_;  // position in border_cells_
  std::map<RobotId, IntentionSet> intentions_;
  // Robots >= 4: cell -> sorted robot ids, and whether a cell has an entry.
  std::unordered_map<CellId, std::vector<RobotId>> extended_intentions_;
  std::vector<bool> has_extended_;
  std::uint64_t generation_ = 1;  // 0 means "before anything": changes since 0 are all
  std::vector<std::uint64_t> block_generation_;
};

}  // namespace hobos::explore
