#pragma once
// Length-prefixed frames over one TCP connection, blocking with timeouts: the link between a
// sim server and the robot processes it serves (mission/sim_link.h). A frame is a 4-byte
// little-endian length and that many bytes. The stream carries bytes only; what they mean is
// checked by whoever decodes them.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace hobos::net {

// The peer closed the connection or it broke (a process that died).
class ConnectionClosed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FrameStream {
 public:
  // Frames longer than this are refused (a length that lies).
  static constexpr std::size_t kMaxFrameBytes = 256u << 20;

  // Connects to host:port, trying again until timeout_s has passed (the server may still be
  // starting). Throws InputError when it cannot.
  [[nodiscard]] static FrameStream connect(const std::string& host, std::uint16_t port,
                                           double timeout_s);
  FrameStream(FrameStream&&) noexcept;
  FrameStream& operator=(FrameStream&&) noexcept;
  ~FrameStream();

  // Throws ConnectionClosed when the connection is gone.
  void send(std::span<const std::uint8_t> frame);
  // The next frame, or nothing when none arrived within timeout_s. Throws ConnectionClosed
  // when the connection is gone, InputError for a length beyond kMaxFrameBytes.
  [[nodiscard]] std::optional<std::vector<std::uint8_t>> receive(double timeout_s);
  // Where the other end is, e.g. "127.0.0.1:51234".
  [[nodiscard]] std::string peer() const;

 private:
  friend class FrameListener;
  struct Impl;
  explicit FrameStream(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

class FrameListener {
 public:
  // Listens on host:port (0: any free port). Throws InputError when the port cannot be bound
  // (e.g. in use).
  FrameListener(const std::string& host, std::uint16_t port);
  FrameListener(FrameListener&&) noexcept;
  ~FrameListener();

  // A new connection, or nothing when none came within timeout_s (0: only one waiting now).
  [[nodiscard]] std::optional<FrameStream> accept(double timeout_s);
  [[nodiscard]] std::uint16_t port() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hobos::net
