// report.html of `hobos sim` and `hobos map`, opened in headless Chromium
// (support/report_browser.h): the page loads without errors, its 3-D view draws the map, and
// its plots hold the mission's numbers: each robot's position error ends at the final error
// metrics.json gives, the alignment corrections at the distance between its last corrected
// and estimated poses; the map job's plots have a point per frame and step at each patch.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hobos/io/rgbd_dataset.h"
#include "hobos/io/seven_scenes_writer.h"
#include "hobos/mission/map_job.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/mission/sim_outputs.h"
#include "hobos/sim/demo_world.h"
#include "support/demo_dataset.h"
#include "support/report_browser.h"
#include "support/small_room.h"
#include "support/temp_folder.h"

namespace hobos::mission {
namespace {

namespace fs = std::filesystem;
using namespace test::report_browser;

// The page as Chromium built it (after the scripts), checked to have loaded and drawn.
std::string openAndCheck(const fs::path& page, const fs::path& work) {
  const Browser browser = openInChromium(page, work);
  EXPECT_EQ(browser.exit_code, 0) << browser.log;
  const auto root = attributesAt(browser.dom, browser.dom.find("<html"));
  EXPECT_EQ(root.count("data-errors") ? root.at("data-errors") : "?", "0");
  EXPECT_TRUE(consoleMessages(browser.log).empty()) << browser.log;
  auto body = attributesAt(browser.dom, browser.dom.find("<body"));
  EXPECT_EQ(body["data-status"], "ready");
  EXPECT_TRUE(body.count("data-view-pixels")) << "the view did not draw";
  if (body.count("data-view-pixels")) {
    EXPECT_GT(std::stod(body["data-view-pixels"]), 0.02 * std::stod(body["data-view-pixels-total"]));
  }
  return browser.dom.substr(browser.dom.rfind("</script>"));
}

TEST(SimAndMapReports, SimReportPlotsEachRobotsErrorAndTheAlignmentCorrections) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is absent: install Debian's chromium (scripts/setup does)";
  const test::TempFolder folder("sim_report");
  SimMissionConfig config;
  config.camera.width_px = 160;
  config.camera.height_px = 128;
  config.map.integrator.truncation_m = 0.2f;
  config.robots = 2;
  config.laps = 2;
  config.odometry.drift_percent = 0.0;
  config.odometry.yaw_walk_deg_per_sqrt_m = 0.5;
  config.seed = 2;
  config.align_patches = true;
  config.align_mode = align::AlignMode::kSynchronous;
  const SimMissionResult result = runSimMission(test::smallRoom(), config);
  writeSimOutputs(folder.path(), result, config);
  const nlohmann::json metrics =
      nlohmann::json::parse(readText(folder.path() / "metrics.json"));
  const std::string built = openAndCheck(folder.path() / "report.html", folder.path());

  const DrawnPlot error = drawnPlot(built, "position-error");
  const DrawnPlot corrections = drawnPlot(built, "alignment-corrections");
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const RobotRun& run = result.robots[i];
    const std::string key = "robot-" + std::to_string(i);
    ASSERT_TRUE(error.series.count(key + "-estimated")) << key;
    ASSERT_TRUE(error.series.count(key + "-corrected")) << key;
    const double tolerance = 1e-3 * error.y_span;
    EXPECT_NEAR(error.series.at(key + "-estimated").back().second,
                metrics["robots"][i]["trajectory"]["final_error_m"].get<double>(), tolerance);
    EXPECT_NEAR(
        error.series.at(key + "-corrected").back().second,
        metrics["robots"][i]["alignment"]["corrected_trajectory"]["final_error_m"].get<double>(),
        tolerance);
    EXPECT_NEAR(error.series.at(key + "-estimated").back().first, run.estimated_trajectory.back().time_s,
                0.1);
    // The corrections: how far alignment moved the last pose, and somewhere it moved one.
    ASSERT_TRUE(corrections.series.count(key)) << key;
    const double moved = (run.corrected_trajectory.back().T_world_robot.translation() -
                          run.estimated_trajectory.back().T_world_robot.translation())
                             .norm();
    EXPECT_NEAR(corrections.series.at(key).back().second, moved, 1e-3 * corrections.y_span);
    double most = 0.0;
    for (const auto& [t, v] : corrections.series.at(key)) most = std::max(most, v);
    EXPECT_GT(most, 0.01) << key;
    EXPECT_LE(corrections.series.at(key).size(), 1000u);  // thinned for the page
  }
  EXPECT_NE(built.find("corrected (alignment)"), std::string::npos);
  ASSERT_TRUE(tableCell(built, "sim_time_s"));
  EXPECT_NEAR(std::stod(*tableCell(built, "sim_time_s")), metrics["sim_time_s"].get<double>(), 1e-3);
}

TEST(SimAndMapReports, MapReportShowsTheCameraPathAndAPointPerFrame) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is absent: install Debian's chromium (scripts/setup does)";
  const test::TempFolder folder("map_report");
  const fs::path dataset = folder.path() / "dataset";
  const auto poses = test::writeDemoDataset(dataset, 24);
  MapJobConfig config;
  config.map.integrator.truncation_m = 0.2f;
  config.frame_step = 2;
  const auto sequence = io::openRgbdDataset(dataset);
  manifold::ManifoldMap map(0, config.map);
  MapJobResult result = integrateSequence(*sequence, config, map);
  writeMapOutputs(folder.path() / "out", map, config, result);
  const std::string built = openAndCheck(folder.path() / "out" / "report.html", folder.path());

  const DrawnPlot integrate = drawnPlot(built, "integrate");
  ASSERT_EQ(integrate.series.at("integrate").size(), result.frames);
  EXPECT_NEAR(integrate.series.at("integrate").back().first, double(poses.size() - 2), 1e-6);
  for (std::size_t k = 0; k < result.frames; ++k)
    EXPECT_NEAR(integrate.series.at("integrate")[k].second, result.samples[k].integrate_ms,
                1e-3 * integrate.y_span);
  // The patch plot steps from the first patch to the last.
  const DrawnPlot patch = drawnPlot(built, "patch");
  EXPECT_NEAR(patch.series.at("patch").front().second, 0.0, 1e-6);
  EXPECT_NEAR(patch.series.at("patch").back().second, double(result.patches - 1), 1e-3);
  EXPECT_NE(built.find("frame"), std::string::npos);  // the x axis
  EXPECT_NE(built.find("recorded poses"), std::string::npos);
  EXPECT_EQ(tableCell(built, "frames"), std::to_string(result.frames));
}

}  // namespace
}  // namespace hobos::mission
