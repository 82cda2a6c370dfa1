#include "hobos/net/transport/asio_transport.h"

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <deque>
#include <map>

#include "hobos/core/error.h"
#include "hobos/net/frame_codec.h"

namespace hobos::net {

namespace asio = boost::asio;
using asio::ip::tcp;
using asio::ip::udp;
using boost::system::error_code;

namespace {

// A TCP connection this node opened to a peer: frames are written in order.
struct OutgoingLink {
  explicit OutgoingLink(asio::io_context& io) : socket(io) {}
  tcp::socket socket;
  std::deque<std::vector<std::uint8_t>> pending;
  bool connected = false;
  bool writing = false;
};

constexpr std::size_t kMaxDatagramBytes = 65507;

}  // namespace

struct AsioTransport::Impl : std::enable_shared_from_this<Impl> {
  Impl(asio::io_context& io, const NetConfig& config, RobotId self, const FleetAuthKey& key,
       AsioTransportConfig transport_config, Deliver deliver_to_app)
      : io(io),
        transport(std::move(transport_config)),
        deliver(std::move(deliver_to_app)),
        udp_socket(io),
        acceptor(io),
        timer(io),
        start_time(std::chrono::steady_clock::now()) {
    if (transport.advertised_host.empty())
      throw InputError("AsioTransportConfig: advertised_host must be set");
    if (!(transport.tick_period_s >= 0.0))
      throw InputError("AsioTransportConfig: tick_period_s must be >= 0");
    const auto bind_address = asio::ip::make_address(transport.bind_host);
    udp_socket.open(bind_address.is_v6() ? udp::v6() : udp::v4());
    udp_socket.set_option(asio::socket_base::reuse_address(true));
    udp_socket.set_option(asio::socket_base::broadcast(true));
    udp_socket.bind({bind_address, config.udp_port});
    const tcp::endpoint tcp_endpoint{bind_address, config.tcp_port};
    acceptor.open(tcp_endpoint.protocol());
    acceptor.set_option(asio::socket_base::reuse_address(true));
    acceptor.bind(tcp_endpoint);
    acceptor.listen();
    if (transport.discovery_targets.empty())
      transport.discovery_targets.push_back({asio::ip::address_v4::broadcast(), config.udp_port});
    node = std::make_unique<HobosNetNode>(
        config, self, NetAddress{transport.advertised_host, acceptor.local_endpoint().port()}, key);
  }

  double now_s() const {
    if (transport.clock) return transport.clock();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  }

  void start() {
    receiveDatagram();
    accept();
    scheduleTick();
  }

  void stop() {
    stopped = true;
    error_code ignored;
    udp_socket.close(ignored);
    acceptor.close(ignored);
    timer.cancel();
    for (auto& [address, link] : outgoing) link->socket.close(ignored);
    outgoing.clear();
  }

  void carryOut(std::vector<NetAction> actions) {
    for (NetAction& action : actions) {
      if (auto* broadcast = std::get_if<BroadcastDatagram>(&action)) {
        sendDatagram(std::move(broadcast->frame));
      } else if (auto* send = std::get_if<SendFrame>(&action)) {
        sendFrame(send->to, std::move(send->frame));
      } else if (deliver) {
        deliver(action);
      }
    }
  }

  void scheduleTick() {
    if (transport.tick_period_s == 0.0) return;
    timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(transport.tick_period_s)));
    timer.async_wait([self = shared_from_this()](const error_code& error) {
      if (error || self->stopped) return;
      self->carryOut(self->node->tick(self->now_s()));
      self->scheduleTick();
    });
  }

  // ---- UDP: discovery broadcasts in, the node's broadcasts out

  void receiveDatagram() {
    udp_socket.async_receive_from(
        asio::buffer(datagram), datagram_sender,
        [self = shared_from_this()](const error_code& error, std::size_t bytes) {
          if (self->stopped) return;
          if (!error)
            self->carryOut(
                self->node->receiveFrame(std::span(self->datagram.data(), bytes), self->now_s()));
          self->receiveDatagram();
        });
  }

  void sendDatagram(std::vector<std::uint8_t> frame) {
    if (frame.size() > kMaxDatagramBytes) return;
    auto shared = std::make_shared<std::vector<std::uint8_t>>(std::move(frame));
    for (const udp::endpoint& target : transport.discovery_targets)
      udp_socket.async_send_to(asio::buffer(*shared), target,
                               [shared](const error_code&, std::size_t) {});
  }

  // ---- TCP in: one reading loop per accepted connection

  void accept() {
    acceptor.async_accept([self = shared_from_this()](const error_code& error, tcp::socket socket) {
      if (self->stopped) return;
      if (!error) self->readFrame(std::make_shared<tcp::socket>(std::move(socket)));
      self->accept();
    });
  }

  void readFrame(std::shared_ptr<tcp::socket> socket) {
    auto frame = std::make_shared<std::vector<std::uint8_t>>(kFrameLengthBytes);
    asio::async_read(
        *socket, asio::buffer(*frame),
        [self = shared_from_this(), socket, frame](const error_code& error, std::size_t) {
          if (error || self->stopped) return;
          const std::size_t total = *announcedFrameBytes(*frame);
          if (total < kFrameOverheadBytes || total > self->node->config().max_frame_bytes) {
            // Counted by the node as a wrong length; the stream cannot be resynchronised.
            self->carryOut(self->node->receiveFrame(*frame, self->now_s()));
            return;
          }
          frame->resize(total);
          asio::async_read(
              *socket, asio::buffer(frame->data() + kFrameLengthBytes, total - kFrameLengthBytes),
              [self, socket, frame](const error_code& body_error, std::size_t) {
                if (body_error || self->stopped) return;
                self->carryOut(self->node->receiveFrame(*frame, self->now_s()));
                self->readFrame(socket);
              });
        });
  }

  // ---- TCP out: one connection per peer address, frames in order

  void sendFrame(const NetAddress& to, std::vector<std::uint8_t> frame) {
    auto& link = outgoing[to];
    if (!link) {
      link = std::make_shared<OutgoingLink>(io);
      connect(to, link);
    }
    if (link->pending.size() >= transport.max_pending_frames_per_peer) return;
    link->pending.push_back(std::move(frame));
    if (link->connected) writeNext(to, link);
  }

  void connect(const NetAddress& to, std::shared_ptr<OutgoingLink> link) {
    error_code error;
    const auto address = asio::ip::make_address(to.host, error);
    if (error) {  // not an IP address: nothing to connect to
      outgoing.erase(to);
      return;
    }
    link->socket.async_connect(
        {address, to.port}, [self = shared_from_this(), to, link](const error_code& connect_error) {
          if (self->stopped) return;
          if (connect_error) {
            self->dropLink(to, link);
            return;
          }
          link->socket.set_option(tcp::no_delay(true));
          link->connected = true;
          self->writeNext(to, link);
        });
  }

  void writeNext(const NetAddress& to, const std::shared_ptr<OutgoingLink>& link) {
    if (link->writing || link->pending.empty()) return;
    link->writing = true;
    asio::async_write(link->socket, asio::buffer(link->pending.front()),
                      [self = shared_from_this(), to, link](const error_code& error, std::size_t) {
                        if (self->stopped) return;
                        link->writing = false;
                        if (error) {
                          self->dropLink(to, link);
                          return;
                        }
                        link->pending.pop_front();
                        self->writeNext(to, link);
                      });
  }

  // A failed connection loses its pending frames; the next frame opens a new one.
  void dropLink(const NetAddress& to, const std::shared_ptr<OutgoingLink>& link) {
    error_code ignored;
    link->socket.close(ignored);
    const auto it = outgoing.find(to);
    if (it != outgoing.end() && it->second == link) outgoing.erase(it);
  }

  asio::io_context& io;
  AsioTransportConfig transport;
  Deliver deliver;
  udp::socket udp_socket;
  tcp::acceptor acceptor;
  asio::steady_timer timer;
  std::chrono::steady_clock::time_point start_time;
  std::unique_ptr<HobosNetNode> node;
  std::array<std::uint8_t, kMaxDatagramBytes> datagram{};
  udp::endpoint datagram_sender;
  std::map<NetAddress, std::shared_ptr<OutgoingLink>> outgoing;
  bool stopped = false;
};

AsioTransport::AsioTransport(asio::io_context& io, const NetConfig& config, RobotId self,
                             const FleetAuthKey& key, AsioTransportConfig transport,
                             Deliver deliver)
    : impl_(std::make_shared<Impl>(io, config, self, key, std::move(transport),
                                   std::move(deliver))) {}

AsioTransport::~AsioTransport() { impl_->stop(); }

void AsioTransport::setDiscoveryTargets(std::vector<udp::endpoint> targets) {
  impl_->transport.discovery_targets = std::move(targets);
}
void AsioTransport::start() { impl_->start(); }
void AsioTransport::stop() { impl_->stop(); }

void AsioTransport::post(std::function<std::vector<NetAction>(HobosNetNode&, double)> request) {
  asio::post(impl_->io, [impl = impl_, request = std::move(request)] {
    if (impl->stopped) return;
    impl->carryOut(request(*impl->node, impl->now_s()));
  });
}

void AsioTransport::tick() {
  post([](HobosNetNode& node, double now_s) { return node.tick(now_s); });
}

std::uint16_t AsioTransport::udpPort() const {
  error_code ignored;
  return impl_->udp_socket.local_endpoint(ignored).port();
}
std::uint16_t AsioTransport::tcpPort() const { return impl_->node->address().port; }
const HobosNetNode& AsioTransport::node() const { return *impl_->node; }

}  // namespace hobos::net
