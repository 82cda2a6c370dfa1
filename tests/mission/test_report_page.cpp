// report.html: a small exploration mission writes its report, headless Chromium (Debian's
// `chromium`, background networking off, no network needed) opens it, and the page it shows
// holds the mission's own numbers: it loads without errors, the 3-D view draws the map, the
// plots end at the coverage and traffic metrics.json gives, the table shows every metric.
// Also: the decimation keeps shapes within its tolerances, and bad pages are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "hobos/core/error.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/explore_mission.h"
#include "hobos/mission/explore_outputs.h"
#include "hobos/mission/report_decimation.h"
#include "hobos/mission/report_page.h"
#include "hobos/mission/scavenge_outputs.h"
#include "hobos/mission/scavenge_report.h"
#include "hobos/sim/mesh_shapes.h"
#include "support/report_browser.h"
#include "support/small_mission.h"
#include "support/temp_folder.h"
#include "support/two_rooms.h"

namespace hobos::mission {
namespace {

namespace fs = std::filesystem;

using test::smallMission;
using namespace test::report_browser;

TEST(ReportPage, ExploreReportOpensInChromiumWithTheMissionsNumbers) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is absent: install Debian's chromium (scripts/setup does)";
  test::TempFolder folder("report_page");
  const sim::World world =
      test::twoRooms({{"r1", Vec3d(1.2, 1.2, 0), M_PI}, {"r2", Vec3d(1.2, 3.8, 0), M_PI}});
  const ExploreMissionConfig config = smallMission();
  const ExploreMissionResult result = runExploreMission(world, config);
  writeExploreOutputs(folder.path(), result, config);
  const fs::path page = folder.path() / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const nlohmann::json metrics = nlohmann::json::parse(readText(folder.path() / "metrics.json"));
  std::printf("  mission: %s after %.1f s; report.html %.0f kB\n", result.end_reason.c_str(),
              result.sim_time_s, double(fs::file_size(page)) / 1000.0);

  const Browser browser = openInChromium(page, folder.path());
  ASSERT_EQ(browser.exit_code, 0) << browser.log;
  ASSERT_FALSE(browser.dom.empty()) << browser.log;

  // It loaded: the page's own error list is empty, and nothing reached the console.
  const auto root = attributesAt(browser.dom, browser.dom.find("<html"));
  EXPECT_EQ(root.count("data-errors") ? root.at("data-errors") : "?", "0")
      << browser.dom.substr(0, 4000);
  EXPECT_TRUE(consoleMessages(browser.log).empty()) << browser.log;
  // What the page built comes after the scripts (the embedded three.js text is not read).
  const std::string built = browser.dom.substr(browser.dom.rfind("</script>"));
  auto body = attributesAt(browser.dom, browser.dom.find("<body"));
  EXPECT_EQ(body["data-status"], "ready");

  // The 3-D view drew the map: a good part of the canvas is not the background.
  ASSERT_TRUE(body.count("data-view-pixels")) << "the view did not draw";
  const double drawn = std::stod(body["data-view-pixels"]);
  const double total = std::stod(body["data-view-pixels-total"]);
  std::printf("  3-D view: %.0f of %.0f pixels drawn\n", drawn, total);
  EXPECT_GT(drawn, 0.05 * total);
  EXPECT_LT(drawn, total);
  EXPECT_NE(built.find("map: "), std::string::npos);  // the mesh layer's note
  // The fleet's frontier as a layer (off at first), every cell of it, each inside the box.
  ASSERT_FALSE(result.frontier_world.empty());
  for (const Vec3d& c : result.frontier_world) EXPECT_TRUE(world.explore_box.contains(c));
  char frontier_note[96];
  std::snprintf(frontier_note, sizeof(frontier_note), "frontier (the fleet's grid): %zu cells of ",
                result.frontier_world.size());
  EXPECT_NE(unescapeHtml(built).find(frontier_note), std::string::npos) << frontier_note;
  // Every layer draws on its own, the frontier among them.
  const nlohmann::json alone = nlohmann::json::parse(unescapeHtml(body["data-layer-pixels"]));
  std::printf("  each layer alone: %s\n", alone.dump().c_str());
  ASSERT_TRUE(alone.contains("frontier (the fleet's grid)")) << alone.dump();
  for (const auto& [layer, pixels] : alone.items())
    EXPECT_GT(pixels.get<double>(), 0.0) << layer << " draws nothing";
  EXPECT_GT(alone.size(), 4u);  // the map, trajectories, planned views, the frontier

  // Coverage: the fleet's and each robot's curves end at metrics.json's values.
  const DrawnPlot coverage = drawnPlot(built, "coverage");
  const double tolerance = 1e-3 * coverage.y_span;
  ASSERT_TRUE(coverage.series.count("fleet-grid"));
  ASSERT_EQ(coverage.series.at("fleet-grid").size(), result.coverage.size());
  EXPECT_NEAR(coverage.series.at("fleet-grid").back().second,
              metrics["final_grid_coverage"].get<double>(), tolerance);
  EXPECT_NEAR(coverage.series.at("fleet-truth").back().second,
              metrics["final_truth_coverage"].get<double>(), tolerance);
  EXPECT_NEAR(coverage.series.at("fleet-grid").back().first, result.coverage.back().time_s, 0.1);
  for (std::size_t k = 0; k < result.coverage.size(); ++k)
    EXPECT_NEAR(coverage.series.at("fleet-grid")[k].second, result.coverage[k].grid, tolerance);
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const std::string key = "robot-" + std::to_string(i);
    ASSERT_TRUE(coverage.series.count(key)) << key;
    EXPECT_NEAR(coverage.series.at(key).back().second,
                metrics["robots"][i]["grid_coverage"].get<double>(), tolerance);
    // A robot's grid holds what it saw and what it received: at most the fleet's.
    EXPECT_LE(coverage.series.at(key).back().second,
              coverage.series.at("fleet-grid").back().second + tolerance);
  }

  // Traffic: each robot's bytes sent and received end at its HOBOSnet totals.
  const DrawnPlot traffic = drawnPlot(built, "traffic");
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const nlohmann::json& network = metrics["robots"][i]["network"];
    ASSERT_TRUE(network.is_object());
    const std::string key = "robot-" + std::to_string(i);
    ASSERT_TRUE(traffic.series.count(key + "-sent")) << key;
    EXPECT_GT(network["bytes_sent"].get<double>(), 0.0);
    EXPECT_NEAR(traffic.series.at(key + "-sent").back().second,
                network["bytes_sent"].get<double>() / 1e6, 1e-3 * traffic.y_span);
    EXPECT_NEAR(traffic.series.at(key + "-received").back().second,
                network["bytes_received"].get<double>() / 1e6, 1e-3 * traffic.y_span);
  }
  const DrawnPlot bandwidth = drawnPlot(built, "bandwidth");
  EXPECT_EQ(bandwidth.series.size(), 2 * result.robots.size());

  // The table shows every metric: numbers to 6 significant digits, text as it is.
  std::vector<std::pair<std::string, nlohmann::json>> leaves;
  flatten(metrics, "", leaves);
  ASSERT_GT(leaves.size(), 50u);
  for (const auto& [key, value] : leaves) {
    const std::optional<std::string> cell = tableCell(built, key);
    ASSERT_TRUE(cell) << key << " is not in the table";
    if (value.is_number()) {
      const double expected = value.get<double>();
      EXPECT_NEAR(std::stod(*cell), expected, 1e-5 * std::max(1.0, std::abs(expected))) << key;
    } else if (value.is_string()) {
      EXPECT_EQ(*cell, value.get<std::string>()) << key;
    } else if (value.is_boolean()) {
      EXPECT_EQ(*cell, value.get<bool>() ? "yes" : "no") << key;
    }
  }
}

// A scavenger hunt's result made by hand: a plan of 12 x 6 squares of 0.25 m with a wall
// across, the west half robot r1's region and the east half r2's; each robot drives east
// along a line, its odometry drifting 2 cm per second north, its localization 1 cm off.
ScavengeMissionResult handMadeHunt() {
  ScavengeMissionResult r;
  r.world = "hand made";
  const std::vector<std::string> rows = {"............", "............", "......#.....",
                                         "......#.....", "............", "............"};
  r.floor_plan = deploy::FloorPlan::fromRows(rows);
  r.plan_origin_x_m = 1.0;
  r.plan_origin_y_m = 2.0;
  r.regions.regions = 2;
  for (int s = 0; s < r.floor_plan.size(); ++s)
    r.regions.label.push_back(!r.floor_plan.isFree(s) ? -1 : r.floor_plan.xOf(s) < 6 ? 0 : 1);
  r.deployment = deploy::measurePartition(r.floor_plan, r.regions);
  for (int i = 0; i < 2; ++i) {
    ScavengerRun run;
    run.name = "r" + std::to_string(i + 1);
    run.region = i;
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.1 * k;
      const Vec3d p(1.2 + 1.5 * i + 0.05 * t, 2.5 + 0.5 * i, 0.0);
      Transform T = Transform::Identity();
      T.translation() = p;
      run.true_trajectory.push_back({t, T});
      T.translation() = p + Vec3d(0, 0.02 * t, 0);
      run.odometry_trajectory.push_back({t, T});
      T.translation() = p + Vec3d(0.01, 0, 0);
      run.estimated_trajectory.push_back({t, T});
    }
    r.robots.push_back(std::move(run));
  }
  ObjectReport found;
  found.name = "red_box";
  found.found = true;
  found.robot = 1;
  found.time_s = 12.0;
  found.estimated_world = Vec3d(3.6, 3.1, 0.15);
  found.true_world = Vec3d(3.5, 3.0, 0.15);
  found.error_m = (found.estimated_world - found.true_world).head<2>().norm();
  ObjectReport missed;
  missed.name = "blue_box";
  missed.true_world = Vec3d(1.5, 3.2, 0.15);
  r.objects = {found, missed};
  r.sim_time_s = 20.0;
  r.end_reason = "time limit reached";
  return r;
}

TEST(ReportPage, ScavengeReportShowsRegionsObjectsAndPositionErrors) {
  const ScavengeMissionResult result = handMadeHunt();
  ScavengeMissionConfig config;
  config.robots = 2;
  const ReportPage page = scavengeReportPage(result, config, {{"sim_time_s", 20.0}});
  // Every triangle lies on one square of the plan: raised grey when blocked, else flat in the
  // colour of the robot whose region holds it.
  ASSERT_FALSE(page.mesh.empty());
  for (const auto& t : page.mesh.triangles) {
    const Vec3f c =
        (page.mesh.vertices[t[0]] + page.mesh.vertices[t[1]] + page.mesh.vertices[t[2]]) / 3;
    const int x = int(std::floor((c.x() - 1.0) / 0.25));
    const int y = int(std::floor((c.y() - 2.0) / 0.25));
    const Rgb8 color = page.mesh.colors[t[0]];
    if (c.z() > 0.0f || !result.floor_plan.isFree(x, y)) {  // a wall's box (its sides too)
      EXPECT_EQ(color.r, 150);
      continue;
    }
    const Rgb8 robot = manifold::robotColor(RobotId(x < 6 ? 0 : 1));
    EXPECT_TRUE(color.r == robot.r && color.g == robot.g && color.b == robot.b) << x << ", " << y;
  }
  // Three trajectories each; the found object where it was reported.
  EXPECT_EQ(page.trajectories.size(), 6u);
  ASSERT_EQ(page.objects.size(), 1u);
  EXPECT_EQ(page.objects[0].robot, 1u);
  EXPECT_EQ(page.objects[0].position_world, result.objects[0].estimated_world);
  // The count steps from 0 to 1 at 12 s; the errors are the offsets made above, each second.
  ASSERT_EQ(page.plots.size(), 2u);
  const ReportSeries& count = page.plots[0].series.at(0);
  EXPECT_EQ(count.values.front(), 0.0);
  EXPECT_EQ(count.values.back(), 1.0);
  EXPECT_EQ(count.time_s.back(), 20.0);
  const ReportSeries& odometry = page.plots[1].series.at(1);
  EXPECT_EQ(odometry.key, "robot-0-odometry");
  ASSERT_EQ(odometry.time_s.size(), 21u);
  for (std::size_t k = 0; k < odometry.time_s.size(); ++k)
    EXPECT_NEAR(odometry.values[k], 0.02 * odometry.time_s[k], 1e-9);
  for (const double e : page.plots[1].series.at(0).values) EXPECT_NEAR(e, 0.01, 1e-9);

  // The mission's outputs hold the page, and Chromium shows it.
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is absent: install Debian's chromium (scripts/setup does)";
  test::TempFolder folder("scavenge_report");
  writeScavengeOutputs(folder.path(), result, config);
  const Browser browser = openInChromium(folder.path() / "report.html", folder.path());
  ASSERT_EQ(browser.exit_code, 0) << browser.log;
  EXPECT_EQ(attributesAt(browser.dom, browser.dom.find("<html"))["data-errors"], "0");
  EXPECT_TRUE(consoleMessages(browser.log).empty()) << browser.log;
  auto body = attributesAt(browser.dom, browser.dom.find("<body"));
  ASSERT_TRUE(body.count("data-view-pixels")) << "the view did not draw";
  EXPECT_GT(std::stod(body["data-view-pixels"]), 0.05 * std::stod(body["data-view-pixels-total"]));
  const std::string built = browser.dom.substr(browser.dom.rfind("</script>"));
  const DrawnPlot drawn = drawnPlot(built, "objects-found");
  ASSERT_TRUE(drawn.series.count("fleet"));
  EXPECT_NEAR(drawn.series.at("fleet").back().second, 1.0, 1e-3 * drawn.y_span);
  const DrawnPlot errors = drawnPlot(built, "position-error");
  ASSERT_TRUE(errors.series.count("robot-1-odometry"));
  EXPECT_NEAR(errors.series.at("robot-1-odometry").back().second, 0.4, 1e-3 * errors.y_span);
  EXPECT_EQ(tableCell(built, "objects_found"), "1");
}

// The checks above can fail: a page with nothing to draw counts no pixels drawn, and a page
// whose data the script does not read lists the error it met.
TEST(ReportPage, ChromiumSeesAnEmptyViewAndThePagesErrors) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is absent: install Debian's chromium (scripts/setup does)";
  test::TempFolder folder("report_page_checks");
  ReportPage page;
  page.title = "nothing to draw";
  page.robots.push_back({"r1", Rgb8{230, 97, 1}});
  page.metrics = {{"sim_time_s", 12.5}};
  writeReportPage(folder.path() / "empty.html", page);
  const Browser empty = openInChromium(folder.path() / "empty.html", folder.path());
  ASSERT_EQ(empty.exit_code, 0) << empty.log;
  auto body = attributesAt(empty.dom, empty.dom.find("<body"));
  EXPECT_EQ(body["data-status"], "ready");
  EXPECT_EQ(body["data-view-pixels"], "0");
  EXPECT_EQ(attributesAt(empty.dom, empty.dom.find("<html"))["data-errors"], "0");
  EXPECT_TRUE(consoleMessages(empty.log).empty()) << empty.log;
  EXPECT_EQ(tableCell(empty.dom.substr(empty.dom.rfind("</script>")), "sim_time_s"), "12.5");

  std::string html = reportPageHtml(page);
  const std::string ours = ",\"version\":" + std::to_string(kReportFormatVersion) + "}";
  const std::size_t version = html.find(ours);  // the last key
  ASSERT_NE(version, std::string::npos);
  html.replace(version, ours.size(), ",\"version\":99}");
  {
    std::ofstream out(folder.path() / "other_version.html");
    out << html;
  }
  const Browser other = openInChromium(folder.path() / "other_version.html", folder.path());
  ASSERT_EQ(other.exit_code, 0) << other.log;
  EXPECT_EQ(attributesAt(other.dom, other.dom.find("<html"))["data-errors"], "1");
  EXPECT_NE(other.dom.find("this report's data is version 99"), std::string::npos);
  EXPECT_FALSE(consoleMessages(other.log).empty());  // and the console had it
}

// Douglas-Peucker keeps every dropped point within the tolerance, and drops the straight
// runs.
TEST(ReportPage, TrajectoriesAreSimplifiedWithinTheTolerance) {
  std::vector<Vec3d> path;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 0.01;  // a straight 2 m, then a half circle of 1 m radius
    path.push_back(t <= 2.0 ? Vec3d(t, 0, 0)
                            : Vec3d(2.0 + std::sin(t - 2.0), 1.0 - std::cos(t - 2.0), 0));
  }
  const double tolerance_m = 0.02;
  const std::vector<Vec3d> kept = simplifyPolyline(path, tolerance_m);
  EXPECT_LT(kept.size(), path.size() / 10);
  EXPECT_EQ(kept.front(), path.front());
  EXPECT_EQ(kept.back(), path.back());
  for (const Vec3d& p : path) {
    double nearest = 1e9;
    for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
      const Vec3d ab = kept[k + 1] - kept[k];
      const double t = std::clamp((p - kept[k]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (p - (kept[k] + t * ab)).norm());
    }
    EXPECT_LE(nearest, tolerance_m + 1e-12);
  }
}

// Vertex clustering of a finely meshed wall: far fewer triangles, every vertex within a cell
// of the wall, the two robots' colours kept apart.
TEST(ReportPage, MeshesAreClusteredPerColour) {
  TriangleMesh wall;
  const int n = 100;  // 1 m x 1 m at 1 cm, the left half robot 0's colour, the right robot 1's
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      wall.vertices.emplace_back(float(i) / n, 0.0f, float(j) / n);
      wall.colors.push_back(i <= n / 2 ? Rgb8{230, 97, 1} : Rgb8{27, 120, 200});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto v = [&](int a, int b) { return std::uint32_t(a * (n + 1) + b); };
      wall.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      wall.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  const TriangleMesh small = clusterVertices(wall, 0.1);
  EXPECT_LT(small.triangles.size(), wall.triangles.size() / 50);
  EXPECT_GT(small.triangles.size(), 100u);
  ASSERT_EQ(small.colors.size(), small.vertices.size());
  for (std::size_t k = 0; k < small.vertices.size(); ++k) {
    const Vec3f& v = small.vertices[k];
    EXPECT_NEAR(v.y(), 0.0f, 1e-6f);
    // Each vertex is the mean of one colour's vertices: on that colour's side.
    if (small.colors[k].r == 230)
      EXPECT_LE(v.x(), 0.5f + 1e-5f);
    else
      EXPECT_GT(v.x(), 0.5f);
  }
  for (const auto& t : small.triangles)
    for (std::uint32_t i : t) EXPECT_LT(i, small.vertices.size());
}

TEST(ReportPage, BadPagesAreRefusedWithWhatIsWrong) {
  ReportPage page;
  page.title = "bad";
  page.metrics = nlohmann::json::object();
  page.robots.push_back({"r1", Rgb8{}});
  page.mesh.vertices = {Vec3f::Zero(), Vec3f::UnitX(), Vec3f::UnitY()};
  page.mesh.triangles = {{0, 1, 3}};
  const auto messageOf = [](const ReportPage& p) {
    try {
      (void)reportPageHtml(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(messageOf(page).find("triangle 0 uses vertex 3 of 3"), std::string::npos)
      << messageOf(page);
  page.mesh.triangles = {{0, 1, 2}};
  EXPECT_NE(reportPageHtml(page).find("<!doctype html>"), std::string::npos);

  ReportPage bad_series = page;
  bad_series.plots.push_back({"coverage", "Coverage", "share", {}});
  bad_series.plots[0].series.push_back({"fleet", "fleet", std::nullopt, false, {0.0, 1.0}, {0.5}});
  EXPECT_NE(messageOf(bad_series).find("\"Coverage\", series \"fleet\" has 2 times and 1 values"),
            std::string::npos)
      << messageOf(bad_series);

  ReportPage bad_robot = page;
  bad_robot.trajectories.push_back({3, TrajectoryKind::kTrue, {Vec3d::Zero()}});
  EXPECT_NE(messageOf(bad_robot).find("trajectory 0 is of robot 3, there are 1"), std::string::npos)
      << messageOf(bad_robot);

  ReportPage not_finite = page;
  not_finite.trajectories.push_back({0, TrajectoryKind::kTrue, {Vec3d(0, std::nan(""), 0)}});
  EXPECT_NE(messageOf(not_finite).find("not finite"), std::string::npos);

  ReportPage no_metrics = page;
  no_metrics.metrics = nlohmann::json::array();
  EXPECT_NE(messageOf(no_metrics).find("metrics are not a JSON object"), std::string::npos);

  // A folder that cannot be written: the error names the file.
  try {
    writeReportPage("/proc/hobos-no-such-folder/report.html", page);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("report.html"), std::string::npos) << e.what();
  }
}

// A title with markup stays text, and JSON cannot end its script element.
TEST(ReportPage, TextFromTheMissionCannotBreakThePage) {
  ReportPage page;
  page.title = "</script><b>world & co</b>";
  page.metrics = {{"ended_because", "</script><!-- x"}};
  const std::string html = reportPageHtml(page);
  EXPECT_NE(html.find("<title>&lt;/script&gt;&lt;b&gt;world &amp; co&lt;/b&gt;</title>"),
            std::string::npos);
  const std::size_t data = html.find("id=\"report-data\">");
  const std::size_t data_end = html.find("</script>", data);
  const std::string json = html.substr(data + 17, data_end - data - 17);
  EXPECT_EQ(json.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(json)["metrics"]["ended_because"], "</script><!-- x");
}

}  // namespace
}  // namespace hobos::mission
