#pragma once
// Deterministic random numbers for the simulator, the same on every platform and run:
// a counter-based generator (draw i of stream s is a pure function of (s, i)) and a small
// sequential generator built on it. No std:: distributions, whose output differs between
// standard libraries.

#include <cmath>
#include <cstdint>

namespace hobos::sim {

// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Draw `counter` of stream `stream`: 64 random bits.
[[nodiscard]] constexpr std::uint64_t counterBits(std::uint64_t stream, std::uint64_t counter) {
  return mix64(mix64(stream) ^ (counter * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
}

// Uniform in [0, 1) with 53 random bits.
[[nodiscard]] constexpr double counterUniform(std::uint64_t stream, std::uint64_t counter) {
  return double(counterBits(stream, counter) >> 11) * 0x1.0p-53;
}

// A stream key from a seed and up to two small identifiers (e.g. a robot pair).
[[nodiscard]] constexpr std::uint64_t streamKey(std::uint64_t seed, std::uint64_t a,
                                                std::uint64_t b = 0) {
  return mix64(mix64(seed ^ 0x5851F42D4C957F2Dull) + mix64(a) * 3 +
               mix64(b ^ 0x14057B7EF767814Full));
}

// A sequential generator: the i-th call reads draw i of its stream.
class CounterRng {
 public:
  explicit CounterRng(std::uint64_t seed) : stream_(seed) {}

  [[nodiscard]] std::uint64_t bits() { return counterBits(stream_, counter_++); }
  // Uniform in [0, 1).
  [[nodiscard]] double uniform() { return double(bits() >> 11) * 0x1.0p-53; }
  // Standard normal by Box-Muller (both values of a pair are used).
  [[nodiscard]] double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * M_PI * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  [[nodiscard]] std::uint64_t drawsUsed() const { return counter_; }

 private:
  std::uint64_t stream_;
  std::uint64_t counter_ = 0;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hobos::sim
