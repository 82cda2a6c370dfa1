// The two tables (HOBOS paper, "HOBOSnet"): every node ever contacted, and connected nodes
// whose entries expire after a TTL of 10 s, reset by each message exchanged.

#include "hobos/net/peer_tables.h"

#include <gtest/gtest.h>

namespace hobos::net {
namespace {

const NetAddress kAddress{"10.0.0.2", 47471};

TEST(PeerTablesTest, ConnectedEntriesExpireAfterTheirTtl) {
  PeerTables tables(10.0);
  EXPECT_TRUE(tables.recordContact(2, kAddress, 100.0));  // newly in reach
  EXPECT_TRUE(tables.isConnected(2, 109.9));
  EXPECT_FALSE(tables.isConnected(2, 110.0));
  EXPECT_TRUE(tables.expire(109.9).empty());
  EXPECT_EQ(tables.expire(110.0), std::vector<RobotId>{2});
  // Expired from the connected table, never from the table of every node ever contacted.
  EXPECT_TRUE(tables.isKnown(2));
  EXPECT_EQ(tables.addressOf(2), kAddress);
  EXPECT_TRUE(tables.connected(110.0).empty());
}

TEST(PeerTablesTest, AnyMessageResetsTheTtl) {
  PeerTables tables(10.0);
  tables.recordContact(2, kAddress, 0.0);
  EXPECT_FALSE(tables.recordContact(2, std::nullopt, 9.0));  // still connected: not new
  EXPECT_EQ(tables.connectedUntil(2), 19.0);
  EXPECT_TRUE(tables.isConnected(2, 18.9));
  EXPECT_FALSE(tables.isConnected(2, 19.0));
  // Back in reach after expiry: a new connection, same known entry.
  EXPECT_TRUE(tables.recordContact(2, std::nullopt, 30.0));
  EXPECT_EQ(tables.known().at(2).first_contact_s, 0.0);
  EXPECT_EQ(tables.known().at(2).last_contact_s, 30.0);
}

TEST(PeerTablesTest, ARobotWithoutAddressIsNotEntered) {
  PeerTables tables(10.0);
  EXPECT_FALSE(tables.recordContact(3, std::nullopt, 0.0));
  EXPECT_FALSE(tables.isKnown(3));
  EXPECT_FALSE(tables.isConnected(3, 0.0));
}

}  // namespace
}  // namespace hobos::net
