#pragma once
// The messages of the distributed Potts model (distributed_potts.h, which documents the
// protocol) and their compact byte encoding. Plain values; nothing here knows a network.
//
// Encoding (all integers unsigned LEB128 varints, at most 5 bytes for 32 bits):
//   byte 0   kPottsMessageFormat
//   byte 1   kind: 1 SquareOffer, 2 OfferReply, 3 RegionState
//   SquareOffer  offer, resolved_below, giver, taker, square, version, giver_area, carried
//                count, then per carried square: square, version
//   OfferReply   offer, giver, taker, square, accepted (0 or 1)
//   RegionState  region, state_version, phase (0 high, 1 low, 2 done), pending_offers,
//                sweeps, runs, then per run of consecutive squares (in increasing order):
//                gap from the end of the previous run (from 0 for the first), length - 1
// Nothing may follow the last field. Decoding checks every byte and throws InputError,
// naming the field, for anything else; it never reads past the input.

#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace hobos::deploy {

// 2: offers carry the pieces a piece transfer cuts off (format 1 had no carried squares).
inline constexpr std::uint8_t kPottsMessageFormat = 2;

// A square and the version it will have once taken.
struct VersionedSquare {
  std::int32_t square = 0;
  std::uint32_t version = 0;
  friend bool operator==(const VersionedSquare&, const VersionedSquare&) = default;
};

// A square of the giver's region handed to a neighbouring region (the taker), to be accepted
// or refused. The giver keeps the square, as offered, until the reply.
struct SquareOffer {
  std::uint32_t offer = 0;  // the giver's number for it, from 1 up (resends keep it)
  // Every offer of the giver numbered below this has its reply: the taker may forget them.
  std::uint32_t resolved_below = 0;
  std::int32_t giver = 0;
  std::int32_t taker = 0;
  std::int32_t square = 0;       // row-major index in the floor plan
  std::uint32_t version = 0;     // how many times the square has changed region, once taken
  std::uint32_t giver_area = 0;  // the giver's region, squares on offer included, when sent
  // A piece transfer (PottsConfig::stall_sweeps_before_piece_transfers): the squares the
  // offer cuts off the giver's region, taken or refused with `square` as one. Empty for the
  // offer of one square.
  std::vector<VersionedSquare> carried = {};
  friend bool operator==(const SquareOffer&, const SquareOffer&) = default;
};

// The taker's decision on an offer; the same decision for every copy of the offer.
struct OfferReply {
  std::uint32_t offer = 0;
  std::int32_t giver = 0;
  std::int32_t taker = 0;
  std::int32_t square = 0;
  bool accepted = false;
  friend bool operator==(const OfferReply&, const OfferReply&) = default;
};

// Where a node is in the paper's schedule: high temperature, low temperature, finished.
enum class PottsNodePhase : std::uint8_t { kHighTemperature = 0, kLowTemperature = 1, kDone = 2 };

// A region's state as its node holds it, for every other node. A node's states are numbered
// (state_version) and never change once sent: a larger number is a later state.
struct RegionState {
  std::int32_t region = 0;
  std::uint32_t state_version = 0;
  PottsNodePhase phase = PottsNodePhase::kHighTemperature;
  std::uint32_t pending_offers = 0;   // squares on offer, not yet answered (listed too)
  std::uint32_t sweeps = 0;           // sweeps made so far (both temperatures)
  std::vector<std::int32_t> squares;  // the region's squares (on offer too), increasing
  friend bool operator==(const RegionState&, const RegionState&) = default;
};

using PottsMessage = std::variant<SquareOffer, OfferReply, RegionState>;

[[nodiscard]] std::vector<std::uint8_t> encodePottsMessage(const PottsMessage& message);
// Throws InputError for bytes that are not one whole message of this format, or that name a
// square at or beyond `plan_squares` (which bounds what a message may make the reader hold).
[[nodiscard]] PottsMessage decodePottsMessage(std::span<const std::uint8_t> bytes,
                                              std::int32_t plan_squares);

// "offer 3 of region 1 to region 2: square 507" and the like, for logs and test messages.
[[nodiscard]] std::string describe(const PottsMessage& message);

}  // namespace hobos::deploy
