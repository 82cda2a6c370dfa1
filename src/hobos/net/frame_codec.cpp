#include "hobos/net/frame_codec.h"

#include <sodium.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "hobos/net/hobosnet.pb.h"

namespace hobos::net {
namespace {

static_assert(kFrameTagBytes == crypto_auth_BYTES);
static_assert(FleetAuthKey::kBytes == crypto_auth_KEYBYTES);

// libsodium must be initialised once before use; sodium_init is idempotent and thread-safe.
void ensureSodium() {
  static const int ready = sodium_init();
  (void)ready;
}

// ---- plain data -> protobuf ----

void toProto(const NetAddress& a, wire::Address* out) {
  out->set_host(a.host);
  out->set_port(a.port);
}
void toProto(const Vec3d& v, wire::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}
void toProto(const MessageId& id, wire::MessageId* out) {
  out->set_source(id.source);
  out->set_sequence(id.sequence);
}
void toProto(const FleetItemKey& key, wire::FleetItemKey* out) {
  out->set_origin(key.origin);
  out->set_item(key.item);
  out->set_version(key.version);
}

void toProto(const DirectedMessage& m, wire::Directed* out) {
  toProto(m.id, out->mutable_id());
  out->set_destination(m.destination);
  out->set_hops(m.hops);
  out->set_ttl_s(m.ttl_s);
  if (const auto* info = std::get_if<GeneralInfo>(&m.body)) {
    auto* p = out->mutable_general_info();
    toProto(info->source_position_world, p->mutable_source_position());
    p->set_objects_known(info->objects_known);
    p->set_objects_digest(info->objects_digest);
    p->set_timestamp_s(info->timestamp_s);
  } else if (std::holds_alternative<ObjectsQuery>(m.body)) {
    out->mutable_objects_query();
  } else if (const auto* found = std::get_if<ObjectsFound>(&m.body)) {
    auto* p = out->mutable_objects_found();
    for (const FoundObject& o : found->objects) {
      auto* po = p->add_objects();
      po->set_id(o.id);
      po->set_finder(o.finder);
      toProto(o.location_world, po->mutable_location());
    }
  } else if (const auto* receipt = std::get_if<Receipt>(&m.body)) {
    toProto(receipt->acknowledged, out->mutable_receipt()->mutable_acknowledged());
  } else if (const auto* app = std::get_if<AppPayload>(&m.body)) {
    out->mutable_app_payload()->set_data(app->data.data(), app->data.size());
  }
}

wire::Envelope toProto(const WireMessage& message) {
  wire::Envelope e;
  e.set_sender(message.sender);
  std::visit(
      [&](const auto& body) {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, Discovery>) {
          toProto(body.sender_address, e.mutable_discovery()->mutable_sender_address());
        } else if constexpr (std::is_same_v<T, DiscoveryAck>) {
          toProto(body.sender_address, e.mutable_discovery_ack()->mutable_sender_address());
        } else if constexpr (std::is_same_v<T, DirectedMessage>) {
          toProto(body, e.mutable_directed());
        } else if constexpr (std::is_same_v<T, FleetItem>) {
          auto* p = e.mutable_fleet_item();
          toProto(body.key, p->mutable_key());
          p->set_hops(body.hops);
          p->set_payload(body.payload.data(), body.payload.size());
        } else if constexpr (std::is_same_v<T, FleetSummary>) {
          auto* p = e.mutable_fleet_summary();
          for (const FleetItemKey& key : body.held) toProto(key, p->add_held());
          p->set_reply_requested(body.reply_requested);
          p->set_incarnation(body.incarnation);
          p->set_news_only(body.news_only);
          for (const FleetItemKey& key : body.final_hop) toProto(key, p->add_final_hop());
        } else if constexpr (std::is_same_v<T, FleetRequest>) {
          auto* p = e.mutable_fleet_request();
          for (const FleetItemKey& key : body.keys) toProto(key, p->add_keys());
        } else if constexpr (std::is_same_v<T, PositionUpdate>) {
          auto* p = e.mutable_position();
          p->set_sequence(body.sequence);
          p->set_payload(body.payload.data(), body.payload.size());
        }
      },
      message.body);
  return e;
}

// ---- protobuf -> plain data; nullopt for anything a peer cannot have meant ----

std::optional<NetAddress> fromProto(const wire::Address& a) {
  if (a.host().empty() || a.host().size() > 255 || a.port() == 0 || a.port() > 0xFFFF)
    return std::nullopt;
  for (const char c : a.host())  // a host name or an IP address: printable ASCII
    if (c <= ' ' || c > '~') return std::nullopt;
  return NetAddress{a.host(), static_cast<std::uint16_t>(a.port())};
}
std::optional<Vec3d> fromProto(const wire::Vector3& v) {
  const Vec3d out(v.x(), v.y(), v.z());
  if (!out.allFinite()) return std::nullopt;
  return out;
}
MessageId fromProto(const wire::MessageId& id) { return {id.source(), id.sequence()}; }
FleetItemKey fromProto(const wire::FleetItemKey& key) {
  return {key.origin(), key.item(), key.version()};
}
std::vector<std::uint8_t> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

std::optional<DirectedBody> fromProtoBody(const wire::Directed& d) {
  switch (d.body_case()) {
    case wire::Directed::kGeneralInfo: {
      const auto& p = d.general_info();
      const auto position = fromProto(p.source_position());
      if (!position || !std::isfinite(p.timestamp_s())) return std::nullopt;
      return GeneralInfo{*position, p.objects_known(), p.objects_digest(), p.timestamp_s()};
    }
    case wire::Directed::kObjectsQuery:
      return ObjectsQuery{};
    case wire::Directed::kObjectsFound: {
      ObjectsFound found;
      for (const auto& po : d.objects_found().objects()) {
        const auto location = fromProto(po.location());
        if (!location) return std::nullopt;
        found.objects.push_back({po.id(), po.finder(), *location});
      }
      return found;
    }
    case wire::Directed::kReceipt:
      return Receipt{fromProto(d.receipt().acknowledged())};
    case wire::Directed::kAppPayload:
      return AppPayload{bytesOf(d.app_payload().data())};
    case wire::Directed::BODY_NOT_SET:
      break;
  }
  return std::nullopt;
}

std::optional<WireBody> fromProtoBody(const wire::Envelope& e) {
  switch (e.body_case()) {
    case wire::Envelope::kDiscovery: {
      const auto address = fromProto(e.discovery().sender_address());
      if (!address) return std::nullopt;
      return Discovery{*address};
    }
    case wire::Envelope::kDiscoveryAck: {
      const auto address = fromProto(e.discovery_ack().sender_address());
      if (!address) return std::nullopt;
      return DiscoveryAck{*address};
    }
    case wire::Envelope::kDirected: {
      const auto& d = e.directed();
      auto body = fromProtoBody(d);
      if (!body || !std::isfinite(d.ttl_s()) || d.ttl_s() < 0.0) return std::nullopt;
      return DirectedMessage{fromProto(d.id()), d.destination(), d.hops(), d.ttl_s(),
                             std::move(*body)};
    }
    case wire::Envelope::kFleetItem: {
      const auto& p = e.fleet_item();
      return FleetItem{fromProto(p.key()), p.hops(), bytesOf(p.payload())};
    }
    case wire::Envelope::kFleetSummary: {
      FleetSummary summary;
      summary.held.reserve(e.fleet_summary().held_size());
      for (const auto& key : e.fleet_summary().held()) summary.held.push_back(fromProto(key));
      summary.reply_requested = e.fleet_summary().reply_requested();
      summary.incarnation = e.fleet_summary().incarnation();
      summary.news_only = e.fleet_summary().news_only();
      for (const auto& key : e.fleet_summary().final_hop())
        summary.final_hop.push_back(fromProto(key));
      return summary;
    }
    case wire::Envelope::kFleetRequest: {
      FleetRequest request;
      for (const auto& key : e.fleet_request().keys()) request.keys.push_back(fromProto(key));
      return request;
    }
    case wire::Envelope::kPosition:
      return PositionUpdate{e.position().sequence(), bytesOf(e.position().payload())};
    case wire::Envelope::BODY_NOT_SET:
      break;
  }
  return std::nullopt;
}

void putLength(std::vector<std::uint8_t>& frame, std::uint32_t length) {
  for (int i = 0; i < 4; ++i) frame[i] = std::uint8_t(length >> (8 * i));
}

}  // namespace

std::string_view toString(FrameDrop reason) {
  switch (reason) {
    case FrameDrop::kWrongLength:
      return "wrong length";
    case FrameDrop::kUnknownVersion:
      return "unknown version";
    case FrameDrop::kBadTag:
      return "bad tag";
    case FrameDrop::kGarbage:
      return "garbage";
    case FrameDrop::kOwnFrame:
      return "own frame";
  }
  return "?";
}

std::vector<std::uint8_t> sealFrame(std::uint8_t version, std::span<const std::uint8_t> body,
                                    const FleetAuthKey& key) {
  ensureSodium();
  std::vector<std::uint8_t> frame(kFrameOverheadBytes + body.size());
  putLength(frame, static_cast<std::uint32_t>(frame.size() - kFrameLengthBytes));
  frame[kFrameLengthBytes] = version;
  if (!body.empty()) std::memcpy(frame.data() + kFrameLengthBytes + 1, body.data(), body.size());
  const std::size_t signed_bytes = frame.size() - kFrameTagBytes;
  crypto_auth(frame.data() + signed_bytes, frame.data(), signed_bytes, key.bytes().data());
  return frame;
}

std::vector<std::uint8_t> encodeFrame(const WireMessage& message, const FleetAuthKey& key) {
  const std::string body = toProto(message).SerializeAsString();
  return sealFrame(kFrameVersion,
                   std::span(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()), key);
}

std::optional<std::size_t> announcedFrameBytes(std::span<const std::uint8_t> prefix) {
  if (prefix.size() < kFrameLengthBytes) return std::nullopt;
  std::uint32_t length = 0;
  for (int i = 0; i < 4; ++i) length |= std::uint32_t(prefix[i]) << (8 * i);
  return kFrameLengthBytes + std::size_t{length};
}

DecodedFrame decodeFrame(std::span<const std::uint8_t> frame, const FleetAuthKey& key,
                         std::size_t max_frame_bytes) {
  auto drop = [](FrameDrop reason) { return DecodedFrame{std::nullopt, reason}; };
  if (frame.size() < kFrameOverheadBytes || frame.size() > max_frame_bytes)
    return drop(FrameDrop::kWrongLength);
  if (announcedFrameBytes(frame) != frame.size()) return drop(FrameDrop::kWrongLength);
  if (frame[kFrameLengthBytes] != kFrameVersion) return drop(FrameDrop::kUnknownVersion);
  ensureSodium();
  const std::size_t signed_bytes = frame.size() - kFrameTagBytes;
  if (crypto_auth_verify(frame.data() + signed_bytes, frame.data(), signed_bytes,
                         key.bytes().data()) != 0)
    return drop(FrameDrop::kBadTag);
  const std::size_t body_bytes = signed_bytes - kFrameLengthBytes - 1;
  if (body_bytes > std::size_t(std::numeric_limits<int>::max())) return drop(FrameDrop::kGarbage);
  wire::Envelope envelope;
  if (!envelope.ParseFromArray(frame.data() + kFrameLengthBytes + 1, static_cast<int>(body_bytes)))
    return drop(FrameDrop::kGarbage);
  auto body = fromProtoBody(envelope);
  if (!body) return drop(FrameDrop::kGarbage);
  return DecodedFrame{WireMessage{envelope.sender(), std::move(*body)}, FrameDrop::kGarbage};
}

}  // namespace hobos::net
