// The distributed Potts model (distributed_potts.h): N nodes exchanging their messages as
// bytes through an in-process channel with delays, reordering, losses, duplicates and an
// outage, on the paper's two maps for 2..50 agents. At every delivery the fleet's partition
// (each square to the holder of its highest version) is checked against a shadow copy kept
// by the test (support/potts_fleet_checker.h): every region one 4-connected piece, every flip
// from a region larger than the optimal area (or a piece transfer that draws the areas
// together), the smallest region never shrinking; in the end every node holds the same
// partition, of the centralized model's quality (deployAgents, same seed). The codec: golden
// bytes, round trips, and garbage refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/connectivity.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/distributed_potts.h"
#include "hobos/deploy/in_process_potts.h"
#include "hobos/deploy/paper_floor_plans.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/deploy/potts_messages.h"
#include "support/potts_fleet_checker.h"

namespace hobos::deploy {
namespace {

FloorPlan paperMap(const std::string& name) {
  return name == "U" ? uShapedFloorPlan() : floorPlanWithHoles();
}

using test::PottsFleetChecker;
using test::unreliableChannel;

class DistributedPottsFleet : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(DistributedPottsFleet, ContiguousAtEveryStepAndAgreesAtCentralizedQuality) {
  const auto& [map, agents] = GetParam();
  const FloorPlan plan = paperMap(map);
  DeploymentConfig deployment;
  deployment.seed = 3;
  const Deployment centralized = deployAgents(plan, agents, deployment);
  DistributedPottsConfig config;
  config.potts = deployment.potts;
  PottsFleetChecker checker(centralized.region, centralized.grown);
  const InProcessPottsRun run = runInProcessPotts(
      plan, agents, deployment, config, unreliableChannel(7), 20000,
      [&](const std::vector<DistributedPottsNode>& nodes, const PottsMessage* m, int) {
        checker.check(nodes, m);
        if (::testing::Test::HasFatalFailure()) throw std::runtime_error("invariant broken");
      });
  // The same start as the centralized deployment.
  EXPECT_EQ(run.start.agent_squares, centralized.agent_squares);
  EXPECT_EQ(run.start.grown.label, centralized.grown.label);
  EXPECT_EQ(run.messages_rejected, 0);
  // Every node agreed, on the fleet's partition.
  ASSERT_TRUE(run.agreed) << run.rounds << " rounds";
  EXPECT_EQ(run.partition.label, checker.labels());
  const PartitionMetrics d = measurePartition(run.start.region, run.partition);
  const PartitionMetrics c = measurePartition(centralized.region, centralized.equalized);
  EXPECT_TRUE(d.contiguous);
  EXPECT_EQ(d.unclaimed_free_squares, 0);
  // The centralized tests' bound (test_potts.cpp), and within 3 squares of the centralized
  // spread on the same seed.
  EXPECT_LE(d.imbalance, 1.25);
  EXPECT_LE(d.max_area - d.min_area, 12);
  EXPECT_LE(d.max_area - d.min_area, c.max_area - c.min_area + 3);
  std::printf(
      "%s %d agents: distributed imbalance %.3f spread %d boundary %d in %d rounds, "
      "%lld messages (%lld lost), %lld bytes, %ld flips; centralized %.3f spread %d "
      "boundary %d\n",
      map.c_str(), agents, d.imbalance, d.max_area - d.min_area, d.boundary_length, run.rounds,
      static_cast<long long>(run.messages_sent), static_cast<long long>(run.messages_lost),
      static_cast<long long>(run.bytes_sent), checker.flips(), c.imbalance, c.max_area - c.min_area,
      c.boundary_length);
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, DistributedPottsFleet,
                         ::testing::Combine(::testing::Values("U", "holes"),
                                            ::testing::Values(2, 3, 5, 10, 20, 50)));

TEST(DistributedPottsFleet, PerfectChannelReplaysForASeed) {
  const FloorPlan plan = floorPlanWithHoles();
  DeploymentConfig deployment;
  deployment.seed = 5;
  const InProcessPottsRun a = runInProcessPotts(plan, 10, deployment, {}, {});
  const InProcessPottsRun b = runInProcessPotts(plan, 10, deployment, {}, {});
  ASSERT_TRUE(a.agreed);
  EXPECT_EQ(a.partition.label, b.partition.label);
  EXPECT_EQ(a.rounds, b.rounds);
  EXPECT_EQ(a.messages_lost, 0);
  EXPECT_TRUE(measurePartition(a.start.region, a.partition).contiguous);
}

TEST(DistributedPottsFleet, DelayZeroAndHeavyLossStillAgree) {
  const FloorPlan plan = uShapedFloorPlan();
  DeploymentConfig deployment;
  deployment.seed = 2;
  for (const auto& [min_delay, max_delay, loss] :
       {std::tuple{0, 0, 0.0}, std::tuple{0, 6, 0.3}, std::tuple{2, 10, 0.5}}) {
    ExchangeChannel channel;
    channel.min_delay_rounds = min_delay;
    channel.max_delay_rounds = max_delay;
    channel.loss = loss;
    channel.duplication = 0.3;
    const Deployment start = startDeployment(plan, 5, deployment);
    PottsFleetChecker checker(start.region, start.grown);
    const InProcessPottsRun run = runInProcessPotts(
        plan, 5, deployment, {}, channel, 50000,
        [&](const std::vector<DistributedPottsNode>& nodes, const PottsMessage* m, int) {
          checker.check(nodes, m);
          if (::testing::Test::HasFatalFailure()) throw std::runtime_error("invariant broken");
        });
    ASSERT_TRUE(run.agreed) << "delay " << min_delay << ".." << max_delay << " loss " << loss;
    EXPECT_EQ(run.partition.label, checker.labels());
    const PartitionMetrics m = measurePartition(run.start.region, run.partition);
    EXPECT_TRUE(m.contiguous);
    EXPECT_LE(m.imbalance, 1.25) << "loss " << loss;
  }
}

// ---- two neighbours, by hand

// A 4 x 1 corridor split in two: squares 0 1 | 2 3.
struct Corridor {
  FloorPlan plan{4, 1};
  Partition start{2, {0, 0, 1, 1}};
};

// The paper's constraints only (no taker rule, no routing).
DistributedPottsConfig paperOnly() {
  DistributedPottsConfig c;
  c.taker_at_most_optimal = false;
  c.route_to_smaller = false;
  return c;
}

TEST(DistributedPottsNode, AnOfferIsTakenOnceWhateverTheCopies) {
  Corridor c;
  DistributedPottsNode taker(c.plan, c.start, 1, paperOnly(), 1);
  const SquareOffer offer{1, 1, 0, 1, 1, 1};
  const auto first = taker.receive(offer);
  ASSERT_EQ(first.size(), 1u);
  const auto& reply = std::get<OfferReply>(first.front().message);
  EXPECT_TRUE(reply.accepted);
  EXPECT_EQ(taker.hold(1), SquareHold::kHeld);
  EXPECT_EQ(taker.version(1), 1u);
  EXPECT_EQ(taker.area(), 3);
  // A copy gets the same reply and changes nothing.
  const auto again = taker.receive(offer);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(std::get<OfferReply>(again.front().message), reply);
  EXPECT_EQ(taker.area(), 3);
  // Square 0 now borders the taker's region. Once the giver says it has the reply to offer 1
  // (resolved_below 2), copies of offer 1 are ignored.
  const auto later = taker.receive(SquareOffer{2, 2, 0, 1, 0, 1});
  EXPECT_TRUE(std::get<OfferReply>(later.front().message).accepted);
  EXPECT_EQ(taker.area(), 4);
  EXPECT_TRUE(taker.receive(offer).empty());
  EXPECT_EQ(taker.stats().squares_taken, 2);
}

TEST(DistributedPottsNode, TakesAboveTheOptimalAreaOnlyFromALargerRegion) {
  // A 6 x 1 corridor: squares 0 1 2 | 3 4 5, optimal area 3.
  FloorPlan plan(6, 1);
  const Partition start{2, {0, 0, 0, 1, 1, 1}};
  DistributedPottsNode taker(plan, start, 1, {}, 1);
  // At the optimal area it takes.
  EXPECT_TRUE(std::get<OfferReply>(taker.receive(SquareOffer{1, 1, 0, 1, 2, 1, 3}).front().message)
                  .accepted);
  EXPECT_EQ(taker.area(), 4);
  // Above it, only from a region larger by two squares or more.
  EXPECT_FALSE(std::get<OfferReply>(taker.receive(SquareOffer{2, 1, 0, 1, 1, 1, 5}).front().message)
                   .accepted);
  EXPECT_TRUE(std::get<OfferReply>(taker.receive(SquareOffer{3, 1, 0, 1, 1, 1, 6}).front().message)
                  .accepted);
  EXPECT_EQ(taker.area(), 5);
  // The paper's constraints alone take anything that borders the region.
  DistributedPottsNode paper(plan, Partition{2, {0, 0, 1, 1, 1, 1}}, 1, paperOnly(), 1);
  EXPECT_TRUE(std::get<OfferReply>(paper.receive(SquareOffer{1, 1, 0, 1, 1, 1, 2}).front().message)
                  .accepted);
}

TEST(DistributedPottsNode, RefusesASquareNotBorderingItsRegionOrAlreadyHeld) {
  Corridor c;
  DistributedPottsNode taker(c.plan, c.start, 1, {}, 1);
  // Square 0 touches only square 1, which is region 0's.
  EXPECT_FALSE(
      std::get<OfferReply>(taker.receive(SquareOffer{1, 1, 0, 1, 0, 1}).front().message).accepted);
  // Square 2 is its own.
  EXPECT_FALSE(
      std::get<OfferReply>(taker.receive(SquareOffer{2, 1, 0, 1, 2, 1}).front().message).accepted);
  EXPECT_EQ(taker.area(), 2);
}

TEST(DistributedPottsNode, TakesAPieceTransferAsOneOnlyIfItEndsSmallerThanTheGiverWas) {
  // An 8 x 1 corridor: squares 0..5 | 6 7.
  FloorPlan plan(8, 1);
  const Partition start{2, {0, 0, 0, 0, 0, 0, 1, 1}};
  DistributedPottsNode taker(plan, start, 1, {}, 1);
  // Square 5 with square 4: 2 + 2 < 6, taken, with the versions offered.
  const auto taken = taker.receive(SquareOffer{1, 1, 0, 1, 5, 1, 6, {{4, 3}}});
  EXPECT_TRUE(std::get<OfferReply>(taken.front().message).accepted);
  EXPECT_EQ(taker.area(), 4);
  EXPECT_EQ(taker.hold(4), SquareHold::kHeld);
  EXPECT_EQ(taker.version(4), 3u);
  EXPECT_EQ(taker.version(5), 1u);
  EXPECT_EQ(taker.stats().squares_taken, 2);
  // Square 3 with 2, 1 and 0 would leave the giver (4 squares) no larger: refused, nothing held.
  EXPECT_FALSE(std::get<OfferReply>(
                   taker.receive(SquareOffer{2, 1, 0, 1, 3, 1, 4, {{2, 1}, {1, 1}, {0, 1}}})
                       .front()
                       .message)
                   .accepted);
  EXPECT_EQ(taker.hold(2), SquareHold::kNotHeld);
  EXPECT_EQ(taker.area(), 4);
  // Carried squares that are not one piece with the square, or the square itself again.
  EXPECT_THROW((void)taker.receive(SquareOffer{3, 1, 0, 1, 3, 1, 9, {{1, 1}}}), InputError);
  EXPECT_THROW((void)taker.receive(SquareOffer{3, 1, 0, 1, 3, 1, 9, {{3, 1}}}), InputError);
  EXPECT_THROW((void)taker.receive(SquareOffer{3, 1, 0, 1, 3, 1, 9, {{8, 1}}}), InputError);
  EXPECT_EQ(taker.area(), 4);
}

TEST(DistributedPottsNode, MessagesThatCannotBeForItAreInputErrors) {
  Corridor c;
  DistributedPottsNode node(c.plan, c.start, 1, {}, 1);
  EXPECT_THROW((void)node.receive(SquareOffer{1, 1, 0, 0, 1, 1}), InputError);  // to region 0
  EXPECT_THROW((void)node.receive(SquareOffer{1, 1, 7, 1, 1, 1}), InputError);  // no region 7
  EXPECT_THROW((void)node.receive(SquareOffer{1, 1, 0, 1, 9, 1}), InputError);  // no square 9
  EXPECT_THROW((void)node.receive(OfferReply{1, 0, 1, 1, true}), InputError);   // not its offer
  RegionState state;
  state.region = 5;
  EXPECT_THROW((void)node.receive(state), InputError);
  EXPECT_EQ(node.area(), 2);
  EXPECT_EQ(node.hold(2), SquareHold::kHeld);
  // A start that does not fit the plan.
  EXPECT_THROW(DistributedPottsNode(c.plan, Partition{2, {0, 0, 1}}, 0, {}, 1), InputError);
  EXPECT_THROW(DistributedPottsNode(c.plan, c.start, 2, {}, 1), InputError);
}

// ---- the codec

TEST(PottsMessages, GoldenBytes) {
  EXPECT_EQ(encodePottsMessage(SquareOffer{3, 2, 1, 4, 300, 5, 9}),
            (std::vector<std::uint8_t>{2, 1, 3, 2, 1, 4, 0xAC, 0x02, 5, 9, 0}));
  EXPECT_EQ(encodePottsMessage(SquareOffer{3, 2, 1, 4, 300, 5, 9, {{301, 6}, {2, 1}}}),
            (std::vector<std::uint8_t>{2, 1, 3, 2, 1, 4, 0xAC, 0x02, 5, 9, 2, 0xAD, 0x02, 6, 2, 1}));
  EXPECT_EQ(encodePottsMessage(OfferReply{3, 1, 4, 300, true}),
            (std::vector<std::uint8_t>{2, 2, 3, 1, 4, 0xAC, 0x02, 1}));
  RegionState s;
  s.region = 2;
  s.state_version = 7;
  s.phase = PottsNodePhase::kLowTemperature;
  s.pending_offers = 1;
  s.sweeps = 40;
  s.squares = {5, 6, 7, 10, 11};  // runs (5, 3) and (10, 2)
  EXPECT_EQ(encodePottsMessage(s),
            (std::vector<std::uint8_t>{2, 3, 2, 7, 1, 1, 40, 2, 5, 2, 2, 1}));
}

TEST(PottsMessages, RoundTrip) {
  RegionState s;
  s.region = 49;
  s.state_version = 100000;
  s.phase = PottsNodePhase::kDone;
  s.sweeps = 4321;
  for (int q = 0; q < 2700; q += (q % 7 == 0 ? 3 : 1)) s.squares.push_back(q);
  for (const PottsMessage& m :
       {PottsMessage{SquareOffer{4000000000u, 12, 0, 49, 2699, 77, 1234}},
        PottsMessage{SquareOffer{5, 4, 3, 2, 1000, 7, 90, {{1001, 3}, {1002, 4000000000u}}}},
        PottsMessage{OfferReply{1, 3, 2, 0, false}}, PottsMessage{s}, PottsMessage{RegionState{}}})
    EXPECT_EQ(decodePottsMessage(encodePottsMessage(m), 2700), m) << describe(m);
}

TEST(PottsMessages, GarbageIsRefused) {
  RegionState s;
  s.region = 1;
  s.squares = {0, 1, 2, 40, 41};
  const std::vector<std::vector<std::uint8_t>> valid = {
      encodePottsMessage(SquareOffer{3, 2, 1, 4, 300, 5, 9}),
      encodePottsMessage(SquareOffer{3, 2, 1, 4, 30, 5, 9, {{31, 1}, {300, 2}}}),
      encodePottsMessage(OfferReply{3, 1, 4, 300, true}), encodePottsMessage(s)};
  for (const auto& bytes : valid) {
    // Every truncation and one byte too many.
    for (std::size_t n = 0; n < bytes.size(); ++n)
      EXPECT_THROW((void)decodePottsMessage(std::span(bytes).first(n), 2700), InputError) << n;
    auto longer = bytes;
    longer.push_back(0);
    EXPECT_THROW((void)decodePottsMessage(longer, 2700), InputError);
    // A square beyond the plan.
    EXPECT_THROW((void)decodePottsMessage(bytes, 41), InputError);
  }
  // The older format (no carried squares), an unknown kind, unknown phase, a reply neither
  // accepted nor refused, a varint of 6 bytes, a count of carried squares the bytes cannot
  // hold, a count of runs the bytes cannot hold, a run beyond the plan.
  for (const std::vector<std::uint8_t>& bad : std::vector<std::vector<std::uint8_t>>{
           {1, 1, 3, 2, 1, 4, 5, 5, 9},
           {2, 9},
           {2, 3, 2, 7, 3, 1, 40, 0},
           {2, 2, 3, 1, 4, 5, 2},
           {2, 1, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01, 2, 1, 4, 5, 5, 9, 0},
           {2, 1, 3, 2, 1, 4, 5, 5, 9, 3, 6, 1, 7, 1},
           {2, 3, 2, 7, 1, 1, 40, 0xFF, 0xFF, 0x03, 1, 1},
           {2, 3, 2, 7, 1, 1, 40, 1, 0xFF, 0xFF, 0x03, 0}})
    EXPECT_THROW((void)decodePottsMessage(bad, 2700), InputError);
  // Random bytes: refused or a message within the plan, never a crash.
  std::mt19937_64 rng(11);
  int refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> bytes(1 + rng() % 24);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    if (trial % 2 == 0) bytes[0] = kPottsMessageFormat;
    if (trial % 4 == 0 && bytes.size() > 1) bytes[1] = static_cast<std::uint8_t>(1 + rng() % 3);
    try {
      const PottsMessage m = decodePottsMessage(bytes, 2700);
      if (const auto* st = std::get_if<RegionState>(&m)) {
        for (const int q : st->squares) ASSERT_LT(q, 2700);
      }
      // A decoded message encodes back to bytes that decode to it.
      EXPECT_EQ(decodePottsMessage(encodePottsMessage(m), 2700), m);
    } catch (const InputError&) {
      ++refused;
    }
  }
  EXPECT_GT(refused, 15000);
}

}  // namespace
}  // namespace hobos::deploy
