#pragma once
// Triangle meshes as binary little-endian PLY (Turk's polygon file format), readable by
// MeshLab, CloudCompare and Open3D:
//
//   element vertex N: float x, y, z; float nx, ny, nz (if normals); uchar red, green, blue
//                     (if colours)
//   element face M:   property list uchar int vertex_indices (three per face)

#include <filesystem>

#include "hobos/core/mesh.h"

namespace hobos::io {

// Writes `mesh` to `path`, replacing any file there. The bytes go to a temporary file in the
// same folder that is renamed over `path` once complete, so a failure never leaves a partly
// written file at `path`. Throws InputError naming the path if it cannot be written, and
// std::invalid_argument if the mesh is inconsistent (normals or colours not one per vertex, a
// vertex index out of range).
void writePly(const std::filesystem::path& path, const TriangleMesh& mesh);

// Reads a binary little-endian PLY with a vertex element (float x, y, z required; float
// nx, ny, nz and uchar red, green, blue optional; other scalar properties skipped) and a face
// element (a list of vertex indices; polygons are fan-triangulated). Other elements with
// scalar properties are skipped. Throws InputError naming the file on unreadable, malformed,
// truncated or unsupported input (ASCII and big-endian PLY are not supported).
[[nodiscard]] TriangleMesh readPly(const std::filesystem::path& path);

}  // namespace hobos::io
