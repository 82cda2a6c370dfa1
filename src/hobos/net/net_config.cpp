#include "hobos/net/net_config.h"

#include <cmath>

namespace hobos::net {
namespace {

bool positiveFinite(double value) { return std::isfinite(value) && value > 0.0; }

bool fail(std::string* error, const std::string& what) {
  if (error != nullptr) *error = "NetConfig: " + what;
  return false;
}

}  // namespace

bool NetConfig::isValid(std::string* error) const {
  if (!positiveFinite(connected_ttl_s)) return fail(error, "connected_ttl_s must be > 0");
  if (!positiveFinite(message_ttl_s)) return fail(error, "message_ttl_s must be > 0");
  if (!positiveFinite(resend_after_s)) return fail(error, "resend_after_s must be > 0");
  if (!positiveFinite(discovery_interval_s)) return fail(error, "discovery_interval_s must be > 0");
  if (fleet_max_hops == 1)
    return fail(error, "fleet_max_hops must be 0 (unlimited) or >= 2 (1 would forward nothing)");
  if (!positiveFinite(summary_retry_s)) return fail(error, "summary_retry_s must be > 0");
  if (!positiveFinite(fleet_request_timeout_s))
    return fail(error, "fleet_request_timeout_s must be > 0");
  if (tick_budget_bytes == 0) return fail(error, "tick_budget_bytes must be > 0");
  if (max_frame_bytes < 64) return fail(error, "max_frame_bytes must be >= 64");
  if (max_frame_bytes > 0xFFFFFFFFu) return fail(error, "max_frame_bytes must fit 32 bits");
  if (!positiveFinite(seen_id_memory_s) || seen_id_memory_s < message_ttl_s)
    return fail(error, "seen_id_memory_s must be finite and >= message_ttl_s");
  if (max_stored_messages == 0) return fail(error, "max_stored_messages must be > 0");
  return true;
}

}  // namespace hobos::net
