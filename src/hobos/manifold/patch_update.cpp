#include "hobos/manifold/patch_update.h"

#include <cmath>

#include "hobos/core/bytes.h"
#include "hobos/core/crc32.h"

namespace hobos::manifold {
namespace {

constexpr std::string_view kMagic = "HOBP";
constexpr std::uint16_t kVersion = 1;

}  // namespace

PatchUpdate makePatchUpdate(const Patch& patch, std::uint64_t since_generation) {
  return PatchUpdate{patch.key, patch.T_world_patch, patch.active, patch.lifetime,
                     tsdf::collectDelta(patch.tsdf, since_generation)};
}

std::vector<std::uint8_t> encodePatchUpdate(const PatchUpdate& update) {
  ByteWriter out;
  out.putMagic(kMagic);
  out.put<std::uint16_t>(kVersion);
  out.put<std::uint16_t>(update.active ? 1 : 0);
  out.put<std::uint32_t>(update.key.robot);
  out.put<std::uint32_t>(update.key.patch);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col) out.put<double>(update.T_world_patch.matrix()(row, col));
  out.put<double>(update.lifetime.first_time_s);
  out.put<double>(update.lifetime.last_time_s);
  out.put<std::uint64_t>(update.lifetime.frames);
  out.put<std::uint32_t>(crc32(out.bytes()));
  out.putBytes(tsdf::encodeDelta(update.delta));
  return std::move(out.bytes());
}

PatchKey decodePatchUpdateKey(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader in(bytes, source);
  in.expectMagic(kMagic, "HOBOS patch update");
  if (const auto version = in.get<std::uint16_t>("version"); version != kVersion)
    in.fail("unsupported patch update version " + std::to_string(version));
  (void)in.get<std::uint16_t>("flags");
  PatchKey key;
  key.robot = in.get<std::uint32_t>("robot id");
  key.patch = in.get<std::uint32_t>("patch id");
  (void)in.take(12 * sizeof(double) + 2 * sizeof(double) + sizeof(std::uint64_t), "header");
  const std::size_t header_bytes = in.offset();
  if (in.get<std::uint32_t>("header checksum") != crc32(bytes.first(header_bytes)))
    in.fail("header checksum mismatch");
  return key;
}

PatchUpdate decodePatchUpdate(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader in(bytes, source);
  in.expectMagic(kMagic, "HOBOS patch update");
  if (const auto version = in.get<std::uint16_t>("version"); version != kVersion)
    in.fail("unsupported patch update version " + std::to_string(version));
  PatchUpdate update;
  const auto flags = in.get<std::uint16_t>("flags");
  if (flags > 1) in.fail("unknown flags");
  update.active = flags & 1;
  update.key.robot = in.get<std::uint32_t>("robot id");
  update.key.patch = in.get<std::uint32_t>("patch id");
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col) matrix(row, col) = in.get<double>("pose");
  update.lifetime.first_time_s = in.get<double>("first time");
  update.lifetime.last_time_s = in.get<double>("last time");
  update.lifetime.frames = in.get<std::uint64_t>("frame count");
  const std::size_t header_bytes = in.offset();
  if (in.get<std::uint32_t>("header checksum") != crc32(bytes.first(header_bytes)))
    in.fail("header checksum mismatch");
  const Eigen::Matrix3d R = matrix.topLeftCorner<3, 3>();
  if (!matrix.allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0.0)
    in.fail("patch pose is not a rigid transform");
  update.T_world_patch.matrix() = matrix;
  update.delta = tsdf::decodeDelta(in.take(in.remaining(), "delta"), source);
  return update;
}

}  // namespace hobos::manifold
