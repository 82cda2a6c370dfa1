#include "hobos/sim/gaussian_noise.h"

#include <Eigen/Core>
#include <cmath>

#include "hobos/sim/counter_rng.h"

namespace hobos::sim {

void fillStandardNormals(std::uint64_t stream, std::uint64_t first, std::span<float> normals) {
  if (normals.empty()) return;
  const std::uint64_t first_pair = first / 2, end_pair = (first + normals.size() + 1) / 2;
  const auto pairs = Eigen::Index(end_pair - first_pair);
  Eigen::ArrayXf u1(pairs), u2(pairs);
  for (Eigen::Index j = 0; j < pairs; ++j) {
    const std::uint64_t bits = counterBits(stream, first_pair + std::uint64_t(j));
    u1[j] = (float(bits >> 40) + 1.0f) * 0x1.0p-24f;  // (0, 1]: the log stays finite
    u2[j] = float(bits & 0xFFFFFFu) * 0x1.0p-24f;
  }
  const Eigen::ArrayXf radius = (-2.0f * u1.log()).sqrt();
  const Eigen::ArrayXf angle = float(2.0 * M_PI) * u2;
  const Eigen::ArrayXf even = radius * angle.cos(), odd = radius * angle.sin();
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const std::uint64_t index = first + k;
    const auto pair = Eigen::Index(index / 2 - first_pair);
    normals[k] = (index & 1u) ? odd[pair] : even[pair];
  }
}

void fillUniforms(std::uint64_t stream, std::uint64_t first, std::span<float> uniforms) {
  for (std::size_t k = 0; k < uniforms.size(); ++k)
    uniforms[k] = float(counterBits(stream, first + k) >> 40) * 0x1.0p-24f;
}

}  // namespace hobos::sim
