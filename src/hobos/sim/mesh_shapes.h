#pragma once
// Triangle meshes of simple shapes, the bricks of generated worlds. Every mesh has one
// surface named by the caller; triangles wind counter-clockwise seen from the side their
// normal (v1 - v0) x (v2 - v0) points to, which is outside unless `inward` is asked for.

#include <string>

#include "hobos/core/types.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

// An axis-aligned box: 8 vertices and 12 triangles. `inward` turns the normals inside, for a
// room seen from within (the ray caster hits both sides either way).
[[nodiscard]] WorldMesh boxMesh(const Vec3d& min_m, const Vec3d& max_m,
                                const std::string& surface_name, bool inward = false);

// An upright cylinder (axis along world z) from `base_center_m` up by `height_m`, its circle
// replaced by the inscribed regular polygon of `segments` sides; `capped` closes the top and
// bottom.
[[nodiscard]] WorldMesh cylinderMesh(const Vec3d& base_center_m, double radius_m, double height_m,
                                     const std::string& surface_name, int segments = 32,
                                     bool capped = true);

// A rectangle with corners corner, corner + u, corner + u + v, corner + v (two triangles),
// its normal along u x v.
[[nodiscard]] WorldMesh quadMesh(const Vec3d& corner_m, const Vec3d& u_axis_m,
                                 const Vec3d& v_axis_m, const std::string& surface_name);

// The mesh moved by T_world_object (its vertices are given in the object frame).
[[nodiscard]] WorldMesh transformed(const WorldMesh& mesh_object, const Transform& T_world_object);

}  // namespace hobos::sim
