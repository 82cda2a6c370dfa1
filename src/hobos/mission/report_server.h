#pragma once
// Serves a report folder (report.html and the files beside it) over HTTP on one address of
// this machine, and pushes updates to the live pages connected back to it by WebSocket on
// /live: `hobos view DIR` and `hobos explore --serve PORT`. It runs on a thread of its own
// (Boost.Beast): publish() never blocks its caller, and a client that reads slowly gets the
// newest update, the ones in between dropped. Only GET and HEAD; a path with a ".." segment,
// or one leading out of the folder by a link, is refused (403).

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace hobos::mission {

struct ReportServerConfig {
  std::filesystem::path folder;
  std::string host = "127.0.0.1";  // an IP address of this machine
  std::uint16_t port = 8080;       // 0: a free port the system picks
  // A page served as report.html instead of the folder's (a live page, before the mission
  // wrote its report); the folder need not exist yet. None: the folder must hold a
  // report.html of this HOBOS's format (report_page.h, kReportFormatVersion).
  std::optional<std::string> page_html;
};

class ReportServer {
 public:
  // Starts serving. Throws InputError naming the folder, the host or the port: a folder that
  // does not exist or holds no report.html, a report.html of an older (or newer) format, a
  // host that is not an IP address of this machine, a port in use.
  explicit ReportServer(ReportServerConfig config);
  ~ReportServer();  // stop()
  ReportServer(const ReportServer&) = delete;
  ReportServer& operator=(const ReportServer&) = delete;

  [[nodiscard]] std::uint16_t port() const;   // the one bound (ReportServerConfig::port or free)
  [[nodiscard]] std::string pageUrl() const;  // http://host:port/report.html

  // What report.html is from now on: `html`, or (nullopt) the folder's file.
  void setPage(std::optional<std::string> html);

  // A message (text) for every page connected on /live, and for each page that connects
  // later, until the next one. `make` runs on the server's thread, once some page is there to
  // get it; a newer message replaces one not yet made, or not yet sent to a client. Returns at
  // once.
  void publish(std::function<std::string()> make);

  // Waits until every message published before has been made and written to each client
  // connected (or the client went away). False when `limit` passed first (a client that does
  // not read).
  [[nodiscard]] bool flush(std::chrono::milliseconds limit);

  // The clients connected on /live now.
  [[nodiscard]] std::size_t liveClients() const;

  // Blocks until SIGINT or SIGTERM (Ctrl-C).
  void waitForInterrupt();

  // Sends what is pending (for at most 2 s), closes every connection and stops. Idempotent.
  void stop();

  struct State;  // Beast stays in the .cpp

 private:
  std::shared_ptr<State> state_;
};

}  // namespace hobos::mission
