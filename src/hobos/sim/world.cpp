#include "hobos/sim/world.h"

#include "hobos/sim/mesh_shapes.h"

namespace hobos::sim {

WorldMesh meshWithObjects(const World& world) {
  WorldMesh mesh = world.mesh;
  for (const ObjectToFind& object : world.objects) {
    const Vec3d half = 0.5 * object.size_m;
    Transform T_world_object = Transform::Identity();
    T_world_object.translate(object.position_world);
    T_world_object.rotate(Eigen::AngleAxisd(object.yaw_rad, Vec3d::UnitZ()));
    mesh.append(transformed(boxMesh(-half, half, object.name), T_world_object));
  }
  return mesh;
}

}  // namespace hobos::sim
