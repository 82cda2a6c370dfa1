#pragma once
// Surface extraction from a TSDF layer by marching cubes (Lorensen & Cline 1987; paper 000,
// Section III-A: "the marching cubes algorithm [20] is used to compute the zero-crossing and
// extract the surface as a polygonal mesh").
//
// A cube is formed by the centres of voxel v and of v + {0,1}^3 (which may lie in neighbouring
// blocks). A cube is skipped if any of its corners is unobserved (weight < min_weight). Each
// vertex lies on a cube edge where the signed distance changes sign, at the linear
// interpolation of the zero crossing, and is keyed by (global voxel index of the edge's lower
// end, axis), so the mesh is indexed with no duplicate vertices, also across blocks. A distance
// of exactly 0 counts as positive.
//
// Orientation: triangles are counter-clockwise seen from the positive side (d > 0, free space),
// so face normals point towards positive distance. Ambiguous cube faces are resolved by a rule
// that depends only on the signs of the face's four corners (positive corners are separated,
// negative ones joined), so adjacent cubes agree and the surface is watertight wherever all
// the cubes around it are observed.
//
// Vertex normals are the normalised sum of the area-weighted normals of the triangles that use
// the vertex (so they point towards positive distance); a vertex whose triangles are all
// degenerate gets the direction of its edge towards the positive end. When only some blocks
// are meshed, vertices on the border of the meshed region see only the triangles meshed.
//
// With several threads the blocks are cut into slabs meshed in parallel and merged; the mesh
// (vertex and triangle order included) is the same as with one thread.

#include <string>
#include <vector>

#include "hobos/core/mesh.h"
#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::tsdf {

struct MeshingConfig {
  float min_weight = 1e-6f;     // a voxel with weight below this is unobserved; must be > 0
  bool compute_normals = true;  // fill TriangleMesh::normals (else left empty)
  int num_threads = 0;          // 0: all cores (oneTBB), 1: single thread; same mesh either way

  // False (and a reason in *error if given) when a field is out of range.
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// Mesh of the whole layer, in the layer frame (metres).
[[nodiscard]] TriangleMesh extractMesh(const TsdfLayer& layer, const MeshingConfig& config = {});

// Mesh of the cubes whose minimum corner voxel lies in one of `blocks` (for example the blocks
// returned by layer.blocksChangedSince(g)). Blocks absent from the layer and repeated indices
// are ignored. Corners in neighbouring blocks are read from the layer whether listed or not.
[[nodiscard]] TriangleMesh extractMesh(const TsdfLayer& layer,
                                       const std::vector<BlockIndex>& blocks,
                                       const MeshingConfig& config = {});

}  // namespace hobos::tsdf
