#include "hobos/manifold/manifold_map.h"

#include "hobos/core/bytes.h"
#include "hobos/core/crc32.h"
#include "hobos/tsdf/marching_cubes.h"

namespace hobos::manifold {
namespace {

constexpr std::string_view kMagic = "HOBM";
constexpr std::uint16_t kVersion = 1;

}  // namespace

std::vector<const Patch*> ManifoldMap::allPatches() const {
  std::vector<const Patch*> out;
  for (const auto& [key, patch] : private_.patches()) out.push_back(patch.get());
  for (const auto& [key, patch] : public_.patches()) out.push_back(patch.get());
  return out;
}

std::optional<tsdf::TsdfSample> ManifoldMap::sample(const Vec3d& p_world) const {
  double weighted_distance = 0.0, weight = 0.0;
  for (const PatchManager* manager :
       {static_cast<const PatchManager*>(&private_), static_cast<const PatchManager*>(&public_)})
    for (const Patch* patch : manager->patchesContaining(p_world)) {
      const auto s = tsdf::interpolate(patch->tsdf, patch->T_world_patch.inverse() * p_world);
      if (!s) continue;
      weighted_distance += double(s->weight) * s->distance_m;
      weight += s->weight;
    }
  if (weight <= 0.0) return std::nullopt;
  return tsdf::TsdfSample{float(weighted_distance / weight), float(weight)};
}

Rgb8 robotColor(RobotId robot) {
  static constexpr Rgb8 kPalette[] = {{230, 97, 1},   {27, 120, 200}, {60, 170, 70},
                                      {200, 50, 140}, {240, 190, 30}, {120, 80, 200},
                                      {20, 180, 180}, {150, 90, 40}};
  return kPalette[robot % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

void appendMesh(TriangleMesh& mesh, const TriangleMesh& part) {
  const auto offset = std::uint32_t(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  mesh.normals.insert(mesh.normals.end(), part.normals.begin(), part.normals.end());
  mesh.colors.insert(mesh.colors.end(), part.colors.begin(), part.colors.end());
  for (const auto& t : part.triangles)
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

TriangleMesh worldMesh(const Patch& patch) {
  TriangleMesh mesh = tsdf::extractMesh(patch.tsdf);
  const Eigen::Matrix3f R = patch.T_world_patch.linear().cast<float>();
  const Eigen::Vector3f t = patch.T_world_patch.translation().cast<float>();
  for (Vec3f& v : mesh.vertices) v = R * v + t;
  for (Vec3f& n : mesh.normals) n = R * n;
  mesh.colors.assign(mesh.vertices.size(), robotColor(patch.key.robot));
  return mesh;
}

TriangleMesh ManifoldMap::mesh() const {
  TriangleMesh out;
  for (const Patch* patch : allPatches()) appendMesh(out, worldMesh(*patch));
  return out;
}

std::vector<std::uint8_t> encodeManifoldMap(const ManifoldMap& map) {
  ByteWriter out;
  out.putMagic(kMagic);
  out.put<std::uint16_t>(kVersion);
  out.put<std::uint16_t>(0);
  out.put<std::uint32_t>(map.robot());
  out.put<std::uint32_t>(map.privateMap().nextPatchId());
  out.put<std::uint32_t>(std::uint32_t(map.privateMap().size() + map.publicMap().size()));
  for (const PatchManager* manager : {static_cast<const PatchManager*>(&map.privateMap()),
                                      static_cast<const PatchManager*>(&map.publicMap())})
    for (const auto& [key, patch] : manager->patches()) {
      const auto bytes = encodePatchUpdate(makePatchUpdate(*patch, 0));
      out.put<std::uint8_t>(manager == &map.publicMap());
      out.put<std::uint64_t>(bytes.size());
      out.putBytes(bytes);
    }
  out.put<std::uint32_t>(crc32(out.bytes()));
  return std::move(out.bytes());
}

ManifoldMap decodeManifoldMap(std::span<const std::uint8_t> bytes, const PrivateMapConfig& config,
                              const std::string& source) {
  if (bytes.size() < 4) throw InputError(source + ": too short to be a HOBOS map");
  ByteReader tail(bytes.last(4), source);
  if (tail.get<std::uint32_t>("checksum") != crc32(bytes.first(bytes.size() - 4)))
    throw InputError(source + ": checksum mismatch, the map file is damaged");

  ByteReader in(bytes.first(bytes.size() - 4), source);
  in.expectMagic(kMagic, "HOBOS map");
  if (const auto version = in.get<std::uint16_t>("version"); version != kVersion)
    in.fail("unsupported map version " + std::to_string(version));
  if (in.get<std::uint16_t>("reserved") != 0) in.fail("reserved field is not zero");
  const auto robot = in.get<std::uint32_t>("robot id");
  const auto next_patch = in.get<std::uint32_t>("next patch id");
  const auto count = in.get<std::uint32_t>("patch count");

  PrivateMapConfig loaded_config = config;
  std::vector<std::pair<bool, PatchUpdate>> updates;
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto is_public = in.get<std::uint8_t>("patch flag");
    if (is_public > 1) in.fail("invalid patch flag");
    const auto length = in.get<std::uint64_t>("patch length");
    const std::string where = source + " patch " + std::to_string(i);
    updates.emplace_back(is_public == 1,
                         decodePatchUpdate(in.take(std::size_t(length), "patch"), where));
    const PatchUpdate& update = updates.back().second;
    if (!is_public && (update.key.robot != robot || update.key.patch >= next_patch))
      in.fail("private patch key does not belong to the map's robot");
    if (i == 0) loaded_config.voxel_size_m = update.delta.voxel_size_m;
  }
  if (in.remaining() != 0) in.fail("unexpected bytes after the last patch");

  ManifoldMap map(robot, loaded_config);
  for (auto& [is_public, update] : updates) {
    if (is_public) {
      map.publicMap().apply(update);
      continue;
    }
    auto patch =
        std::make_unique<Patch>(update.key, update.T_world_patch, update.delta.voxel_size_m);
    patch->lifetime = update.lifetime;
    patch->active = false;  // a loaded map continues in a new patch
    tsdf::applyDelta(patch->tsdf, update.delta);
    map.privateMap().insert(std::move(patch));
  }
  map.privateMap().restoreNextPatchId(next_patch);
  return map;
}

}  // namespace hobos::manifold
