#pragma once
// One robot's whole map: its private patches and the public patches of the others, with the
// queries over all of them (paper 000, Sections III-B and IV-B).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hobos/core/mesh.h"
#include "hobos/manifold/private_patch_manager.h"
#include "hobos/manifold/public_patch_manager.h"
#include "hobos/tsdf/interpolation.h"

namespace hobos::manifold {

class ManifoldMap {
 public:
  ManifoldMap(RobotId robot, PrivateMapConfig config) : private_(robot, config) {}

  [[nodiscard]] RobotId robot() const { return private_.robot(); }
  [[nodiscard]] PrivatePatchManager& privateMap() { return private_; }
  [[nodiscard]] const PrivatePatchManager& privateMap() const { return private_; }
  [[nodiscard]] PublicPatchManager& publicMap() { return public_; }
  [[nodiscard]] const PublicPatchManager& publicMap() const { return public_; }

  // Every patch, private then public.
  [[nodiscard]] std::vector<const Patch*> allPatches() const;

  // TSDF distance and weight at a world point, from every patch whose box holds it
  // (trilinear in each patch's frame), combined by weight: d = sum(w_i d_i) / sum(w_i).
  [[nodiscard]] std::optional<tsdf::TsdfSample> sample(const Vec3d& p_world) const;

  // The mesh of the whole map in the world frame: each patch meshed in its own frame, moved
  // by its pose, and coloured by the robot that made it.
  [[nodiscard]] TriangleMesh mesh() const;

 private:
  PrivatePatchManager private_;
  PublicPatchManager public_;
};

// The mesh of one patch in the world frame, coloured by its robot.
[[nodiscard]] TriangleMesh worldMesh(const Patch& patch);

// A distinct colour for each robot.
[[nodiscard]] Rgb8 robotColor(RobotId robot);

// Appends `part` to `mesh`.
void appendMesh(TriangleMesh& mesh, const TriangleMesh& part);

// The whole map as bytes (for map files), and back. Loading checks every byte.
// Format v1: "HOBM" | u16 version | u16 0 | u32 robot | u32 next patch id | u32 patches |
// per patch: u8 public flag | u64 length | patch update bytes (patch_update.h) |
// finally u32 crc32 of everything before it.
[[nodiscard]] std::vector<std::uint8_t> encodeManifoldMap(const ManifoldMap& map);
[[nodiscard]] ManifoldMap decodeManifoldMap(std::span<const std::uint8_t> bytes,
                                            const PrivateMapConfig& config,
                                            const std::string& source);

}  // namespace hobos::manifold
