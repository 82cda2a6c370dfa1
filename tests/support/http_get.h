#pragma once
// One HTTP GET on loopback with a plain Beast client, for the tests of the report server.

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <cstdint>
#include <string>

namespace hobos::test {

struct HttpReply {
  unsigned status = 0;
  std::string content_type, body;
};

// `target` goes out as it is (no normalization).
inline HttpReply httpGet(std::uint16_t port, const std::string& target) {
  namespace http = boost::beast::http;
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket(io);
  socket.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> request{http::verb::get, target, 11};
  request.set(http::field::host, "127.0.0.1");
  http::write(socket, request);
  boost::beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 << 20);
  http::read(socket, buffer, parser);
  const auto& response = parser.get();
  return {response.result_int(), std::string(response[http::field::content_type]), response.body()};
}

}  // namespace hobos::test
