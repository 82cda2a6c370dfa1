#pragma once
// The ground-truth geometry of a simulated world: triangles in the world frame (metres,
// z up), each tagged with the surface it belongs to (for textures and for naming objects).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hobos/core/aabb.h"
#include "hobos/core/types.h"

namespace hobos::sim {

struct WorldMesh {
  std::vector<Vec3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> surface_ids;  // one per triangle
  std::vector<std::string> surface_names;  // indexed by surface id

  [[nodiscard]] Aabb bounds() const {
    Aabb box;
    for (const Vec3f& v : vertices) box.extend(v.cast<double>());
    return box;
  }
  // Appends another mesh; its surfaces get new ids after ours.
  void append(const WorldMesh& other) {
    const auto vertex_offset = std::uint32_t(vertices.size());
    const auto surface_offset = std::uint32_t(surface_names.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    for (const auto& t : other.triangles)
      triangles.push_back({t[0] + vertex_offset, t[1] + vertex_offset, t[2] + vertex_offset});
    for (const std::uint32_t id : other.surface_ids) surface_ids.push_back(id + surface_offset);
    surface_names.insert(surface_names.end(), other.surface_names.begin(),
                         other.surface_names.end());
  }
};

}  // namespace hobos::sim
