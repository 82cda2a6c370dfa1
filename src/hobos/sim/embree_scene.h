#pragma once
// Internal to the sim layer: an Embree 3 scene holding a copy of a world mesh's triangles,
// shared by the ray caster and the point-to-mesh distance.

#include <embree3/rtcore.h>

#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

class EmbreeScene {
 public:
  explicit EmbreeScene(const WorldMesh& mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  [[nodiscard]] RTCScene scene() const { return scene_; }
  [[nodiscard]] const std::vector<Vec3f>& vertices() const { return vertices_; }
  [[nodiscard]] const std::vector<std::array<std::uint32_t, 3>>& triangles() const {
    return triangles_;
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Vec3f> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
};

}  // namespace hobos::sim
