#include "hobos/net/transport/frame_stream.h"

#include <poll.h>

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "hobos/core/error.h"

namespace hobos::net {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

Clock::time_point deadlineAfter(double timeout_s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::max(0.0, timeout_s)));
}

// Waits until `fd` is readable or the deadline passes; true when readable.
bool waitReadable(int fd, Clock::time_point deadline) {
  while (true) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p{fd, POLLIN, 0};
    const int n = ::poll(&p, 1, int(std::max<std::int64_t>(0, left.count())));
    if (n > 0) return true;
    if (n == 0) return false;
    if (errno != EINTR) throw ConnectionClosed(std::string("poll failed: ") + std::strerror(errno));
  }
}

}  // namespace

struct FrameStream::Impl {
  Impl() : io(std::make_unique<asio::io_context>()), socket(*io) {}
  std::unique_ptr<asio::io_context> io;
  tcp::socket socket;
  std::vector<std::uint8_t> buffer;  // bytes received, not yet a whole frame
};

FrameStream::FrameStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FrameStream::FrameStream(FrameStream&&) noexcept = default;
FrameStream& FrameStream::operator=(FrameStream&&) noexcept = default;
FrameStream::~FrameStream() = default;

FrameStream FrameStream::connect(const std::string& host, std::uint16_t port, double timeout_s) {
  auto impl = std::make_unique<Impl>();
  boost::system::error_code error;
  const auto address = asio::ip::make_address(host, error);
  if (error) throw InputError("'" + host + "' is not an IP address");
  const auto deadline = deadlineAfter(timeout_s);
  while (true) {
    impl->socket.connect({address, port}, error);
    if (!error) break;
    impl->socket.close();
    if (Clock::now() >= deadline)
      throw InputError("could not connect to " + host + ":" + std::to_string(port) + " within " +
                       std::to_string(int(timeout_s)) + " s: " + error.message());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  impl->socket.set_option(tcp::no_delay(true));
  return FrameStream(std::move(impl));
}

void FrameStream::send(std::span<const std::uint8_t> frame) {
  const auto n = std::uint32_t(frame.size());
  const std::uint8_t length[4] = {std::uint8_t(n), std::uint8_t(n >> 8), std::uint8_t(n >> 16),
                                  std::uint8_t(n >> 24)};
  boost::system::error_code error;
  const std::array<asio::const_buffer, 2> buffers{asio::buffer(length),
                                                  asio::buffer(frame.data(), frame.size())};
  asio::write(impl_->socket, buffers, error);
  if (error) throw ConnectionClosed("connection to " + peer() + " lost: " + error.message());
}

std::optional<std::vector<std::uint8_t>> FrameStream::receive(double timeout_s) {
  const auto deadline = deadlineAfter(timeout_s);
  std::vector<std::uint8_t>& buffer = impl_->buffer;
  while (true) {
    if (buffer.size() >= 4) {
      const std::size_t n = std::size_t(buffer[0]) | std::size_t(buffer[1]) << 8 |
                            std::size_t(buffer[2]) << 16 | std::size_t(buffer[3]) << 24;
      if (n > kMaxFrameBytes)
        throw InputError("frame of " + std::to_string(n) + " bytes from " + peer() + " (at most " +
                         std::to_string(kMaxFrameBytes) + ")");
      if (buffer.size() >= 4 + n) {
        std::vector<std::uint8_t> frame(buffer.begin() + 4, buffer.begin() + 4 + std::ptrdiff_t(n));
        buffer.erase(buffer.begin(), buffer.begin() + 4 + std::ptrdiff_t(n));
        return frame;
      }
    }
    if (!waitReadable(impl_->socket.native_handle(), deadline)) return std::nullopt;
    std::uint8_t chunk[64 * 1024];
    boost::system::error_code error;
    const std::size_t got = impl_->socket.read_some(asio::buffer(chunk), error);
    if (error) throw ConnectionClosed("connection to " + peer() + " closed: " + error.message());
    buffer.insert(buffer.end(), chunk, chunk + got);
  }
}

std::string FrameStream::peer() const {
  boost::system::error_code error;
  const tcp::endpoint end = impl_->socket.remote_endpoint(error);
  if (error) return "a closed connection";
  return end.address().to_string() + ":" + std::to_string(end.port());
}

struct FrameListener::Impl {
  Impl() : io(std::make_unique<asio::io_context>()), acceptor(*io) {}
  std::unique_ptr<asio::io_context> io;
  tcp::acceptor acceptor;
};

FrameListener::FrameListener(const std::string& host, std::uint16_t port)
    : impl_(std::make_unique<Impl>()) {
  boost::system::error_code error;
  const auto address = asio::ip::make_address(host, error);
  if (error) throw InputError("'" + host + "' is not an IP address");
  const tcp::endpoint endpoint{address, port};
  impl_->acceptor.open(endpoint.protocol());
  impl_->acceptor.set_option(asio::socket_base::reuse_address(true));
  impl_->acceptor.bind(endpoint, error);
  if (error)
    throw InputError("cannot listen on " + host + ":" + std::to_string(port) + ": " +
                     error.message());
  impl_->acceptor.listen();
}

FrameListener::FrameListener(FrameListener&&) noexcept = default;
FrameListener::~FrameListener() = default;

std::optional<FrameStream> FrameListener::accept(double timeout_s) {
  if (!waitReadable(impl_->acceptor.native_handle(), deadlineAfter(timeout_s))) return std::nullopt;
  auto stream = std::make_unique<FrameStream::Impl>();
  boost::system::error_code error;
  impl_->acceptor.accept(stream->socket, error);
  if (error) return std::nullopt;
  stream->socket.set_option(tcp::no_delay(true), error);
  return FrameStream(std::move(stream));
}

std::uint16_t FrameListener::port() const { return impl_->acceptor.local_endpoint().port(); }

}  // namespace hobos::net
