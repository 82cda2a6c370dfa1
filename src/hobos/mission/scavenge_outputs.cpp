#include "hobos/mission/scavenge_outputs.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hobos/io/atomic_file.h"
#include "hobos/io/csv.h"
#include "hobos/io/image_file.h"
#include "hobos/io/map_server_file.h"
#include "hobos/io/metrics_csv.h"
#include "hobos/io/trajectory_file.h"
#include "hobos/mission/scavenge_floor_plan.h"
#include "hobos/mission/scavenge_report.h"

namespace hobos::mission {

namespace {

// The deployment as an image: a colour per region, blocked squares black, stops darker; the
// top row is the plan's highest y (as map_server images).
sim::ColorImage regionsImage(const ScavengeMissionResult& result, double square_m) {
  static const std::array<std::array<std::uint8_t, 3>, 8> kColours = {{{230, 97, 1},
                                                                       {94, 60, 153},
                                                                       {27, 158, 119},
                                                                       {217, 95, 2},
                                                                       {117, 112, 179},
                                                                       {231, 41, 138},
                                                                       {102, 166, 30},
                                                                       {230, 171, 2}}};
  const deploy::FloorPlan& plan = result.floor_plan;
  sim::ColorImage image(plan.width(), plan.height());
  for (int s = 0; s < plan.size(); ++s) {
    const int label = result.regions.label[std::size_t(s)];
    std::uint8_t* p = image.at(plan.xOf(s), plan.height() - 1 - plan.yOf(s));
    if (label < 0) {
      const std::uint8_t grey = plan.isFree(s) ? 200 : 0;
      p[0] = p[1] = p[2] = grey;
    } else {
      for (int c = 0; c < 3; ++c)
        p[c] = kColours[std::size_t(label) % kColours.size()][std::size_t(c)];
    }
  }
  for (const ScavengerRun& run : result.robots)
    for (const Eigen::Vector2d& stop : run.tour_world) {
      const int x = int(std::floor((stop.x() - result.plan_origin_x_m) / square_m));
      const int y = int(std::floor((stop.y() - result.plan_origin_y_m) / square_m));
      if (!plan.inBounds(x, y)) continue;
      std::uint8_t* p = image.at(x, plan.height() - 1 - y);
      for (int c = 0; c < 3; ++c) p[c] = std::uint8_t(p[c] / 3);
    }
  return image;
}

nlohmann::json vec(const Vec3d& v) { return {v.x(), v.y(), v.z()}; }

// part / whole, null for nothing to share.
nlohmann::json share(std::size_t part, std::size_t whole) {
  return whole == 0 ? nlohmann::json(nullptr) : nlohmann::json(double(part) / double(whole));
}

// The open-loop HMMs beside the robot's own: their neighbours and their share of right images.
nlohmann::json comparedHmms(const ScavengerRun& run, const ScavengeMissionConfig& config) {
  nlohmann::json compared = nlohmann::json::array();
  for (std::size_t k = 0; k < run.hmm_right_by_neighbours.size(); ++k) {
    const ScavengeMissionConfig::HmmNeighbours& n = config.compare_hmm_neighbours[k];
    compared.push_back(
        {{"link_views_within_m", n.within_m},
         {"link_views_angle_deg", n.within_rad * 180.0 / M_PI},
         {"right_location", share(run.hmm_right_by_neighbours[k], run.localization_log.size())}});
  }
  return compared;
}

// The skipped stops by why, keyed "no_progress", "took_too_long", "no_plan".
nlohmann::json skippedBecause(const std::vector<agent::StopRecord>& stops) {
  nlohmann::json why = nlohmann::json::object();
  for (const auto outcome : {agent::StopOutcome::kNoProgress, agent::StopOutcome::kTookTooLong,
                             agent::StopOutcome::kNoPlan}) {
    std::string key = agent::toString(outcome);
    std::replace(key.begin(), key.end(), ' ', '_');
    why[key] = agent::countStops(stops, outcome);
  }
  return why;
}

// One row per stop of the tour: how it ended and when (empty for those not done).
void writeStops(const std::filesystem::path& file, const ScavengerRun& run) {
  std::ostringstream csv;
  csv << "stop,x,y,outcome,begun_s,ended_s,longest_path_m\n";
  for (std::size_t i = 0; i < run.tour_world.size(); ++i) {
    csv << i + 1 << "," << run.tour_world[i].x() << "," << run.tour_world[i].y() << ",";
    if (i < run.stops_done.size()) {
      const agent::StopRecord& r = run.stops_done[i];
      csv << io::csvField(agent::toString(r.outcome)) << "," << r.begun_s << "," << r.ended_s << ","
          << r.longest_path_m << "\n";
    } else {
      csv << "not done,,,\n";
    }
  }
  const std::string text = csv.str();
  io::writeFileAtomically(file, [&](std::ostream& out) { out << text; });
}

// One row per hunt image: what the HMM and the naive match said, the fix, and the truth.
void writeLocalizationLog(const std::filesystem::path& file,
                          const std::vector<LocalizationRecord>& log) {
  std::ostringstream csv;
  csv << "time_s,right_location,hmm_location,hmm_probability,naive_location,hmm_same_place,"
         "naive_same_place,fixed,rays,outliers,fix_x,fix_y,fix_yaw_deg,true_x,true_y,"
         "true_yaw_deg,why_not\n";
  const auto deg = [](double rad) { return rad * 180.0 / M_PI; };
  for (const LocalizationRecord& r : log) {
    csv << r.time_s << "," << r.right_location << "," << r.hmm_location << "," << r.hmm_probability
        << "," << r.naive_location << "," << r.hmm_same_place << "," << r.naive_same_place << ","
        << r.fixed << "," << r.rays << "," << r.outliers << ",";
    if (r.fixed)
      csv << r.fix.x_m << "," << r.fix.y_m << "," << deg(r.fix.yaw_rad);
    else
      csv << ",,";
    csv << "," << r.truth.x_m << "," << r.truth.y_m << "," << deg(r.truth.yaw_rad) << ","
        << io::csvField(r.why_not) << "\n";
  }
  const std::string text = csv.str();
  io::writeFileAtomically(file, [&](std::ostream& out) { out << text; });
}

}  // namespace

void writeScavengeOutputs(const std::filesystem::path& dir, const ScavengeMissionResult& result,
                          const ScavengeMissionConfig& config) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  nlohmann::json objects = nlohmann::json::array();
  std::ostringstream csv;
  csv << "object,found,time_s,robot,estimated_x,estimated_y,true_x,true_y,error_m\n";
  for (const ObjectReport& o : result.objects) {
    const std::string robot = o.robot >= 0 ? result.robots[std::size_t(o.robot)].name : "";
    objects.push_back(
        {{"name", o.name},
         {"found", o.found},
         {"time_s", o.found ? nlohmann::json(o.time_s) : nlohmann::json(nullptr)},
         {"robot", o.found ? nlohmann::json(robot) : nlohmann::json(nullptr)},
         {"estimated_world", o.found ? vec(o.estimated_world) : nlohmann::json(nullptr)},
         {"true_world", vec(o.true_world)},
         {"error_m", o.found ? nlohmann::json(o.error_m) : nlohmann::json(nullptr)}});
    csv << io::csvField(o.name) << "," << o.found << "," << (o.found ? o.time_s : 0.0) << ","
        << io::csvField(robot) << "," << o.estimated_world.x() << "," << o.estimated_world.y()
        << "," << o.true_world.x() << "," << o.true_world.y() << "," << (o.found ? o.error_m : 0.0)
        << "\n";
  }
  const std::string csv_text = csv.str();
  io::writeFileAtomically(dir / "objects.csv", [&](std::ostream& out) { out << csv_text; });
  nlohmann::json robots = nlohmann::json::array();
  const bool by_vision = config.localization == ScavengeLocalization::kVision;
  for (const ScavengerRun& run : result.robots) {
    const auto mean = [&](double total_s) {
      return run.images ? total_s / double(run.images) : 0.0;
    };
    const LocalizationCounts seen = countLocalization(run.localization_log);
    const std::size_t reached = agent::countStops(run.stops_done, agent::StopOutcome::kReached);
    const fs::path robot_dir = dir / run.name;
    fs::create_directories(robot_dir);
    io::writeTumTrajectory(robot_dir / "trajectory_true.tum", timedPoses(run.true_trajectory));
    io::writeTumTrajectory(robot_dir / "trajectory_estimated.tum",
                           timedPoses(run.estimated_trajectory));
    io::writeTumTrajectory(robot_dir / "trajectory_odometry.tum",
                           timedPoses(run.odometry_trajectory));
    writeStops(robot_dir / "stops.csv", run);
    if (by_vision) writeLocalizationLog(robot_dir / "localization.csv", run.localization_log);
    robots.push_back(
        {{"name", run.name},
         {"start", {run.start.x_m, run.start.y_m, run.start.yaw_rad}},
         {"region", run.region},
         {"region_m2", run.region_squares * config.plan_square_m * config.plan_square_m},
         {"stops", run.tour_world.size()},
         {"stops_reached", reached},
         {"stops_skipped", run.stops_done.size() - reached},
         {"stops_skipped_because", skippedBecause(run.stops_done)},
         {"distance_m", run.distance_m},
         {"replans", run.replans},
         {"cells_sensed", run.cells_sensed},
         {"bumps", run.bumps},
         {"stopped_because", run.done_reason},
         {"objects_recognized", run.sightings.size()},
         {"objects_known_at_end", run.objects_known},
         {"images", run.images},
         {"image_time_mean_s",
          {{"total", mean(run.image_times.total_s)},
           {"sift", mean(run.image_times.sift_s)},
           {"localization", mean(run.image_times.localization_s)},
           {"recognition", mean(run.image_times.recognition_s)}}},
         {"localization", by_vision ? "vision" : "odometry"},
         {"localization_rmse_m", run.localization.rmse_m},
         {"localization_final_m", run.localization.final_error_m},
         {"odometry_rmse_m", run.odometry_localization.rmse_m},
         {"odometry_final_m", run.odometry_localization.final_error_m},
         {"vision",
          by_vision
              ? nlohmann::json{{"first_run_s", run.first_run_s},
                               {"first_run_distance_m", run.first_run_distance_m},
                               {"first_run_bumps", run.first_run_bumps},
                               {"map_views", run.map_views},
                               {"map_locations", run.map_locations},
                               {"images_localized", seen.images},
                               {"hmm_right_location", share(seen.hmm_right, seen.images)},
                               {"naive_right_location", share(seen.naive_right, seen.images)},
                               {"hmm_same_place", share(seen.hmm_same_place, seen.images)},
                               {"naive_same_place", share(seen.naive_same_place, seen.images)},
                               {"fixes", seen.fixes},
                               {"fixes_refused", run.fixes_refused},
                               {"hmm_right_by_neighbours", comparedHmms(run, config)}}
              : nlohmann::json(nullptr)},
         {"hobosnet",
          {{"frames_sent", run.network.frames_sent},
           {"bytes_sent", run.network.bytes_sent},
           {"state_updates_originated", run.network.messages_originated},
           {"state_updates_delivered", run.network.messages_delivered}}}});
  }
  std::size_t found = 0;
  for (const ObjectReport& o : result.objects) found += o.found;
  const deploy::PartitionMetrics& m = result.deployment;
  std::vector<double> regions_m2;
  for (const int squares : m.areas)
    regions_m2.push_back(squares * config.plan_square_m * config.plan_square_m);
  nlohmann::json metrics = {
      {"world", result.world},
      {"robots", robots},
      {"objects", objects},
      {"objects_found", found},
      {"objects_total", result.objects.size()},
      {"time_all_found_s",
       result.all_found_s >= 0.0 ? nlohmann::json(result.all_found_s) : nlohmann::json(nullptr)},
      {"ended_because", result.end_reason},
      {"people", result.people},
      {"deployment",
       {{"square_m", config.plan_square_m},
        {"regions_squares", m.areas},
        {"regions_m2", regions_m2},
        {"imbalance", m.imbalance},
        {"area_cv", m.area_cv},
        {"contiguous", m.contiguous},
        {"boundary_length_squares", m.boundary_length},
        {"mode",
         config.deployment_mode == DeploymentMode::kDistributed ? "distributed" : "centralized"},
        {"time_s", result.deployment_time_s},
        {"agreed", result.deployment_agreed},
        {"frames", result.deployment_frames},
        {"bytes", result.deployment_bytes},
        {"piece_transfers", result.deployment_piece_transfers},
        {"squares_carried", result.deployment_squares_carried}}},
      {"radio", toString(config.network.radio)},
      {"sim_time_s", result.sim_time_s},
      {"wall_time_s", result.wall_time_s},
  };
  if (config.floor_plan) metrics["floor_plan"] = config.floor_plan_name;  // else the world's slice
  io::writeMetricsFiles(dir / "metrics.json", metrics);
  // The plan the robots were given, as map_server reads it.
  io::writeMapServer(dir / "floor_plan.yaml",
                     squaresAsMapServer(result.floor_plan, config.plan_square_m,
                                        result.plan_origin_x_m, result.plan_origin_y_m));
  // Each square as 8 x 8 pixels, to be seen.
  const sim::ColorImage squares = regionsImage(result, config.plan_square_m);
  constexpr int kZoom = 8;
  sim::ColorImage zoomed(squares.width_px * kZoom, squares.height_px * kZoom);
  for (int v = 0; v < zoomed.height_px; ++v)
    for (int u = 0; u < zoomed.width_px; ++u)
      std::copy_n(squares.at(u / kZoom, v / kZoom), 3, zoomed.at(u, v));
  io::writeColorPng(dir / "regions.png", zoomed);
  writeReportPage(dir / "report.html", scavengeReportPage(result, config, metrics));
}

}  // namespace hobos::mission
