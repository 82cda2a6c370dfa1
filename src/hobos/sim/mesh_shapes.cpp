#include "hobos/sim/mesh_shapes.h"

#include <cassert>
#include <cmath>
#include <cstdint>

namespace hobos::sim {
namespace {

WorldMesh emptyMesh(const std::string& surface_name) {
  WorldMesh mesh;
  mesh.surface_names.push_back(surface_name);
  return mesh;
}

void addTriangle(WorldMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c, bool flip) {
  if (flip) std::swap(b, c);
  mesh.triangles.push_back({a, b, c});
  mesh.surface_ids.push_back(0);
}

}  // namespace

WorldMesh boxMesh(const Vec3d& min_m, const Vec3d& max_m, const std::string& surface_name,
                  bool inward) {
  assert((min_m.array() <= max_m.array()).all());
  WorldMesh mesh = emptyMesh(surface_name);
  // Corner i has x = max when bit 0 is set, y when bit 1, z when bit 2.
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back(float((i & 1) ? max_m.x() : min_m.x()),
                               float((i & 2) ? max_m.y() : min_m.y()),
                               float((i & 4) ? max_m.z() : min_m.z()));
  // Faces as corner loops, counter-clockwise seen from outside.
  constexpr std::uint32_t kFaces[6][4] = {
      {0, 2, 3, 1},  // z = min
      {4, 5, 7, 6},  // z = max
      {0, 1, 5, 4},  // y = min
      {2, 6, 7, 3},  // y = max
      {0, 4, 6, 2},  // x = min
      {1, 3, 7, 5},  // x = max
  };
  for (const auto& face : kFaces) {
    addTriangle(mesh, face[0], face[1], face[2], inward);
    addTriangle(mesh, face[0], face[2], face[3], inward);
  }
  return mesh;
}

WorldMesh cylinderMesh(const Vec3d& base_center_m, double radius_m, double height_m,
                       const std::string& surface_name, int segments, bool capped) {
  assert(segments >= 3 && radius_m > 0.0 && height_m > 0.0);
  WorldMesh mesh = emptyMesh(surface_name);
  const auto n = std::uint32_t(segments);
  for (std::uint32_t i = 0; i < n; ++i) {  // vertex 2i at the bottom, 2i + 1 at the top
    const double angle = 2.0 * M_PI * i / n;
    const Vec3d rim = base_center_m + radius_m * Vec3d(std::cos(angle), std::sin(angle), 0.0);
    mesh.vertices.push_back(rim.cast<float>());
    mesh.vertices.push_back((rim + Vec3d(0.0, 0.0, height_m)).cast<float>());
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    addTriangle(mesh, 2 * i, 2 * j, 2 * j + 1, false);
    addTriangle(mesh, 2 * i, 2 * j + 1, 2 * i + 1, false);
  }
  if (capped) {
    const auto bottom = std::uint32_t(mesh.vertices.size());
    mesh.vertices.push_back(base_center_m.cast<float>());
    mesh.vertices.push_back((base_center_m + Vec3d(0.0, 0.0, height_m)).cast<float>());
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t j = (i + 1) % n;
      addTriangle(mesh, bottom, 2 * j, 2 * i, false);              // facing -z
      addTriangle(mesh, bottom + 1, 2 * i + 1, 2 * j + 1, false);  // facing +z
    }
  }
  return mesh;
}

WorldMesh quadMesh(const Vec3d& corner_m, const Vec3d& u_axis_m, const Vec3d& v_axis_m,
                   const std::string& surface_name) {
  WorldMesh mesh = emptyMesh(surface_name);
  mesh.vertices.push_back(corner_m.cast<float>());
  mesh.vertices.push_back((corner_m + u_axis_m).cast<float>());
  mesh.vertices.push_back((corner_m + u_axis_m + v_axis_m).cast<float>());
  mesh.vertices.push_back((corner_m + v_axis_m).cast<float>());
  addTriangle(mesh, 0, 1, 2, false);
  addTriangle(mesh, 0, 2, 3, false);
  return mesh;
}

WorldMesh transformed(const WorldMesh& mesh_object, const Transform& T_world_object) {
  WorldMesh mesh = mesh_object;
  for (Vec3f& v : mesh.vertices) v = (T_world_object * v.cast<double>()).cast<float>();
  return mesh;
}

}  // namespace hobos::sim
