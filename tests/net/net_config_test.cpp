// NetConfig: the paper's constants are the defaults; values the protocol cannot run with are
// refused with a message naming them.

#include "hobos/net/net_config.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hobos/core/error.h"
#include "hobos/net/hobosnet_node.h"
#include "net/test_key.h"

namespace hobos::net {
namespace {

TEST(NetConfigTest, DefaultsAreThePapersConstants) {
  const NetConfig config;
  EXPECT_EQ(config.connected_ttl_s, 10.0);  // connected-node TTL
  EXPECT_EQ(config.message_ttl_s, 30.0);    // "kept in node queues for a 30 second limit"
  EXPECT_EQ(config.resend_after_s, 40.0);   // "does not receive a reply within 40 seconds"
  EXPECT_EQ(config.fleet_max_hops, 2u);     // two-hop multicopy
  EXPECT_FALSE(config.query_on_object_digest_mismatch);  // the paper's "knows more" rule
  EXPECT_TRUE(config.isValid());
}

TEST(NetConfigTest, InvalidValuesAreNamed) {
  auto expectInvalid = [](NetConfig config, const std::string& name) {
    std::string error;
    EXPECT_FALSE(config.isValid(&error)) << name;
    EXPECT_NE(error.find(name), std::string::npos) << error;
  };
  NetConfig c;
  c.connected_ttl_s = 0.0;
  expectInvalid(c, "connected_ttl_s");
  c = {};
  c.message_ttl_s = std::nan("");
  expectInvalid(c, "message_ttl_s");
  c = {};
  c.resend_after_s = -1.0;
  expectInvalid(c, "resend_after_s");
  c = {};
  c.discovery_interval_s = 0.0;
  expectInvalid(c, "discovery_interval_s");
  c = {};
  c.fleet_max_hops = 1;
  expectInvalid(c, "fleet_max_hops");
  c = {};
  c.tick_budget_bytes = 0;
  expectInvalid(c, "tick_budget_bytes");
  c = {};
  c.max_frame_bytes = 10;
  expectInvalid(c, "max_frame_bytes");
  c = {};
  c.seen_id_memory_s = 5.0;
  expectInvalid(c, "seen_id_memory_s");
  c = {};
  c.max_stored_messages = 0;
  expectInvalid(c, "max_stored_messages");
}

TEST(NetConfigTest, ANodeRefusesAnInvalidConfig) {
  NetConfig config;
  config.connected_ttl_s = -1.0;
  EXPECT_THROW(HobosNetNode(config, 1, {"10.0.0.1", 1}, testing::testKey()), InputError);
}

}  // namespace
}  // namespace hobos::net
