#include "hobos/deploy/potts_messages.h"

#include <cassert>
#include <cstddef>
#include <limits>

#include "hobos/core/error.h"

namespace hobos::deploy {
namespace {

enum class Kind : std::uint8_t { kOffer = 1, kReply = 2, kState = 3 };

class Writer {
 public:
  void byte(std::uint8_t b) { out_.push_back(b); }
  void varint(std::uint32_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<std::uint8_t>(v));
  }
  void index(std::int32_t v) {
    assert(v >= 0);
    varint(static_cast<std::uint32_t>(v));
  }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  std::uint8_t byte(const char* field) {
    if (at_ >= bytes_.size()) fail(field, "the message ends before it");
    return bytes_[at_++];
  }
  std::uint32_t varint(const char* field) {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 35; shift += 7) {
      const std::uint8_t b = byte(field);
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) {
        if (v > std::numeric_limits<std::uint32_t>::max()) fail(field, "exceeds 32 bits");
        return static_cast<std::uint32_t>(v);
      }
    }
    fail(field, "a varint longer than 5 bytes");
  }
  std::int32_t index(const char* field) {
    const std::uint32_t v = varint(field);
    if (v > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max()))
      fail(field, "exceeds 2^31 - 1");
    return static_cast<std::int32_t>(v);
  }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - at_; }
  void end() const {
    if (at_ != bytes_.size())
      throw InputError("Potts message: " + std::to_string(bytes_.size() - at_) +
                       " bytes after its last field");
  }
  [[noreturn]] void fail(const char* field, const std::string& why) const {
    throw InputError(std::string("Potts message: ") + field + " at byte " + std::to_string(at_) +
                     ": " + why);
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::vector<std::uint8_t> encodePottsMessage(const PottsMessage& message) {
  Writer w;
  w.byte(kPottsMessageFormat);
  if (const auto* o = std::get_if<SquareOffer>(&message)) {
    w.byte(static_cast<std::uint8_t>(Kind::kOffer));
    w.varint(o->offer);
    w.varint(o->resolved_below);
    w.index(o->giver);
    w.index(o->taker);
    w.index(o->square);
    w.varint(o->version);
    w.varint(o->giver_area);
    w.varint(static_cast<std::uint32_t>(o->carried.size()));
    for (const VersionedSquare& c : o->carried) {
      w.index(c.square);
      w.varint(c.version);
    }
  } else if (const auto* r = std::get_if<OfferReply>(&message)) {
    w.byte(static_cast<std::uint8_t>(Kind::kReply));
    w.varint(r->offer);
    w.index(r->giver);
    w.index(r->taker);
    w.index(r->square);
    w.byte(r->accepted ? 1 : 0);
  } else {
    const auto& s = std::get<RegionState>(message);
    w.byte(static_cast<std::uint8_t>(Kind::kState));
    w.index(s.region);
    w.varint(s.state_version);
    w.byte(static_cast<std::uint8_t>(s.phase));
    w.varint(s.pending_offers);
    w.varint(s.sweeps);
    // Runs of consecutive squares.
    std::vector<std::pair<std::int32_t, std::int32_t>> runs;  // first, length
    for (std::size_t k = 0; k < s.squares.size(); ++k) {
      assert(s.squares[k] >= 0 && (k == 0 || s.squares[k] > s.squares[k - 1]));
      if (!runs.empty() && runs.back().first + runs.back().second == s.squares[k])
        ++runs.back().second;
      else
        runs.emplace_back(s.squares[k], 1);
    }
    w.varint(static_cast<std::uint32_t>(runs.size()));
    std::int32_t end = 0;
    for (const auto& [first, length] : runs) {
      w.index(first - end);
      w.index(length - 1);
      end = first + length;
    }
  }
  return w.take();
}

PottsMessage decodePottsMessage(std::span<const std::uint8_t> bytes, std::int32_t plan_squares) {
  Reader r(bytes);
  auto square = [&](const char* field) {
    const std::int32_t q = r.index(field);
    if (q >= plan_squares)
      r.fail(field, "beyond the plan's " + std::to_string(plan_squares) + " squares");
    return q;
  };
  const std::uint8_t format = r.byte("format");
  if (format != kPottsMessageFormat)
    throw InputError("Potts message: format " + std::to_string(format) + ", this node reads " +
                     std::to_string(kPottsMessageFormat));
  const std::uint8_t kind = r.byte("kind");
  switch (static_cast<Kind>(kind)) {
    case Kind::kOffer: {
      SquareOffer o;
      o.offer = r.varint("offer");
      o.resolved_below = r.varint("resolved_below");
      o.giver = r.index("giver");
      o.taker = r.index("taker");
      o.square = square("square");
      o.version = r.varint("version");
      o.giver_area = r.varint("giver_area");
      const std::uint32_t carried = r.varint("carried");
      // Each carried square takes at least two bytes, and none is beyond the plan.
      if (carried > r.remaining() / 2 || carried >= static_cast<std::uint32_t>(plan_squares))
        r.fail("carried", "more squares than the bytes or the plan can hold");
      o.carried.resize(carried);
      for (VersionedSquare& c : o.carried) {
        c.square = square("carried square");
        c.version = r.varint("carried version");
      }
      r.end();
      return o;
    }
    case Kind::kReply: {
      OfferReply o;
      o.offer = r.varint("offer");
      o.giver = r.index("giver");
      o.taker = r.index("taker");
      o.square = square("square");
      const std::uint8_t accepted = r.byte("accepted");
      if (accepted > 1) r.fail("accepted", "neither 0 nor 1");
      o.accepted = accepted == 1;
      r.end();
      return o;
    }
    case Kind::kState: {
      RegionState s;
      s.region = r.index("region");
      s.state_version = r.varint("state_version");
      const std::uint8_t phase = r.byte("phase");
      if (phase > static_cast<std::uint8_t>(PottsNodePhase::kDone)) r.fail("phase", "unknown");
      s.phase = static_cast<PottsNodePhase>(phase);
      s.pending_offers = r.varint("pending_offers");
      s.sweeps = r.varint("sweeps");
      const std::uint32_t runs = r.varint("runs");
      // Each run takes at least two bytes: a count beyond that is a lie, not an allocation.
      if (runs > r.remaining() / 2) r.fail("runs", "more runs than the bytes can hold");
      std::int64_t end = 0;
      for (std::uint32_t k = 0; k < runs; ++k) {
        const std::int64_t first = end + r.index("run gap");
        const std::int64_t length = std::int64_t{r.index("run length")} + 1;
        // Within the plan, so a message never holds more squares than the plan has.
        if (first + length > plan_squares)
          r.fail("run length", "squares beyond the plan's " + std::to_string(plan_squares));
        for (std::int64_t q = first; q < first + length; ++q)
          s.squares.push_back(static_cast<std::int32_t>(q));
        end = first + length;
      }
      r.end();
      return s;
    }
  }
  throw InputError("Potts message: unknown kind " + std::to_string(kind));
}

std::string describe(const PottsMessage& message) {
  if (const auto* o = std::get_if<SquareOffer>(&message))
    return "offer " + std::to_string(o->offer) + " of region " + std::to_string(o->giver) +
           " to region " + std::to_string(o->taker) + ": square " + std::to_string(o->square) +
           " (version " + std::to_string(o->version) + ")" +
           (o->carried.empty() ? ""
                               : " carrying " + std::to_string(o->carried.size()) + " squares");
  if (const auto* r = std::get_if<OfferReply>(&message))
    return std::string(r->accepted ? "acceptance" : "refusal") + " of offer " +
           std::to_string(r->offer) + " of region " + std::to_string(r->giver) + " by region " +
           std::to_string(r->taker) + ": square " + std::to_string(r->square);
  const auto& s = std::get<RegionState>(message);
  return "state " + std::to_string(s.state_version) + " of region " + std::to_string(s.region) +
         ": " + std::to_string(s.squares.size()) + " squares, " + std::to_string(s.pending_offers) +
         " on offer";
}

}  // namespace hobos::deploy
