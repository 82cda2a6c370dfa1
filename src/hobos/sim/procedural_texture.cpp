#include "hobos/sim/procedural_texture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "hobos/sim/counter_rng.h"

namespace hobos::sim {
namespace {

// Noise octaves: wavelengths from kLargestWavelength down by kLacunarity (not 2, so that
// octave lattices do not line up), amplitudes down by kGain.
constexpr float kLargestWavelengthM = 1.1f;
constexpr float kLacunarity = 2.07f;
constexpr float kGain = 0.7f;
constexpr int kOctaves = 7;  // smallest wavelength 1.1 / 2.07^6 = 1.4 cm
// Paint spots: thresholded noise at these wavelengths, covering about 30% of a surface.
constexpr float kSpotWavelengthsM[2] = {0.31f, 0.083f};
constexpr float kSpotThreshold = 0.6f;

// 32-bit integer hash of a lattice point (MurmurHash3's finaliser on a linear mix).
float latticeValue(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  std::uint32_t h = seed ^ (std::uint32_t(x) * 0x8DA6B343u) ^ (std::uint32_t(y) * 0xD8163841u) ^
                    (std::uint32_t(z) * 0xCB1AB31Fu);
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return float(h >> 8) * 0x1.0p-24f;
}

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }  // C2 quintic

// Value noise in [0, 1] with unit lattice spacing: trilinear, quintic-faded.
float valueNoise(const Vec3f& p, std::uint32_t seed) {
  const Vec3f cell = p.array().floor();
  const auto x = std::int32_t(cell.x()), y = std::int32_t(cell.y()), z = std::int32_t(cell.z());
  const float fx = fade(p.x() - cell.x()), fy = fade(p.y() - cell.y()), fz = fade(p.z() - cell.z());
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const float c00 = lerp(latticeValue(x, y, z, seed), latticeValue(x + 1, y, z, seed), fx);
  const float c10 = lerp(latticeValue(x, y + 1, z, seed), latticeValue(x + 1, y + 1, z, seed), fx);
  const float c01 = lerp(latticeValue(x, y, z + 1, seed), latticeValue(x + 1, y, z + 1, seed), fx);
  const float c11 =
      lerp(latticeValue(x, y + 1, z + 1, seed), latticeValue(x + 1, y + 1, z + 1, seed), fx);
  return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

// How much of a feature of this wavelength survives pixels of this footprint: all of it
// above 4 pixels per wavelength, nothing below 2.
float detailWeight(float wavelength_m, float footprint_m) {
  if (footprint_m <= 0.0f) return 1.0f;
  return std::clamp((wavelength_m / footprint_m - 2.0f) * 0.5f, 0.0f, 1.0f);
}

float smoothstep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

Vec3f randomColor(std::uint64_t stream, std::uint64_t first, float lo, float hi) {
  Vec3f color;
  for (int c = 0; c < 3; ++c) color[c] = lo + (hi - lo) * float(counterUniform(stream, first + c));
  return color;
}

}  // namespace

ProceduralTexture::ProceduralTexture(std::uint64_t seed) : seed_(seed) {
  // Fixed rotations of the spot layers' domains, so that the lattice's axis-aligned artefacts
  // do not line up with axis-aligned walls.
  spot_rotations_[0] = Eigen::AngleAxisf(0.61f, Vec3f(0.48f, 0.6f, 0.64f)).toRotationMatrix();
  spot_rotations_[1] = Eigen::AngleAxisf(1.13f, Vec3f(-0.36f, 0.8f, 0.48f)).toRotationMatrix();
}

Vec3f ProceduralTexture::albedo(const Vec3f& p_world, std::uint32_t surface_id,
                                float footprint_m) const {
  const std::uint64_t stream = streamKey(seed_, surface_id, 0x7E47'0000);
  // Each surface sees its own part of the noise fields (and its own lattice hashes).
  const Vec3f offset = 1000.0f * randomColor(stream, 0, 0.0f, 1.0f);
  const auto hash_seed = std::uint32_t(counterBits(stream, 3));
  const Vec3f p = p_world + offset;

  // Multi-octave value noise; faded octaves contribute their mean, 0.5.
  float sum = 0.0f, total = 0.0f, amplitude = 1.0f, wavelength = kLargestWavelengthM;
  for (int octave = 0; octave < kOctaves; ++octave) {
    const float weight = detailWeight(wavelength, footprint_m);
    float value = 0.5f;
    if (weight > 0.0f) {
      const float n = valueNoise(p / wavelength, hash_seed + std::uint32_t(octave));
      value = 0.5f + weight * (n - 0.5f);
    }
    sum += amplitude * value;
    total += amplitude;
    amplitude *= kGain;
    wavelength /= kLacunarity;
  }
  // Stretch the contrast: the sum of octaves is narrower than one octave.
  const float shade = std::clamp(0.5f + 2.2f * (sum / total - 0.5f), 0.0f, 1.0f);

  // Paint spots with edges about a pixel wide (or softer, when far away).
  float spot = 0.0f;
  for (int s = 0; s < 2; ++s) {
    const float wavelength_m = kSpotWavelengthsM[s];
    const float weight = detailWeight(wavelength_m, footprint_m);
    if (weight <= 0.0f) continue;
    const float n =
        valueNoise(spot_rotations_[s] * p / wavelength_m, hash_seed + 101u + std::uint32_t(s));
    const float edge = std::max(0.02f, 0.6f * footprint_m / wavelength_m);
    spot = std::max(spot, weight * smoothstep(kSpotThreshold - edge, kSpotThreshold + edge, n));
  }

  const Vec3f base = randomColor(stream, 4, 0.5f, 0.95f);
  const Vec3f paint = randomColor(stream, 7, 0.05f, 0.4f);
  const Vec3f color = (base + spot * (paint - base)) * (0.45f + 0.8f * shade);
  return color.cwiseMin(1.0f);
}

}  // namespace hobos::sim
