#pragma once
// Triangle meshes as binary glTF 2.0 (.glb: a JSON chunk and a BIN chunk in one file), readable
// by Blender, three.js, Windows 3D Viewer, MeshLab and most other 3-D tools:
//
//   one node, one mesh, one triangle primitive; accessors:
//     POSITION  float32 VEC3, metres, with min and max (the spec requires them)
//     NORMAL    float32 VEC3, unit (if the mesh has normals)
//     COLOR_0   uint16 normalized VEC4, linear RGB and alpha 1 (if the mesh has colours; glTF
//               vertex colours are linear, so the sRGB bytes of the mesh are converted)
//     indices   uint32 SCALAR, three per triangle
//   a material that is not metallic, rough and double-sided (a map is seen from both sides).
//
// glTF is Y-up while HOBOS's world is Z-up: a world point (x, y, z) is written as
// (x, z, -y), a rotation of -90 degrees about x (right-handed both), so that the floor lies
// flat in a glTF viewer. Normals are turned alike.

#include <filesystem>
#include <string>

#include "hobos/core/mesh.h"

namespace hobos::io {

// Writes `mesh_world` (a mesh in the Z-up world frame) to `path` as GLB, replacing any file
// there; the bytes go to a temporary file renamed over `path` once complete. `name` names the
// node and mesh. A mesh without triangles gives a valid file with an empty scene. Throws
// InputError naming the path if it cannot be written, and std::invalid_argument if the mesh is
// inconsistent (normals or colours not one per vertex, a vertex index out of range) or too
// large for GLB's 32-bit lengths.
void writeGlb(const std::filesystem::path& path, const TriangleMesh& mesh_world,
              const std::string& name = "map");

}  // namespace hobos::io
