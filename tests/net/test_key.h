#pragma once
// The fleet key of the tests (bytes 0, 1, ..., 31).

#include "hobos/net/fleet_auth_key.h"

namespace hobos::net::testing {

inline FleetAuthKey testKey() {
  return FleetAuthKey::fromHex("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f");
}

}  // namespace hobos::net::testing
