// `hobos view`'s server (mission/report_server.h): a written report comes back over HTTP
// byte for byte, and what is not the folder's is refused; the folders, ports and pages it
// cannot serve give messages that name them; a client that reads slowly gets the newest of
// the live messages and holds nobody up.

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fstream>
#include <sstream>

#include "hobos/core/error.h"
#include "hobos/mission/report_page.h"
#include "hobos/mission/report_server.h"
#include "support/http_get.h"
#include "support/temp_folder.h"

namespace hobos::mission {
namespace {

namespace fs = std::filesystem;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

using Reply = test::HttpReply;
Reply get(std::uint16_t port, const std::string& target) { return test::httpGet(port, target); }

ReportPage smallPage() {
  ReportPage page;
  page.title = "served";
  page.robots.push_back({"r1", Rgb8{230, 97, 1}});
  page.trajectories.push_back({0, TrajectoryKind::kTrue, {Vec3d::Zero(), Vec3d(1, 2, 0)}});
  page.metrics = {{"sim_time_s", 12.5}};
  return page;
}

// A folder as a mission leaves it: report.html, metrics.json, a robot's folder.
void writeReportFolder(const fs::path& dir) {
  writeReportPage(dir / "report.html", smallPage());
  writeText(dir / "metrics.json", "{\"sim_time_s\": 12.5}\n");
  fs::create_directories(dir / "r1");
  std::string binary;
  for (int k = 0; k < 3000; ++k) binary += char(k * 7 % 256);
  writeText(dir / "r1" / "map.ply", binary);
}

std::string messageOf(const ReportServerConfig& config) {
  try {
    ReportServer server(config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReportServer, ServesTheReportsFilesByteForByte) {
  test::TempFolder folder("report_server");
  writeReportFolder(folder.path());
  ReportServer server({folder.path(), "127.0.0.1", 0, std::nullopt});
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.pageUrl(), "http://127.0.0.1:" + std::to_string(server.port()) + "/report.html");

  const std::string page = readText(folder.path() / "report.html");
  const Reply report = get(server.port(), "/report.html");
  EXPECT_EQ(report.status, 200u);
  EXPECT_EQ(report.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(report.body.size(), page.size());
  EXPECT_TRUE(report.body == page);
  EXPECT_TRUE(get(server.port(), "/").body == page);  // the folder is its report
  EXPECT_TRUE(get(server.port(), "/report.html?x=1").body == page);
  const Reply map = get(server.port(), "/r1/map.ply");
  EXPECT_EQ(map.status, 200u);
  EXPECT_TRUE(map.body == readText(folder.path() / "r1" / "map.ply"));
  const Reply metrics = get(server.port(), "/metrics.json");
  EXPECT_EQ(metrics.content_type, "application/json");
  EXPECT_EQ(metrics.body, "{\"sim_time_s\": 12.5}\n");
  EXPECT_EQ(get(server.port(), "/r1/./map.ply").body.size(), 3000u);
}

TEST(ReportServer, MissingFilesAre404AndPathsOutOfTheFolderAreRefused) {
  test::TempFolder root("report_server_paths");
  const fs::path dir = root.path() / "report";
  fs::create_directories(dir);
  writeReportFolder(dir);
  writeText(root.path() / "secret.txt", "not the report's");
  fs::create_symlink(root.path() / "secret.txt", dir / "link.txt");
  ReportServer server({dir, "127.0.0.1", 0, std::nullopt});

  const Reply missing = get(server.port(), "/nothing.html");
  EXPECT_EQ(missing.status, 404u);
  EXPECT_NE(missing.body.find("nothing.html"), std::string::npos);
  EXPECT_EQ(get(server.port(), "/r1").status, 404u);  // a folder is no file
  for (const std::string target :
       {"/../secret.txt", "/r1/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2fsecret.txt",
        "/..%5csecret.txt", "/r1/..", "/link.txt"}) {
    const Reply refused = get(server.port(), target);
    EXPECT_EQ(refused.status, 403u) << target;
    EXPECT_EQ(refused.body.find("not the report's"), std::string::npos) << target;
  }
  EXPECT_EQ(get(server.port(), "/%zz").status, 400u);
  EXPECT_EQ(get(server.port(), "/report.html").status, 200u);  // and it goes on serving
}

TEST(ReportServer, FoldersItCannotServeAreNamed) {
  test::TempFolder folder("report_server_folders");
  const fs::path none = folder.path() / "no-such-run";
  std::string message = messageOf({none, "127.0.0.1", 0, std::nullopt});
  EXPECT_NE(message.find(none.string() + " does not exist"), std::string::npos) << message;

  const fs::path empty = folder.path() / "empty-run";
  fs::create_directories(empty);
  writeText(empty / "metrics.json", "{}");
  message = messageOf({empty, "127.0.0.1", 0, std::nullopt});
  EXPECT_NE(message.find(empty.string() + " holds no report.html"), std::string::npos) << message;

  message = messageOf({empty / "metrics.json", "127.0.0.1", 0, std::nullopt});
  EXPECT_NE(message.find("is not a folder"), std::string::npos) << message;

  writeReportFolder(empty);
  message = messageOf({empty, "localhost:8080", 0, std::nullopt});
  EXPECT_NE(message.find("localhost:8080 is not an IP address"), std::string::npos) << message;
}

TEST(ReportServer, APortInUseIsNamed) {
  test::TempFolder folder("report_server_port");
  writeReportFolder(folder.path());
  ReportServer first({folder.path(), "127.0.0.1", 0, std::nullopt});
  const std::string message = messageOf({folder.path(), "127.0.0.1", first.port(), std::nullopt});
  EXPECT_NE(message.find("port " + std::to_string(first.port()) + " on 127.0.0.1 is in use"),
            std::string::npos)
      << message;
  EXPECT_EQ(get(first.port(), "/report.html").status, 200u);  // the first one goes on
}

// The page's head carries its format; older (or no version) and newer pages are not served.
TEST(ReportServer, ReportsOfAnotherFormatAreRefusedWithTheirVersion) {
  const std::string html = reportPageHtml(smallPage());
  const std::string meta = "<meta name=\"hobos-report-version\" content=\"" +
                           std::to_string(kReportFormatVersion) + "\">";
  const std::size_t at = html.find(meta);
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(at, html.find("</head>"));
  EXPECT_EQ(reportFormatVersion(html), kReportFormatVersion);

  test::TempFolder folder("report_server_versions");
  const auto pageWith = [&](const std::string& head_meta) {
    std::string page = html;
    page.replace(at, meta.size(), head_meta);
    writeText(folder.path() / "report.html", page);
    return messageOf({folder.path(), "127.0.0.1", 0, std::nullopt});
  };
  const std::string page = (folder.path() / "report.html").string();
  std::string message = pageWith("");  // as HOBOS wrote them before the version
  EXPECT_NE(message.find(page +
                         " was written by an older HOBOS (it carries no report format "
                         "version; this one serves version " +
                         std::to_string(kReportFormatVersion)),
            std::string::npos)
      << message;
  message = pageWith("<meta name=\"hobos-report-version\" content=\"1\">");
  EXPECT_NE(message.find(page + " was written by an older HOBOS (report format version 1, "),
            std::string::npos)
      << message;
  message = pageWith("<meta name=\"hobos-report-version\" content=\"99\">");
  EXPECT_NE(message.find("written by a newer HOBOS (report format version 99,"), std::string::npos)
      << message;
  EXPECT_EQ(pageWith(meta), "no error");
  // A version in the body is not the page's.
  EXPECT_EQ(reportFormatVersion("<html><head></head><body><meta name=\"hobos-report-version\" "
                                "content=\"2\"></body>"),
            std::nullopt);
}

// A WebSocket client of /live that reads only when told.
class LiveClient {
 public:
  explicit LiveClient(std::uint16_t port) : ws_(io_) {
    ws_.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    ws_.read_message_max(256 << 20);
    ws_.handshake("127.0.0.1", "/live");
  }
  std::string read() {
    beast::flat_buffer buffer;
    ws_.read(buffer);
    return beast::buffers_to_string(buffer.data());
  }

 private:
  asio::io_context io_;
  beast::websocket::stream<tcp::socket> ws_;
};

// 64 messages of 1 MB published to a client that reads nothing: publish() returns at once
// each time (the loop ends although the client reads nothing), and the client, when it
// reads, gets some of them in order and the newest last; more than the socket's buffers hold
// were dropped.
TEST(ReportServer, ASlowClientGetsTheNewestMessageAndHoldsNobodyUp) {
  test::TempFolder folder("report_server_slow");
  writeReportFolder(folder.path());
  ReportServer server({folder.path(), "127.0.0.1", 0, std::nullopt});
  LiveClient client(server.port());
  EXPECT_EQ(server.liveClients(), 1u);
  const auto big = std::make_shared<const std::string>(1 << 20, 'x');
  constexpr int kMessages = 64;
  for (int k = 0; k < kMessages; ++k)
    server.publish([k, big] { return std::to_string(k) + " " + *big; });
  std::vector<int> received;
  while (received.empty() || received.back() != kMessages - 1) {
    const std::string message = client.read();
    ASSERT_EQ(message.size(), big->size() + 1 + std::to_string(std::stoi(message)).size());
    received.push_back(std::stoi(message));
  }
  std::printf("  a client reading late received %zu of %d messages\n", received.size(), kMessages);
  EXPECT_LT(received.size(), std::size_t(kMessages));
  for (std::size_t k = 1; k < received.size(); ++k) EXPECT_LT(received[k - 1], received[k]);
  // A page connecting later gets the newest at once.
  LiveClient later(server.port());
  EXPECT_EQ(std::stoi(later.read()), kMessages - 1);
  EXPECT_TRUE(server.flush(std::chrono::seconds(60)));
}

}  // namespace
}  // namespace hobos::mission
