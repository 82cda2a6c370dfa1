#pragma once
// A triangle mesh with per-vertex normals and colours (plain data, frame named by the owner).

#include <array>
#include <cstdint>
#include <vector>

#include "hobos/core/types.h"

namespace hobos {

struct Rgb8 {
  std::uint8_t r = 200, g = 200, b = 200;
};

struct TriangleMesh {
  std::vector<Vec3f> vertices;
  std::vector<Vec3f> normals;  // unit, one per vertex (may be empty)
  std::vector<Rgb8> colors;    // one per vertex (may be empty)
  std::vector<std::array<std::uint32_t, 3>> triangles;

  [[nodiscard]] bool empty() const { return triangles.empty(); }
};

}  // namespace hobos
