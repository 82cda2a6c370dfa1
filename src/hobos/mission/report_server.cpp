#include "hobos/mission/report_server.h"

#include <algorithm>
#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <future>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/mission/report_page.h"

namespace hobos::mission {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace fs = std::filesystem;
using tcp = asio::ip::tcp;
using Message = std::shared_ptr<const std::string>;

namespace {

class LiveSession;
class HttpSession;

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const char* contentType(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".txt" || ext == ".md" || ext == ".tum" || ext == ".yaml") return "text/plain";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

// "%2e%2E" -> "..": the path a request names, or nullopt when its escapes are broken.
std::optional<std::string> percentDecoded(std::string_view text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '%') {
      out += text[k];
      continue;
    }
    if (k + 2 >= text.size()) return std::nullopt;
    const auto hex = [](char c) {
      return c >= '0' && c <= '9'   ? c - '0'
             : c >= 'a' && c <= 'f' ? c - 'a' + 10
             : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                    : -1;
    };
    const int high = hex(text[k + 1]), low = hex(text[k + 2]);
    if (high < 0 || low < 0) return std::nullopt;
    out += char(16 * high + low);
    k += 2;
  }
  return out;
}

}  // namespace

struct ReportServer::State {
  // The sessions' destructors run on the server's thread, or when `io` is destroyed (its
  // handlers with them): what they touch is declared before `io`, and left alone then.
  ~State() { destroying = true; }
  bool destroying = false;
  std::vector<std::weak_ptr<LiveSession>> live;
  std::vector<std::weak_ptr<HttpSession>> http;
  std::atomic<std::size_t> live_clients{0};
  bool stopping = false;

  asio::io_context io;
  tcp::acceptor acceptor{io};
  asio::steady_timer grace{io};
  fs::path folder;
  std::string host;
  std::uint16_t port = 0;
  std::thread thread;
  std::mutex stop_mutex;
  bool stopped = false;

  mutable std::mutex page_mutex;
  Message page;  // report.html instead of the folder's; null: the file

  std::mutex publish_mutex;
  std::function<std::string()> next;  // the newest message not yet made
  bool make_posted = false;

  // On the server's thread only (and the ones above):
  Message latest;
  std::function<std::string()> unmade;  // the newest, while no page is connected to get it
  std::vector<std::function<void()>> flush_waiters;

  void accept();
  void take(std::function<std::string()> make);
  Message newest();
  void broadcast(const Message& message);
  void checkFlushed();
  void checkFinished();
};

namespace {

// One page connected on /live: the newest message not yet sent waits in `pending_`; a write
// that finds one there sends it next, so that a slow client skips the ones in between.
class LiveSession : public std::enable_shared_from_this<LiveSession> {
 public:
  LiveSession(tcp::socket socket, ReportServer::State& state)
      : ws_(std::move(socket)), state_(state) {
    ++state_.live_clients;
  }
  ~LiveSession() {
    --state_.live_clients;
    state_.checkFinished();
  }

  // Registered before the handshake, so that a page that saw its socket open misses nothing.
  void start(http::request<http::string_body> request) {
    pending_ = state_.newest();
    request_ = std::move(request);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->fail();
      self->open_ = true;
      self->read();
      self->sendNext();
    });
  }

  void deliver(const Message& message) {
    pending_ = message;
    if (open_ && !writing_) sendNext();
  }

  [[nodiscard]] bool idle() const { return failed_ || (!pending_ && !writing_); }

  void close() {
    closing_ = true;
    if (open_ && !writing_ && !pending_) closeNow();
  }

 private:
  void sendNext() {
    if (failed_) return;
    if (!pending_) {
      if (closing_) closeNow();
      state_.checkFlushed();
      return;
    }
    writing_ = std::move(pending_);
    pending_.reset();
    ws_.text(true);
    ws_.async_write(asio::buffer(*writing_),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_.reset();
                      if (ec) return self->fail();
                      self->sendNext();
                    });
  }

  // The page sends nothing; reading keeps the socket's control frames (ping, close) going.
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) return self->fail();
      self->buffer_.consume(n);
      self->read();
    });
  }

  void closeNow() {
    if (close_sent_) return;
    close_sent_ = true;
    ws_.async_close(websocket::close_code::going_away,
                    [self = shared_from_this()](beast::error_code) {});
  }

  void fail() {
    failed_ = true;
    pending_.reset();
    state_.checkFlushed();
  }

  websocket::stream<tcp::socket> ws_;
  ReportServer::State& state_;
  http::request<http::string_body> request_;  // the upgrade, kept until it is answered
  beast::flat_buffer buffer_;
  Message pending_, writing_;
  bool open_ = false, failed_ = false, closing_ = false, close_sent_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ReportServer::State& state)
      : socket_(std::move(socket)), state_(state) {}
  ~HttpSession() { state_.checkFinished(); }

  void read() {
    request_ = {};
    http::async_read(socket_, buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return;  // closed, or not HTTP
                       self->handle();
                     });
  }

  void close() {
    beast::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

 private:
  void handle() {
    if (websocket::is_upgrade(request_)) {
      if (request_.target() != "/live" || state_.stopping)
        return respond(http::status::not_found, "text/plain", "no WebSocket here but /live\n");
      auto session = std::make_shared<LiveSession>(std::move(socket_), state_);
      state_.live.push_back(session);
      session->start(std::move(request_));
      return;
    }
    if (request_.method() != http::verb::get && request_.method() != http::verb::head)
      return respond(http::status::method_not_allowed, "text/plain", "GET or HEAD only\n");
    std::string_view target(request_.target().data(), request_.target().size());
    target = target.substr(0, target.find_first_of("?#"));
    const std::optional<std::string> path = percentDecoded(target);
    if (!path || path->empty() || path->front() != '/')
      return respond(http::status::bad_request, "text/plain", "not a path\n");
    // Every segment a name in the folder: none is "..", none holds a backslash or a NUL.
    fs::path relative;
    std::istringstream segments(path->substr(1));
    for (std::string segment; std::getline(segments, segment, '/');) {
      if (segment == ".." || segment.find_first_of(std::string("\\\0", 2)) != std::string::npos)
        return respond(http::status::forbidden, "text/plain",
                       "only the files of the report's folder are served\n");
      if (!segment.empty() && segment != ".") relative /= segment;
    }
    if (relative.empty()) relative = "report.html";
    if (relative == "report.html") {
      Message page;
      {
        std::lock_guard lock(state_.page_mutex);
        page = state_.page;
      }
      if (page) return respond(http::status::ok, contentType(relative), *page);
    }
    const fs::path file = state_.folder / relative;
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(file, ec);
    const auto [end, ignored] =
        std::mismatch(state_.folder.begin(), state_.folder.end(), real.begin(), real.end());
    if (ec || end != state_.folder.end())  // a link out of the folder
      return respond(http::status::forbidden, "text/plain",
                     "only the files of the report's folder are served\n");
    if (!fs::is_regular_file(real, ec))
      return respond(http::status::not_found, "text/plain",
                     "no " + relative.generic_string() + " in the report's folder\n");
    respond(http::status::ok, contentType(relative), readFile(real));
  }

  void respond(http::status status, const char* type, std::string body) {
    auto response = std::make_shared<http::response<http::string_body>>(status, request_.version());
    response->set(http::field::server, "hobos");
    response->set(http::field::content_type, type);
    response->set(http::field::cache_control, "no-store");
    const bool head = request_.method() == http::verb::head;
    response->content_length(body.size());
    if (!head) response->body() = std::move(body);
    response->keep_alive(request_.keep_alive() && !state_.stopping);
    http::async_write(socket_, *response,
                      [self = shared_from_this(), response](beast::error_code ec, std::size_t) {
                        if (ec || !response->keep_alive()) return self->close();
                        self->read();
                      });
  }

  tcp::socket socket_;
  ReportServer::State& state_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

}  // namespace

void ReportServer::State::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // closed by stop()
    auto session = std::make_shared<HttpSession>(std::move(socket), *this);
    std::erase_if(http, [](const std::weak_ptr<HttpSession>& s) { return s.expired(); });
    http.push_back(session);
    session->read();
    accept();
  });
}

// Made only when some page is there to get it: with none, the mission's updates cost nothing
// but their copy.
void ReportServer::State::take(std::function<std::string()> make) {
  unmade = std::move(make);
  if (live_clients == 0) return;
  if (Message message = newest()) broadcast(message);
  checkFlushed();
}

Message ReportServer::State::newest() {
  if (unmade) {
    try {
      latest = std::make_shared<const std::string>(unmade());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "report server: no update sent: %s\n", e.what());
    }
    unmade = nullptr;
  }
  return latest;
}

void ReportServer::State::broadcast(const Message& message) {
  latest = message;
  std::erase_if(live, [](const std::weak_ptr<LiveSession>& s) { return s.expired(); });
  for (const auto& weak : live)
    if (auto session = weak.lock()) session->deliver(message);
  checkFlushed();
}

void ReportServer::State::checkFlushed() {
  if (flush_waiters.empty()) return;
  for (const auto& weak : live)
    if (auto session = weak.lock(); session && !session->idle()) return;
  for (auto& done : flush_waiters) done();
  flush_waiters.clear();
}

void ReportServer::State::checkFinished() {
  if (!stopping || destroying) return;
  for (const auto& weak : live)
    if (!weak.expired()) return;
  for (const auto& weak : http)
    if (!weak.expired()) return;
  grace.cancel();
}

ReportServer::ReportServer(ReportServerConfig config) : state_(std::make_shared<State>()) {
  State& s = *state_;
  const std::string folder = config.folder.string();
  if (!config.page_html) {
    if (!fs::exists(config.folder))
      throw InputError("the report folder " + folder + " does not exist");
    if (!fs::is_directory(config.folder))
      throw InputError(folder + " is not a folder: give the folder that holds report.html");
    const fs::path page = config.folder / "report.html";
    if (!fs::is_regular_file(page))
      throw InputError("the folder " + folder +
                       " holds no report.html: give a folder a mission wrote (hobos explore "
                       "--out, hobos scavenge --out)");
    std::string head(16384, '\0');
    std::ifstream in(page, std::ios::binary);
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    const std::optional<int> version = reportFormatVersion(head);
    const std::string ours = std::to_string(kReportFormatVersion);
    if (!version)
      throw InputError(page.string() +
                       " was written by an older HOBOS (it carries no report format version; "
                       "this one serves version " +
                       ours + "): run the mission again to write it anew");
    if (*version < kReportFormatVersion)
      throw InputError(page.string() + " was written by an older HOBOS (report format version " +
                       std::to_string(*version) + ", this one serves version " + ours +
                       "): run the mission again to write it anew");
    if (*version > kReportFormatVersion)
      throw InputError(page.string() + " was written by a newer HOBOS (report format version " +
                       std::to_string(*version) + ", this one serves version " + ours +
                       "): view it with that HOBOS");
  } else {
    s.page = std::make_shared<const std::string>(std::move(*config.page_html));
  }
  std::error_code fs_error;
  s.folder = fs::weakly_canonical(fs::absolute(config.folder), fs_error);
  if (s.folder.filename().empty()) s.folder = s.folder.parent_path();  // "dir/"
  if (fs_error) throw InputError("the report folder " + folder + ": " + fs_error.message());
  s.host = config.host;

  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(config.host, ec);
  if (ec) throw InputError("--host " + config.host + " is not an IP address (e.g. 127.0.0.1)");
  const tcp::endpoint endpoint(address, config.port);
  s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  const std::string where = config.host + ":" + std::to_string(config.port);
  if (ec == asio::error::address_in_use)
    throw InputError("port " + std::to_string(config.port) + " on " + config.host +
                     " is in use (by another program, or another hobos view): choose another "
                     "with --port, or 0 for any free one");
  if (ec == boost::system::errc::address_not_available)
    throw InputError("--host " + config.host + " is not an address of this machine");
  if (ec == asio::error::access_denied)
    throw InputError("port " + std::to_string(config.port) + " on " + config.host +
                     " needs privileges: choose one above 1023 with --port");
  if (ec) throw InputError("cannot serve the report on " + where + ": " + ec.message());
  s.port = s.acceptor.local_endpoint().port();
  s.accept();
  s.thread = std::thread([&s] {
    for (;;) {
      try {
        s.io.run();
        return;
      } catch (const std::exception& e) {  // a handler's; the server goes on
        std::fprintf(stderr, "report server: %s\n", e.what());
      }
    }
  });
}

ReportServer::~ReportServer() { stop(); }

std::uint16_t ReportServer::port() const { return state_->port; }

std::string ReportServer::pageUrl() const {
  const bool v6 = state_->host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + state_->host + "]" : state_->host) + ":" +
         std::to_string(state_->port) + "/report.html";
}

void ReportServer::setPage(std::optional<std::string> html) {
  Message page = html ? std::make_shared<const std::string>(std::move(*html)) : nullptr;
  std::lock_guard lock(state_->page_mutex);
  state_->page = std::move(page);
}

void ReportServer::publish(std::function<std::string()> make) {
  State& s = *state_;
  std::lock_guard lock(s.publish_mutex);
  s.next = std::move(make);
  if (s.make_posted) return;  // the one posted takes the newest
  s.make_posted = true;
  asio::post(s.io, [&s] {
    std::function<std::string()> make_now;
    {
      std::lock_guard lock(s.publish_mutex);
      make_now = std::move(s.next);
      s.next = nullptr;
      s.make_posted = false;
    }
    if (make_now) s.take(std::move(make_now));
  });
}

bool ReportServer::flush(std::chrono::milliseconds limit) {
  auto done = std::make_shared<std::promise<void>>();
  std::future<void> flushed = done->get_future();
  {
    std::lock_guard lock(state_->stop_mutex);
    if (state_->stopped) return true;
    asio::post(state_->io, [s = state_.get(), done] {
      s->flush_waiters.push_back([done] { done->set_value(); });
      s->checkFlushed();
    });
  }
  return flushed.wait_for(limit) == std::future_status::ready;
}

std::size_t ReportServer::liveClients() const { return state_->live_clients; }

void ReportServer::waitForInterrupt() {
  asio::io_context signals_io;
  asio::signal_set signals(signals_io, SIGINT, SIGTERM);
  signals.async_wait([](beast::error_code, int) {});
  signals_io.run();  // returns once the signal came
}

void ReportServer::stop() {
  State& s = *state_;
  {
    std::lock_guard lock(s.stop_mutex);
    if (s.stopped) return;
    s.stopped = true;
  }
  asio::post(s.io, [&s] {
    s.stopping = true;
    beast::error_code ignored;
    s.acceptor.close(ignored);
    for (const auto& weak : s.http)
      if (auto session = weak.lock()) session->close();
    for (const auto& weak : s.live)
      if (auto session = weak.lock()) session->close();
    for (auto& done : s.flush_waiters) done();
    s.flush_waiters.clear();
    // Clients that do not read get 2 s to take what is pending.
    s.grace.expires_after(std::chrono::seconds(2));
    s.grace.async_wait([&s](beast::error_code ec) {
      if (!ec) s.io.stop();
    });
    s.checkFinished();
  });
  if (s.thread.joinable()) s.thread.join();
}

}  // namespace hobos::mission
