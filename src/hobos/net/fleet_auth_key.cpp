#include "hobos/net/fleet_auth_key.h"

#include <algorithm>

#include "hobos/core/error.h"

namespace hobos::net {

FleetAuthKey FleetAuthKey::fromBytes(std::span<const std::uint8_t> bytes,
                                     const std::string& source) {
  if (bytes.size() != kBytes)
    throw InputError(source + ": a fleet key has " + std::to_string(kBytes) + " bytes, not " +
                     std::to_string(bytes.size()));
  FleetAuthKey key;
  std::copy(bytes.begin(), bytes.end(), key.bytes_.begin());
  return key;
}

FleetAuthKey FleetAuthKey::fromHex(const std::string& hex, const std::string& source) {
  if (hex.size() != 2 * kBytes)
    throw InputError(source + ": a fleet key is " + std::to_string(2 * kBytes) +
                     " hexadecimal digits, not " + std::to_string(hex.size()) + " characters");
  auto digit = [&](char c) -> std::uint8_t {
    if (c >= '0' && c <= '9') return std::uint8_t(c - '0');
    if (c >= 'a' && c <= 'f') return std::uint8_t(c - 'a' + 10);
    if (c >= 'A' && c <= 'F') return std::uint8_t(c - 'A' + 10);
    throw InputError(source + ": '" + std::string(1, c) + "' is not a hexadecimal digit");
  };
  FleetAuthKey key;
  for (std::size_t i = 0; i < kBytes; ++i)
    key.bytes_[i] = std::uint8_t(digit(hex[2 * i]) << 4 | digit(hex[2 * i + 1]));
  return key;
}

}  // namespace hobos::net
