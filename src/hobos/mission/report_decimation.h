#pragma once
// Making meshes and paths small enough for a web page while keeping their shape.

#include <span>
#include <vector>

#include "hobos/core/mesh.h"
#include "hobos/core/types.h"

namespace hobos::mission {

// Vertex clustering: the vertices falling in one cube of `cell_m` (and of one colour, so
// that each robot's part keeps its own) become one, at their mean position; triangles whose
// corners merge are dropped, and so are repeats. Normals are not kept.
[[nodiscard]] TriangleMesh clusterVertices(const TriangleMesh& mesh, double cell_m);

// Douglas-Peucker: the fewest points, first and last among them, such that every dropped
// point lies within `tolerance_m` of the segment that replaces it.
[[nodiscard]] std::vector<Vec3d> simplifyPolyline(std::span<const Vec3d> points,
                                                  double tolerance_m);

}  // namespace hobos::mission
