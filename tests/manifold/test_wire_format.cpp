// The patch-update wire format pinned byte for byte (manifold/patch_update.h,
// tsdf/delta_codec.h): a change here breaks robots running an older HOBOS.
#include <gtest/gtest.h>

#include <string>

#include "hobos/core/error.h"
#include "hobos/manifold/patch_update.h"

namespace hobos::manifold {
namespace {

std::string hex(const std::vector<std::uint8_t>& bytes, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < n && i < bytes.size(); ++i) {
    out += digits[bytes[i] >> 4];
    out += digits[bytes[i] & 15];
  }
  return out;
}

TEST(WireFormat, PatchUpdateHeaderAndDeltaHeaderAreStable) {
  Transform T_world_patch = Transform::Identity();
  T_world_patch.translation() = Vec3d(1.0, -2.0, 0.5);
  Patch patch(PatchKey{3, 7}, T_world_patch, 0.05f);
  patch.active = false;
  patch.lifetime.frames = 5;
  patch.lifetime.first_time_s = 0.5;
  patch.lifetime.last_time_s = 2.5;
  const auto bytes = encodePatchUpdate(makePatchUpdate(patch, 0));
  // "HOBP", version 1, flags 0, robot 3, patch 7, the 3x4 pose (f64), first and last time,
  // frames, header crc32; then the delta: "HOBD", version 1, 0, payload size 32.
  const std::string expected =
      "484f4250010000000300000007000000"
      "000000000000f03f0000000000000000"
      "0000000000000000000000000000f03f"
      "0000000000000000000000000000f03f"
      "000000000000000000000000000000c0"
      "00000000000000000000000000000000"
      "000000000000f03f000000000000e03f"
      "000000000000e03f0000000000000440"
      "0500000000000000527a2af6484f4244"
      "010000002000000000000000";
  EXPECT_EQ(hex(bytes, expected.size() / 2), expected);
  const PatchUpdate decoded = decodePatchUpdate(bytes);
  EXPECT_EQ(decoded.key, (PatchKey{3, 7}));
  EXPECT_EQ(decoded.lifetime.frames, 5u);
  EXPECT_TRUE(decoded.T_world_patch.isApprox(T_world_patch));
  EXPECT_FLOAT_EQ(decoded.delta.voxel_size_m, 0.05f);
}

TEST(WireFormat, PatchUpdateKeyIsReadFromTheCheckedHeaderAlone) {
  Patch patch(PatchKey{4, 11}, Transform::Identity(), 0.05f);
  const auto bytes = encodePatchUpdate(makePatchUpdate(patch, 0));
  EXPECT_EQ(decodePatchUpdateKey(bytes), (PatchKey{4, 11}));
  EXPECT_EQ(decodePatchUpdateKey(std::span(bytes).first(140)), (PatchKey{4, 11}));  // header
  std::vector<std::uint8_t> damaged = bytes;
  damaged[12] ^= 1;  // the patch id: the header checksum no longer matches
  EXPECT_THROW((void)decodePatchUpdateKey(damaged), InputError);
  EXPECT_THROW((void)decodePatchUpdateKey(std::span(bytes).first(139)), InputError);
  damaged = bytes;
  damaged[0] = 'X';
  EXPECT_THROW((void)decodePatchUpdateKey(damaged), InputError);
}

}  // namespace
}  // namespace hobos::manifold
