#pragma once
// The fleet key: a secret shared by every robot of a fleet, with which each frame is
// authenticated (libsodium crypto_auth, HMAC-SHA512-256).

#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace hobos::net {

class FleetAuthKey {
 public:
  static constexpr std::size_t kBytes = 32;  // crypto_auth_KEYBYTES

  // Throws InputError naming `source` unless `bytes` holds exactly kBytes bytes.
  static FleetAuthKey fromBytes(std::span<const std::uint8_t> bytes,
                                const std::string& source = "fleet key");
  // From 64 hexadecimal digits (e.g. a config file); throws InputError naming `source`.
  static FleetAuthKey fromHex(const std::string& hex, const std::string& source = "fleet key");

  [[nodiscard]] const std::array<std::uint8_t, kBytes>& bytes() const { return bytes_; }

 private:
  std::array<std::uint8_t, kBytes> bytes_{};
};

}  // namespace hobos::net
