// `hobos explore --serve` (mission/explore_live_view.h): while a small exploration runs, the
// pages connected to its server get the mission's own numbers, update by update: a WebSocket
// client reads every update's simulated time and coverage, and headless Chromium (driven over
// its DevTools pipe, background networking off) shows them in the page's plots as they come,
// then the final report with its map.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <csignal>
#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "hobos/mission/explore_live_view.h"
#include "hobos/mission/explore_outputs.h"
#include "support/http_get.h"
#include "support/small_mission.h"
#include "support/temp_folder.h"
#include "support/two_rooms.h"

extern char** environ;

namespace hobos::mission {
namespace {

namespace fs = std::filesystem;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using nlohmann::json;

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr auto kHangGuard = std::chrono::seconds(120);  // only against a hang, never met

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string get(std::uint16_t port, const std::string& target) {
  return test::httpGet(port, target).body;
}

sim::World world() {
  return test::twoRooms({{"r1", Vec3d(1.2, 1.2, 0), M_PI}, {"r2", Vec3d(1.2, 3.8, 0), M_PI}});
}

// A plot's series by key, from a page's data.
const json* seriesOf(const json& data, const std::string& plot, const std::string& key) {
  for (const json& p : data["plots"])
    if (p["key"] == plot)
      for (const json& s : p["series"])
        if (s["key"] == key) return &s;
  return nullptr;
}

// The page rounds values to 6 significant digits.
void expectNearRounded(double page, double mission, const std::string& what) {
  EXPECT_NEAR(page, mission, 1e-5 * std::max(1e-3, std::abs(mission))) << what;
}

// Each update holds the coverage and traffic samples so far, equal to the mission's.
void expectUpdateMatches(const json& data, const ExploreMissionResult& result, std::size_t samples,
                         const std::string& where) {
  const json* fleet = seriesOf(data, "coverage", "fleet-grid");
  const json* truth = seriesOf(data, "coverage", "fleet-truth");
  ASSERT_TRUE(fleet && truth) << where;
  ASSERT_EQ((*fleet)["values"].size(), samples) << where;
  for (std::size_t k = 0; k < samples; ++k) {
    expectNearRounded((*fleet)["time_s"][k], result.coverage[k].time_s, where + " time");
    expectNearRounded((*fleet)["values"][k], result.coverage[k].grid, where + " grid");
    expectNearRounded((*truth)["values"][k], result.coverage[k].truth, where + " truth");
  }
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const json* robot = seriesOf(data, "coverage", "robot-" + std::to_string(i));
    ASSERT_TRUE(robot) << where;
    ASSERT_EQ((*robot)["values"].size(), samples) << where;
    if (samples)
      expectNearRounded((*robot)["values"][samples - 1], result.robots[i].samples[samples - 1].grid,
                        where + " robot " + std::to_string(i));
    // Its HOBOSnet traffic so far, in MB.
    const json* sent = seriesOf(data, "traffic", "robot-" + std::to_string(i) + "-sent");
    ASSERT_TRUE(sent) << where;
    ASSERT_EQ((*sent)["values"].size(), samples) << where;
    if (samples)
      expectNearRounded((*sent)["values"][samples - 1],
                        double(result.robots[i].samples[samples - 1].bytes_sent) / 1e6,
                        where + " robot " + std::to_string(i) + " sent");
  }
}

TEST(LiveReport, AWebSocketClientGetsEveryUpdateWithTheMissionsNumbers) {
  test::TempFolder folder("live_report_ws");
  const ExploreMissionConfig config = test::smallMission();
  ExploreLiveView live({folder.path(), "127.0.0.1", 0, {}});
  // Before the mission: a live page, not the folder's (which holds none yet).
  EXPECT_NE(get(live.server().port(), "/report.html").find("\"live\":true"), std::string::npos);

  asio::io_context io;
  beast::websocket::stream<tcp::socket> client(io);
  client.next_layer().connect(
      tcp::endpoint(asio::ip::make_address("127.0.0.1"), live.server().port()));
  client.read_message_max(256 << 20);
  client.handshake("127.0.0.1", "/live");
  std::vector<json> messages;
  std::thread reader([&] {
    for (;;) {
      beast::flat_buffer buffer;
      client.read(buffer);
      messages.push_back(json::parse(beast::buffers_to_string(buffer.data())));
      if (messages.back()["final"] == true) return;
    }
  });
  // Every update written to the client before the mission goes on: none is skipped here.
  std::size_t updates = 0;
  const ExploreMissionResult result =
      runExploreMission(world(), config, {}, [&](const ExploreMissionResult& so_far) {
        live.update(so_far);
        ++updates;
        EXPECT_TRUE(live.server().flush(kHangGuard));
      });
  writeExploreOutputs(folder.path(), result, config);
  live.finish(result);
  reader.join();
  std::printf("  %zu updates over %.1f s simulated, %zu coverage samples\n", messages.size(),
              result.sim_time_s, result.coverage.size());

  // One update before the first step, one per coverage sample, the final one.
  ASSERT_EQ(updates, result.coverage.size() + 1);
  ASSERT_EQ(messages.size(), updates + 1);
  for (std::size_t k = 0; k + 1 < messages.size(); ++k) {
    const json& m = messages[k];
    const std::string where = "update " + std::to_string(k);
    EXPECT_EQ(m["type"], "report");
    EXPECT_EQ(m["final"], false);
    EXPECT_EQ(m["data"]["live"], true);
    EXPECT_EQ(m["data"]["version"], kReportFormatVersion);
    EXPECT_DOUBLE_EQ(m["time_s"].get<double>(), k == 0 ? 0.0 : result.coverage[k - 1].time_s);
    if (k > 0) {
      EXPECT_GT(m["time_s"].get<double>(), messages[k - 1]["time_s"].get<double>());
    }
    expectUpdateMatches(m["data"], result, k, where);
    // The trajectories so far: true and estimated, each robot's.
    EXPECT_EQ(m["data"]["trajectories"].size(), 2 * result.robots.size()) << where;
    EXPECT_TRUE(m["data"]["mesh"].is_null()) << where;  // the map comes at the end
  }
  const json& last = messages.back();
  EXPECT_EQ(last["final"], true);
  EXPECT_DOUBLE_EQ(last["time_s"].get<double>(), result.sim_time_s);
  EXPECT_EQ(last["data"]["live"], false);
  EXPECT_FALSE(last["data"]["mesh"].is_null());
  const json metrics = json::parse(readText(folder.path() / "metrics.json"));
  EXPECT_EQ(last["data"]["metrics"], metrics);
  expectUpdateMatches(last["data"], result, result.coverage.size(), "final");
  // From now on the folder's report.html, byte for byte.
  EXPECT_TRUE(get(live.server().port(), "/report.html") == readText(folder.path() / "report.html"));
}

// Headless Chromium over --remote-debugging-pipe: commands in on its fd 3, answers and events
// out on its fd 4, each a JSON text ending in a NUL.
class DevTools {
 public:
  DevTools(const fs::path& profile, const fs::path& log) {
    int to_browser[2], from_browser[2];
    if (::pipe(to_browser) != 0 || ::pipe(from_browser) != 0) throw std::runtime_error("pipe");
    // Above 10 first, so that placing them on 3 and 4 overwrites none of them.
    const int browser_in = ::fcntl(to_browser[0], F_DUPFD, 10);
    const int browser_out = ::fcntl(from_browser[1], F_DUPFD, 10);
    ::close(to_browser[0]);
    ::close(from_browser[1]);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, browser_in, 3);
    posix_spawn_file_actions_adddup2(&actions, browser_out, 4);
    posix_spawn_file_actions_addclose(&actions, to_browser[1]);
    posix_spawn_file_actions_addclose(&actions, from_browser[0]);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const std::string user_data = "--user-data-dir=" + profile.string();
    std::vector<std::string> args = {
        "/usr/bin/timeout", "900", kChromium, "--headless=new", "--no-sandbox", user_data,
        // No network but the page's server: nothing in the background.
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--disable-default-apps", "--disable-extensions", "--no-first-run",
        "--no-default-browser-check",
        // WebGL without a GPU: SwiftShader through ANGLE.
        "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--window-size=1200,1800", "--enable-logging=stderr", "--v=0", "--remote-debugging-pipe",
        "about:blank"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int spawned = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(browser_in);
    ::close(browser_out);
    out_ = to_browser[1];
    in_ = from_browser[0];
    if (spawned != 0) throw std::runtime_error("cannot start chromium");
  }
  ~DevTools() {
    if (in_ >= 0) {
      try {
        send("Browser.close", json::object(), "");
      } catch (...) {
      }
    }
    ::close(out_);
    ::close(in_);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }

  // A command's answer (its "result"); throws with its error.
  json call(const std::string& method, const json& params, const std::string& session = "") {
    const int id = send(method, params, session);
    for (;;) {
      json message = receive();
      if (message.value("id", -1) == id) {
        if (message.contains("error")) throw std::runtime_error(method + ": " + message.dump());
        return message["result"];
      }
      events_.push_back(std::move(message));
    }
  }

  void waitForEvent(const std::string& method, const std::string& session) {
    for (;;) {
      while (!events_.empty()) {
        json event = std::move(events_.front());
        events_.pop_front();
        if (event.value("method", "") == method && event.value("sessionId", "") == session) return;
      }
      events_.push_back(receive());
    }
  }

  // `expression` (a promise) evaluated in the page, awaited: its value.
  json evaluate(const std::string& session, const std::string& expression) {
    const json result = call(
        "Runtime.evaluate",
        {{"expression", expression}, {"awaitPromise", true}, {"returnByValue", true}}, session);
    if (result.contains("exceptionDetails"))
      throw std::runtime_error("in the page: " + result["exceptionDetails"].dump());
    return result["result"]["value"];
  }

 private:
  int send(const std::string& method, const json& params, const std::string& session) {
    json message = {{"id", ++next_id_}, {"method", method}, {"params", params}};
    if (!session.empty()) message["sessionId"] = session;
    const std::string text = message.dump() + '\0';
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = ::write(out_, text.data() + sent, text.size() - sent);
      if (n <= 0) throw std::runtime_error("chromium closed its pipe");
      sent += std::size_t(n);
    }
    return next_id_;
  }

  json receive() {
    for (;;) {
      const std::size_t end = buffer_.find('\0');
      if (end != std::string::npos) {
        json message = json::parse(buffer_.substr(0, end));
        buffer_.erase(0, end + 1);
        return message;
      }
      char chunk[65536];
      const ssize_t n = ::read(in_, chunk, sizeof chunk);
      if (n <= 0) throw std::runtime_error("chromium closed its pipe (see its log)");
      buffer_.append(chunk, std::size_t(n));
    }
  }

  pid_t pid_ = -1;
  int out_ = -1, in_ = -1;
  int next_id_ = 0;
  std::string buffer_;
  std::deque<json> events_;
};

// A promise, in the page, that resolves once `condition` holds for <body>'s attributes.
std::string whenBody(const std::string& condition) {
  return "new Promise((resolve) => { const b = document.body.dataset;"
         " const done = () => " +
         condition +
         ";"
         " if (done()) return resolve(true);"
         " new MutationObserver((_, o) => { if (done()) { o.disconnect(); resolve(true); } })"
         ".observe(document.body, { attributes: true }); })";
}

// The page's coverage plot as drawn: each series' last value, back in the plot's units, and
// its number of points; with <body>'s data attributes and the page's error count.
constexpr const char* kDrawn = R"js(JSON.stringify((() => {
  const out = { body: { ...document.body.dataset },
                errors: document.documentElement.dataset.errors, series: {} };
  const svg = document.querySelector('svg.plot[data-plot="coverage"]');
  if (!svg) return out;
  const d = svg.dataset;
  const value = (py) => Number(d.yMin) + (Number(d.top) + Number(d.height) - py) /
                        Number(d.height) * (Number(d.yMax) - Number(d.yMin));
  for (const line of svg.querySelectorAll('polyline[data-series]')) {
    const points = line.getAttribute('points').trim().split(' ').filter((p) => p.length);
    const last = points.length ? value(Number(points[points.length - 1].split(',')[1])) : null;
    out.series[line.dataset.series] = { points: points.length, last };
  }
  out.span = Number(d.yMax) - Number(d.yMin);
  return out;
})()))js";

TEST(LiveReport, ChromiumRedrawsTheServedPageWithEachUpdate) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is absent: install Debian's chromium (scripts/setup does)";
  std::signal(SIGPIPE, SIG_IGN);  // a browser gone shows as an error, not the end of the test
  test::TempFolder folder("live_report_chromium");
  const ExploreMissionConfig config = test::smallMission();
  ExploreLiveView live({folder.path() / "out", "127.0.0.1", 0, {}});
  DevTools chrome(folder.path() / "chromium-profile", folder.path() / "chromium.log");
  const json target = chrome.call("Target.createTarget", {{"url", "about:blank"}});
  const std::string session = chrome.call(
      "Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}})["sessionId"];
  chrome.call("Page.enable", json::object(), session);
  chrome.call("Page.navigate", {{"url", live.server().pageUrl()}}, session);
  chrome.waitForEvent("Page.loadEventFired", session);
  // The page connected back before the mission starts.
  ASSERT_EQ(chrome.evaluate(session, whenBody("b.live === 'open'")), true);
  EXPECT_EQ(live.server().liveClients(), 1u);

  // After each update, once the page has it: its plot holds the samples so far.
  std::size_t updates = 0, checked = 0;
  const ExploreMissionResult result =
      runExploreMission(world(), config, {}, [&](const ExploreMissionResult& so_far) {
        live.update(so_far);
        ++updates;
        ASSERT_TRUE(live.server().flush(kHangGuard));
        chrome.evaluate(session, whenBody("Number(b.liveUpdates) >= " + std::to_string(updates)));
        const json drawn = json::parse(chrome.evaluate(session, kDrawn).get<std::string>());
        const std::string where = "update " + std::to_string(updates);
        EXPECT_EQ(drawn["body"]["liveUpdates"], std::to_string(updates)) << where;
        EXPECT_EQ(drawn["body"]["live"], "open") << where;
        const double time_s = so_far.coverage.empty() ? 0.0 : so_far.coverage.back().time_s;
        EXPECT_DOUBLE_EQ(std::stod(drawn["body"]["liveTimeS"].get<std::string>()), time_s);
        ASSERT_TRUE(drawn["series"].contains("fleet-grid")) << where;
        EXPECT_EQ(drawn["series"]["fleet-grid"]["points"], so_far.coverage.size()) << where;
        if (!so_far.coverage.empty()) {
          const double tolerance = 1e-3 * drawn["span"].get<double>();
          EXPECT_NEAR(drawn["series"]["fleet-grid"]["last"].get<double>(),
                      so_far.coverage.back().grid, tolerance)
              << where;
          for (std::size_t i = 0; i < so_far.robots.size(); ++i)
            EXPECT_NEAR(drawn["series"]["robot-" + std::to_string(i)]["last"].get<double>(),
                        so_far.robots[i].samples.back().grid, tolerance)
                << where << ", robot " << i;
        }
        ++checked;
      });
  writeExploreOutputs(folder.path() / "out", result, config);
  live.finish(result);
  ASSERT_EQ(chrome.evaluate(session, whenBody("b.live === 'ended' && b.status === 'ready'")), true);
  const json drawn = json::parse(chrome.evaluate(session, kDrawn).get<std::string>());
  std::printf("  Chromium drew %zu updates, up to %.1f s simulated; the final map %s of %s px\n",
              checked, result.sim_time_s, drawn["body"].value("viewPixels", "?").c_str(),
              drawn["body"].value("viewPixelsTotal", "?").c_str());
  EXPECT_EQ(checked, result.coverage.size() + 1);
  EXPECT_EQ(drawn["errors"], "0");
  EXPECT_EQ(drawn["body"]["liveUpdates"], std::to_string(updates + 1));
  EXPECT_EQ(drawn["body"]["liveFirstTimeS"], "0");
  EXPECT_DOUBLE_EQ(std::stod(drawn["body"]["liveTimeS"].get<std::string>()), result.sim_time_s);
  const json metrics = json::parse(readText(folder.path() / "out" / "metrics.json"));
  EXPECT_NEAR(drawn["series"]["fleet-grid"]["last"].get<double>(),
              metrics["final_grid_coverage"].get<double>(), 1e-3 * drawn["span"].get<double>());
  EXPECT_EQ(drawn["series"]["fleet-grid"]["points"], result.coverage.size());
  // The final report's map is drawn: a good part of the view is not the background.
  ASSERT_TRUE(drawn["body"].contains("viewPixels"));
  EXPECT_GT(std::stod(drawn["body"]["viewPixels"].get<std::string>()),
            0.05 * std::stod(drawn["body"]["viewPixelsTotal"].get<std::string>()));
}

}  // namespace
}  // namespace hobos::mission
