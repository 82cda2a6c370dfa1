// Deployment on plans whose rooms join through corridors one square wide (the office's
// doors at 0.5 m squares, docs/benchmarks.md): two rooms and a chain of rooms, 2..10 agents.
// The deployment ends, every region is one piece and every square is claimed, and the areas
// are compared with the best contiguous partition: found by exhaustive search on tiny plans,
// and on the larger ones the lower bound ceil(N/n) / floor(N/n), which these plans reach (a
// path through every square, cut into runs, gives it).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "hobos/deploy/connectivity.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/in_process_potts.h"
#include "hobos/deploy/partition_metrics.h"
#include "support/potts_fleet_checker.h"

namespace hobos::deploy {
namespace {

// `rooms` rooms of w x h squares in a row along x, each joined to the next by a corridor one
// square wide and `corridor` squares long, on row `corridor_y` of the rooms.
FloorPlan roomChain(int rooms, int w, int h, int corridor, int corridor_y) {
  FloorPlan plan(rooms * w + (rooms - 1) * corridor, h, /*free=*/false);
  for (int r = 0; r < rooms; ++r) {
    const int x0 = r * (w + corridor);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) plan.setFree(x0 + x, y, true);
    if (r + 1 < rooms)
      for (int x = 0; x < corridor; ++x) plan.setFree(x0 + w + x, corridor_y, true);
  }
  return plan;
}

// Exhaustive search for a partition of the plan's free squares into `parts` 4-connected regions
// whose areas all lie in [min_area, max_area]. Each step gives the first unassigned square a
// region: every connected set of unassigned squares holding it, of an allowed size (sets grown
// from it by adding a neighbour at a time, a neighbour passed over being excluded from the
// later sets of that branch, so that each set comes once). What is left must still fit: each of
// its connected parts needs between ceil(size / max) and floor(size / min) regions.
class BalancedPartitionSearch {
 public:
  BalancedPartitionSearch(const FloorPlan& plan, int min_area, int max_area)
      : plan_(plan), min_(min_area), max_(max_area), label_(std::size_t(plan.size()), -1) {}

  bool feasible(int parts) { return solve(parts); }

 private:
  bool unassigned(int s) const { return plan_.isFree(s) && label_[std::size_t(s)] < 0; }

  bool solve(int parts_left) {
    int first = -1;
    for (int s = 0; s < plan_.size() && first < 0; ++s)
      if (unassigned(s)) first = s;
    if (first < 0) return parts_left == 0;
    if (parts_left == 0) return false;
    std::vector<int> set{first};
    label_[std::size_t(first)] = parts_left;
    std::vector<int> frontier;
    plan_.forEachFreeNeighbour(first, [&](int n) {
      if (unassigned(n)) frontier.push_back(n);
    });
    std::vector<std::uint8_t> excluded(std::size_t(plan_.size()), 0);  // of this region only
    const bool ok = extend(set, frontier, excluded, parts_left);
    label_[std::size_t(first)] = -1;
    return ok;
  }

  // `set` (labelled parts_left) is connected; `frontier` holds its unassigned neighbours that
  // are not `excluded`.
  bool extend(std::vector<int>& set, const std::vector<int>& frontier,
              std::vector<std::uint8_t>& excluded, int parts_left) {
    if (int(set.size()) >= min_ && restFits(parts_left - 1) && solve(parts_left - 1)) return true;
    if (int(set.size()) == max_) return false;
    std::vector<int> newly_excluded;
    bool ok = false;
    for (std::size_t i = 0; i < frontier.size() && !ok; ++i) {
      const int v = frontier[i];
      std::vector<int> next(frontier.begin() + std::ptrdiff_t(i) + 1, frontier.end());
      label_[std::size_t(v)] = parts_left;
      plan_.forEachFreeNeighbour(v, [&](int n) {
        if (unassigned(n) && !excluded[std::size_t(n)] &&
            std::find(next.begin(), next.end(), n) == next.end())
          next.push_back(n);
      });
      set.push_back(v);
      ok = extend(set, next, excluded, parts_left);
      set.pop_back();
      label_[std::size_t(v)] = -1;
      excluded[std::size_t(v)] = 1;
      newly_excluded.push_back(v);
    }
    for (const int v : newly_excluded) excluded[std::size_t(v)] = 0;
    return ok;
  }

  // Whether the unassigned squares can still take `parts` regions, by their connected parts.
  bool restFits(int parts) const {
    std::vector<std::uint8_t> seen(std::size_t(plan_.size()), 0);
    int least = 0, most = 0;
    for (int s = 0; s < plan_.size(); ++s) {
      if (!unassigned(s) || seen[std::size_t(s)]) continue;
      int size = 0;
      std::vector<int> stack{s};
      seen[std::size_t(s)] = 1;
      while (!stack.empty()) {
        const int q = stack.back();
        stack.pop_back();
        ++size;
        plan_.forEachFreeNeighbour(q, [&](int n) {
          if (unassigned(n) && !seen[std::size_t(n)]) {
            seen[std::size_t(n)] = 1;
            stack.push_back(n);
          }
        });
      }
      least += (size + max_ - 1) / max_;
      most += size / min_;
      if (size / min_ < (size + max_ - 1) / max_) return false;  // no count of regions fits it
    }
    return least <= parts && parts <= most;
  }

  const FloorPlan& plan_;
  int min_, max_;
  std::vector<int> label_;  // region of an assigned square (its parts_left), -1 if none
};

// The least max/min area over all partitions of the free squares into `agents` 4-connected
// regions: the pairs (min, max) in increasing ratio, the first feasible one.
double bestImbalance(const FloorPlan& plan, int agents) {
  const int n = plan.freeCount();
  std::vector<std::pair<int, int>> pairs;
  for (int lo = 1; lo <= n / agents; ++lo)
    for (int hi = (n + agents - 1) / agents; hi <= n - (agents - 1) * lo; ++hi)
      pairs.emplace_back(lo, hi);
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    return double(a.second) / a.first < double(b.second) / b.first;
  });
  for (const auto& [lo, hi] : pairs)
    if (BalancedPartitionSearch(plan, lo, hi).feasible(agents)) return double(hi) / lo;
  return std::numeric_limits<double>::infinity();
}

// The least imbalance any partition of n squares into `agents` regions can have.
double lowerBoundImbalance(int n, int agents) {
  return double((n + agents - 1) / agents) / double(n / agents);
}

TEST(BottleneckSearch, FindsTheKnownOptimaOfTinyPlans) {
  // A path of 7 squares in 3 regions: 3, 2, 2 at best.
  EXPECT_DOUBLE_EQ(bestImbalance(FloorPlan::fromRows(std::vector<std::string>{"......."}), 3), 1.5);
  // A plus sign of 5 squares in 2 regions: the one without the centre is a single arm, 4 + 1;
  // in 4 regions the centre's region holds an arm too: 2, 1, 1, 1.
  EXPECT_DOUBLE_EQ(
      bestImbalance(FloorPlan::fromRows(std::vector<std::string>{"#.#", "...", "#.#"}), 2), 4.0);
  EXPECT_DOUBLE_EQ(
      bestImbalance(FloorPlan::fromRows(std::vector<std::string>{"#.#", "...", "#.#"}), 4), 2.0);
  // Two 2 x 2 rooms through a corridor of one square, 9 squares, in 3 regions: 3, 3, 3.
  EXPECT_DOUBLE_EQ(bestImbalance(roomChain(2, 2, 2, 1, 0), 3), 1.0);
}

// Whether the sampler can no longer give the smallest region a square: every square next to
// it belongs to a region at or below the optimal area (constraint 2 keeps it) or is a cut square
// of its region (taking it would split that region, which the sampler does not do).
bool smallestRegionEnclosed(const FloorPlan& plan, const Partition& partition, double optimal) {
  const std::vector<int> areas = partition.areas();
  const int smallest = int(std::min_element(areas.begin(), areas.end()) - areas.begin());
  for (int s = 0; s < plan.size(); ++s) {
    const int r = plan.isFree(s) ? partition.label[std::size_t(s)] : kUnclaimed;
    if (r < 0 || r == smallest || areas[std::size_t(r)] <= optimal) continue;
    bool borders = false;
    plan.forEachFreeNeighbour(
        s, [&](int n) { borders |= partition.label[std::size_t(n)] == smallest; });
    if (!borders) continue;
    Partition without = partition;
    without.label[std::size_t(s)] = kUnclaimed;
    if (countRegionPieces(plan, without)[std::size_t(r)] == 1) return false;  // it could flip
  }
  return true;
}

struct BottleneckCase {
  const char* name;
  FloorPlan plan;
};

// What the runs of one test came to.
struct Runs {
  int runs = 0, stalled = 0;
  int worst_equalized_spread = 0;
  double worst_equalized_imbalance = 1.0, worst_imbalance = 1.0;
  std::vector<double> imbalances;
};

// Deploys and checks what holds for every run; returns the metrics.
// `paper_sampler`: without the piece transfers (PottsConfig::stall_sweeps_before_piece_transfers).
PartitionMetrics deployAndCheck(const char* name, const FloorPlan& plan, int agents,
                                std::uint64_t seed, double best, bool paper_sampler,
                                bool check_stalls, Runs* runs) {
  SCOPED_TRACE(std::string(name) + ", " + std::to_string(agents) + " agents, seed " +
               std::to_string(seed) + (paper_sampler ? ", paper's sampler" : ""));
  DeploymentConfig config;
  config.seed = seed;
  if (paper_sampler) config.potts.stall_sweeps_before_piece_transfers = -1;
  const Deployment d = deployAgents(plan, agents, config);  // returns: the schedule is bounded
  const PartitionMetrics m = measurePartition(d.region, d.equalized);
  const PartitionMetrics grown = measurePartition(d.region, d.grown);
  const bool enclosed = smallestRegionEnclosed(d.region, d.equalized, d.potts.optimal_area);
  std::printf(
      "%s %2d agents seed %d: areas %d..%d imbalance %.3f (best %.3f, grown %d..%d), %d "
      "sweeps, %d transfers (%d squares)%s%s\n",
      name, agents, int(seed), m.min_area, m.max_area, m.imbalance, best, grown.min_area,
      grown.max_area, d.potts.high_temperature_sweeps, d.potts.piece_transfers,
      int(d.potts.squares_carried), d.potts.equalized ? "" : ", not equalized",
      enclosed ? ", enclosed" : "");
  if (paper_sampler) {
    EXPECT_EQ(d.potts.piece_transfers, 0);
  }
  EXPECT_TRUE(m.contiguous);
  EXPECT_EQ(m.unclaimed_free_squares, 0);
  EXPECT_GE(m.imbalance, best - 1e-12);
  EXPECT_LE(d.potts.high_temperature_sweeps, config.potts.max_high_temperature_sweeps);
  // Constraint 2: no region gives squares away at or below the optimal area.
  EXPECT_GE(m.min_area, std::min(grown.min_area, int(std::floor(d.potts.optimal_area))));
  ++runs->runs;
  runs->imbalances.push_back(m.imbalance);
  runs->worst_imbalance = std::max(runs->worst_imbalance, m.imbalance);
  if (d.potts.equalized) {
    runs->worst_equalized_spread = std::max(runs->worst_equalized_spread, m.max_area - m.min_area);
    runs->worst_equalized_imbalance = std::max(runs->worst_equalized_imbalance, m.imbalance);
  } else {
    ++runs->stalled;
    if (check_stalls) {
      EXPECT_TRUE(enclosed);
    }
  }
  return m;
}

void summarize(const char* what, Runs runs) {
  std::sort(runs.imbalances.begin(), runs.imbalances.end());
  std::printf(
      "%s: %d runs, %d stalled; imbalance median %.3f, worst %.3f; equalized runs: worst "
      "imbalance %.3f, worst spread %d\n",
      what, runs.runs, runs.stalled, runs.imbalances[runs.imbalances.size() / 2],
      runs.worst_imbalance, runs.worst_equalized_imbalance, runs.worst_equalized_spread);
}

// The tiny plans (19 and 20 squares) against their best partitions. Up to 6 agents (three
// squares or more each) the imbalance stays within twice the best (measured over seeds 1-8: at
// most 1.8 times, 5 agents in three 2 x 3 rooms). With 7-10 agents a region holds 2 or 3
// squares, the optimal area is fractional, and constraint 2 lets every region of 2 or 3 squares
// give one away, even in the smoothing phase: areas drift to 1..8 (4 times the best), which is
// only reported here. The piece transfers change little here (19 stalls of 216 against the
// paper sampler's 22; worst 7 against 8).
TEST(BottleneckPlans, TinyPlansAgainstTheBestPartition) {
  const std::vector<BottleneckCase> cases{
      {"two 3x3 rooms, corridor 2", roomChain(2, 3, 3, 2, 1)},
      {"two 3x3 rooms, corridor 1 at a corner", roomChain(2, 3, 3, 1, 0)},
      {"three 2x3 rooms, corridors 1", roomChain(3, 2, 3, 1, 1)}};
  for (const bool paper_sampler : {true, false}) {
    Runs runs;
    for (const BottleneckCase& c : cases)
      for (int agents = 2; agents <= 10; ++agents) {
        const double best = bestImbalance(c.plan, agents);
        for (std::uint64_t seed = 1; seed <= 8; ++seed) {
          const PartitionMetrics m =
              deployAndCheck(c.name, c.plan, agents, seed, best, paper_sampler, false, &runs);
          if (agents <= 6) {
            EXPECT_LE(m.imbalance, 2.0 * best) << c.name << ", " << agents;
          }
        }
      }
    summarize(paper_sampler ? "tiny plans, paper's sampler" : "tiny plans", runs);
  }
}

// The larger plans (205 to 221 squares) against the least imbalance ceil(N/n) / floor(N/n),
// which they reach: each has a path through all its squares (its rooms are grid rectangles with
// an even number of squares, entered and left on squares of opposite colour, which is what a
// rectangle needs for such a path, Itai, Papadimitriou and Szwarcfiter 1982), and cutting that
// path into runs of floor or ceil(N/n) squares gives contiguous regions.
//  - When the high-temperature phase equalizes (spread of one square at most), smoothing only
//    moves squares out of regions above the optimal area, as on the paper's maps
//    (test_potts.cpp), and the same bound holds: a spread of at most 12 squares and an
//    imbalance of at most 1.25 (measured over seeds 1-8: 5 squares, 1.227).
//  - It can stall, and then it is a true dead end, checked at every stall: the smallest region
//    is enclosed by regions that may not give it a square, because each square next to it is a
//    cut square of its region. That is a region cannot cross a bottleneck: a region passing
//    through a room along one side, a strip one square wide from corridor to corridor, shuts
//    in the region of that room; a flip would cut the strip. Measured over seeds 1-8: 12 of 288
//    runs stall, 10 in the chain of six rooms entered at their corners (3-7 agents) and 2 in
//    the chain of four (5 agents), imbalance up to 3.93 (30 against 118 squares: the room less its
//    strip, against the rest). Asserted: at most one run in ten stalls. The office's 18.3 at 0.5 m
//    squares (docs/benchmarks.md) is the same dead end.
//  - With the piece transfers (PottsConfig::stall_sweeps_before_piece_transfers, the default),
//    the shut-in region takes the strip and the part of the other region cut off with it. 5 of
//    the 288 runs still stall (7 agents in the chain of six, 30 against at most 37 squares; 5
//    agents in the chain of four, 50 against 55-56): the worst imbalance of all runs is 1.233,
//    within the bound asserted for equalized runs.
constexpr int kMaxEqualizedSpread = 12;
constexpr double kMaxEqualizedImbalance = 1.25;

std::vector<BottleneckCase> largerPlans() {
  return {{"two 10x10 rooms, corridor 5", roomChain(2, 10, 10, 5, 5)},
          {"two 10x10 rooms, corridor 1 at a corner", roomChain(2, 10, 10, 1, 0)},
          {"chain of four 8x8 rooms, corridors 3", roomChain(4, 8, 8, 3, 4)},
          {"chain of six 6x6 rooms, corridors 1", roomChain(6, 6, 6, 1, 0)}};
}

TEST(BottleneckPlans, RoomsThroughOneSquareCorridors) {
  const std::vector<BottleneckCase> cases = largerPlans();
  for (const bool paper_sampler : {true, false}) {
    Runs runs;
    for (const BottleneckCase& c : cases)
      for (int agents = 2; agents <= 10; ++agents) {
        const double best = lowerBoundImbalance(c.plan.freeCount(), agents);
        for (std::uint64_t seed = 1; seed <= 8; ++seed)
          (void)deployAndCheck(c.name, c.plan, agents, seed, best, paper_sampler, paper_sampler,
                               &runs);
      }
    summarize(paper_sampler ? "larger plans, paper's sampler" : "larger plans", runs);
    EXPECT_LE(runs.worst_equalized_spread, kMaxEqualizedSpread);
    EXPECT_LE(runs.worst_equalized_imbalance, kMaxEqualizedImbalance);
    EXPECT_LE(10 * runs.stalled, runs.runs);
    if (!paper_sampler) {
      EXPECT_LE(runs.worst_imbalance, kMaxEqualizedImbalance);
    }
  }
}

// The distributed sampler (distributed_potts.h) on the same larger plans, its messages through
// the unreliable channel of test_distributed_potts.cpp and every delivery checked
// (support/potts_fleet_checker.h). Its piece transfers are one offer of the square with the
// pieces it cuts off. Measured over seeds 1-4 (144 runs): without them 15 runs end with a
// spread above one square, worst imbalance 8.2; with them 8, worst 1.368 (9 agents in two
// 10 x 10 rooms: 100 squares in four regions on one side, 105 in five on the other, and the
// region at the corridor's mouth, 24 squares, may give its square there only with the square
// behind it, to a region of 22: not smaller than 24 once done). Asserted: at most one run in
// ten not equalized and a worst imbalance of 1.4.
constexpr double kMaxDistributedImbalance = 1.4;

TEST(BottleneckPlans, DistributedSamplerThroughOneSquareCorridors) {
  const std::vector<BottleneckCase> cases = largerPlans();
  for (const bool paper_sampler : {true, false}) {
    Runs runs;
    long transfers = 0;
    for (const BottleneckCase& c : cases)
      for (int agents = 2; agents <= 10; ++agents)
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
          SCOPED_TRACE(std::string(c.name) + ", " + std::to_string(agents) + " agents, seed " +
                       std::to_string(seed) + (paper_sampler ? ", paper's sampler" : ""));
          DeploymentConfig deployment;
          deployment.seed = seed;
          DistributedPottsConfig config;
          if (paper_sampler) config.potts.stall_sweeps_before_piece_transfers = -1;
          const Deployment start = startDeployment(c.plan, agents, deployment);
          test::PottsFleetChecker checker(start.region, start.grown);
          const InProcessPottsRun run = runInProcessPotts(
              c.plan, agents, deployment, config, test::unreliableChannel(seed), 20000,
              [&](const std::vector<DistributedPottsNode>& nodes, const PottsMessage* m, int) {
                checker.check(nodes, m);
                if (::testing::Test::HasFatalFailure())
                  throw std::runtime_error("invariant broken");
              });
          ASSERT_TRUE(run.agreed);
          EXPECT_EQ(run.partition.label, checker.labels());
          const PartitionMetrics m = measurePartition(run.start.region, run.partition);
          EXPECT_TRUE(m.contiguous);
          EXPECT_EQ(m.unclaimed_free_squares, 0);
          if (paper_sampler) {
            EXPECT_EQ(checker.pieceTransfers(), 0);
          }
          transfers += checker.pieceTransfers();
          ++runs.runs;
          runs.imbalances.push_back(m.imbalance);
          runs.worst_imbalance = std::max(runs.worst_imbalance, m.imbalance);
          if (m.max_area - m.min_area > config.potts.equalized_area_spread) {
            ++runs.stalled;
          } else {
            runs.worst_equalized_spread =
                std::max(runs.worst_equalized_spread, m.max_area - m.min_area);
            runs.worst_equalized_imbalance = std::max(runs.worst_equalized_imbalance, m.imbalance);
          }
          std::printf("%s %2d agents seed %d: distributed, areas %d..%d imbalance %.3f, %d "
                      "rounds, %ld piece transfers\n",
                      c.name, agents, int(seed), m.min_area, m.max_area, m.imbalance, run.rounds,
                      checker.pieceTransfers());
        }
    summarize(paper_sampler ? "larger plans, distributed, paper's sampler"
                            : "larger plans, distributed",
              runs);
    std::printf("piece transfers: %ld\n", transfers);
    if (!paper_sampler) {
      EXPECT_LE(10 * runs.stalled, runs.runs);
      EXPECT_LE(runs.worst_imbalance, kMaxDistributedImbalance);
    }
  }
}

}  // namespace
}  // namespace hobos::deploy
