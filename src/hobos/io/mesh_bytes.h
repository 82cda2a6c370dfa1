#pragma once
// What the binary mesh writers (ply_writer.h, gltf_writer.h) share: the check that a mesh is
// whole before it is written, and little-endian bytes.

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "hobos/core/mesh.h"

namespace hobos::io {

// Throws std::invalid_argument, naming `writer`, when the normals or colours do not match the
// vertices one for one or a triangle names a vertex that does not exist.
inline void checkMeshIsWhole(const TriangleMesh& mesh, const std::string& writer) {
  const std::size_t n = mesh.vertices.size();
  if (!mesh.normals.empty() && mesh.normals.size() != n)
    throw std::invalid_argument(writer + ": " + std::to_string(mesh.normals.size()) +
                                " normals for " + std::to_string(n) + " vertices");
  if (!mesh.colors.empty() && mesh.colors.size() != n)
    throw std::invalid_argument(writer + ": " + std::to_string(mesh.colors.size()) +
                                " colours for " + std::to_string(n) + " vertices");
  for (const auto& triangle : mesh.triangles)
    for (const std::uint32_t v : triangle)
      if (v >= n)
        throw std::invalid_argument(writer + ": vertex index " + std::to_string(v) +
                                    " out of range (" + std::to_string(n) + " vertices)");
}

// Appends the little-endian bytes of a scalar.
template <typename T>
void appendLittleEndian(std::vector<char>& buffer, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  buffer.insert(buffer.end(), bytes, bytes + sizeof(T));
}

}  // namespace hobos::io
