#pragma once
// Identities of robots and patches (paper 000, Section IV-B: the couple (R_ID, P_ID)).

#include <compare>
#include <cstdint>
#include <functional>

namespace hobos {

using RobotId = std::uint32_t;
using PatchId = std::uint32_t;

struct PatchKey {
  RobotId robot = 0;
  PatchId patch = 0;
  auto operator<=>(const PatchKey&) const = default;
};

struct PatchKeyHash {
  std::size_t operator()(const PatchKey& key) const noexcept {
    return std::hash<std::uint64_t>{}((std::uint64_t{key.robot} << 32) | key.patch);
  }
};

}  // namespace hobos
