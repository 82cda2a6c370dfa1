// Length-prefixed frames over loopback TCP: frames arrive whole and in order however the
// bytes are cut, a quiet peer times out, a closed one is reported, a lying length is refused.

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>

#include "hobos/core/error.h"
#include "hobos/net/transport/frame_stream.h"

namespace hobos::net {
namespace {

TEST(FrameStream, FramesArriveWholeAndInOrder) {
  FrameListener listener("127.0.0.1", 0);
  FrameStream client = FrameStream::connect("127.0.0.1", listener.port(), 5.0);
  std::optional<FrameStream> server = listener.accept(5.0);
  ASSERT_TRUE(server);
  std::vector<std::uint8_t> big(3'000'000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::uint8_t(i * 7);
  client.send(std::vector<std::uint8_t>{1, 2, 3});
  client.send(std::vector<std::uint8_t>{});
  client.send(big);
  EXPECT_EQ(server->receive(5.0), (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(server->receive(5.0), std::vector<std::uint8_t>{});
  EXPECT_EQ(server->receive(5.0), big);
  EXPECT_FALSE(server->receive(0.05));  // nothing more: a timeout, not an error
  server->send(std::vector<std::uint8_t>{9});
  EXPECT_EQ(client.receive(5.0), std::vector<std::uint8_t>{9});
}

TEST(FrameStream, AClosedPeerAndALyingLengthAreReported) {
  FrameListener listener("127.0.0.1", 0);
  {
    FrameStream client = FrameStream::connect("127.0.0.1", listener.port(), 5.0);
    std::optional<FrameStream> server = listener.accept(5.0);
    ASSERT_TRUE(server);
    client = FrameStream::connect("127.0.0.1", listener.port(), 5.0);  // the first one closes
    EXPECT_THROW((void)server->receive(5.0), ConnectionClosed);
    (void)listener.accept(5.0);
  }
  // Raw bytes announcing a frame beyond the limit.
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket raw(io);
  raw.connect({boost::asio::ip::make_address("127.0.0.1"), listener.port()});
  std::optional<FrameStream> server = listener.accept(5.0);
  ASSERT_TRUE(server);
  const std::uint8_t length[4] = {0xFF, 0xFF, 0xFF, 0x7F};
  boost::asio::write(raw, boost::asio::buffer(length));
  EXPECT_THROW((void)server->receive(5.0), InputError);
}

TEST(FrameStream, APortInUseAndNoServerGiveClearErrors) {
  FrameListener listener("127.0.0.1", 0);
  try {
    FrameListener again("127.0.0.1", listener.port());
    ADD_FAILURE() << "bound a port in use";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:"), std::string::npos);
  }
  const std::uint16_t port = listener.port();
  { FrameListener moved = std::move(listener); }  // closed
  try {
    (void)FrameStream::connect("127.0.0.1", port, 0.2);
    ADD_FAILURE() << "connected to nothing";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("could not connect"), std::string::npos);
  }
  EXPECT_THROW((void)FrameStream::connect("not-an-address", port, 0.1), InputError);
}

}  // namespace
}  // namespace hobos::net
