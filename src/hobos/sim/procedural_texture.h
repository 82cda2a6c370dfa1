#pragma once
// Deterministic procedural textures for every surface of a simulated world, rich enough for
// SIFT: multi-octave value noise (blobs at every scale from 2 cm to 1 m) under sharp-edged
// paint spots at two scales, in two colours chosen per surface. The texture is a pure
// function of the world point, the surface id and the seed, so every camera sees the same
// surface pattern from every view. It is band-limited to the pixel footprint: details
// smaller than about two pixels fade to their mean instead of aliasing.

#include <cstdint>

#include "hobos/core/types.h"

namespace hobos::sim {

class ProceduralTexture {
 public:
  explicit ProceduralTexture(std::uint64_t seed = 0);

  // Albedo (RGB in [0, 1]) of surface `surface_id` at a world point; footprint_m is the
  // width on the surface of one pixel (0 for full detail).
  [[nodiscard]] Vec3f albedo(const Vec3f& p_world, std::uint32_t surface_id,
                             float footprint_m) const;

 private:
  std::uint64_t seed_;
  Eigen::Matrix3f spot_rotations_[2];
};

}  // namespace hobos::sim
