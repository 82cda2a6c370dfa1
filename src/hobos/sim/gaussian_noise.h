#pragma once
// Many standard normal draws at once from the counter-based generator (counter_rng.h):
// normal j of a stream is a pure function of (stream, j), whatever range it is drawn in.
// Box-Muller in float with Eigen's vectorised log, cos and sin; draws 2i and 2i + 1 are the
// two values of pair i. For per-pixel sensor noise, where a scalar draw per pixel would cost
// more than the ray casting.

#include <cstdint>
#include <span>

namespace hobos::sim {

// normals[k] = normal (first + k) of the stream.
void fillStandardNormals(std::uint64_t stream, std::uint64_t first, std::span<float> normals);

// uniforms[k] = uniform (first + k) of the stream, in [0, 1) with 24 random bits.
void fillUniforms(std::uint64_t stream, std::uint64_t first, std::span<float> uniforms);

}  // namespace hobos::sim
