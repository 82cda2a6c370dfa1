// Position messages: round trip, and every damaged byte refused.

#include <gtest/gtest.h>

#include "hobos/agent/messages.h"
#include "hobos/core/error.h"

namespace hobos::agent {
namespace {

TEST(PositionMessageTest, RoundTripAndDamage) {
  const RobotPosition p{7, 12.25, Vec3d(1.5, -2.0, 0.1), 0.75};
  const std::vector<std::uint8_t> bytes = encodePosition(p);
  EXPECT_EQ(decodePosition(bytes), p);
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> damaged = bytes;
      damaged[i] ^= std::uint8_t(1u << bit);
      EXPECT_THROW((void)decodePosition(damaged), InputError) << "byte " << i << " bit " << bit;
    }
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW((void)decodePosition(std::span(bytes).first(n)), InputError);
  RobotPosition nan = p;
  nan.position_world.x() = std::nan("");
  EXPECT_THROW((void)decodePosition(encodePosition(nan)), InputError);
}

}  // namespace
}  // namespace hobos::agent
