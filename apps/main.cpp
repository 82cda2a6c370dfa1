// The `hobos` command line: parsing and printing only; the work is in the library.

#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"
#include "hobos/io/map_server_file.h"
#include "hobos/io/rgbd_dataset.h"
#include "hobos/io/seven_scenes_writer.h"
#include "hobos/io/world_file.h"
#include "hobos/mission/align_experiment.h"
#include "hobos/mission/explore_experiment.h"
#include "hobos/mission/explore_live_view.h"
#include "hobos/mission/explore_outputs.h"
#include "hobos/mission/fleet_config.h"
#include "hobos/mission/map_job.h"
#include "hobos/mission/progress_bar.h"
#include "hobos/mission/report_server.h"
#include "hobos/mission/robot_process.h"
#include "hobos/mission/scavenge_experiment.h"
#include "hobos/mission/scavenge_outputs.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/mission/sim_outputs.h"
#include "hobos/mission/sim_server.h"
#include "hobos/sim/demo_world.h"
#include "hobos/sim/world_generators.h"

namespace fs = std::filesystem;
using namespace hobos;

namespace {

// Progress on stderr (mission/progress_bar.h): a bar redrawn in place on a terminal, a plain
// line every 10 s otherwise, nothing with --quiet.
bool quiet = false;

mission::ProgressBar progressBar(std::string label) {
  mission::ProgressBarConfig config;
  config.redraw_in_place = ::isatty(2);
  winsize size{};
  if (config.redraw_in_place && ::ioctl(2, TIOCGWINSZ, &size) == 0 && size.ws_col > 0)
    config.max_width = size.ws_col;
  const auto start = std::chrono::steady_clock::now();
  return mission::ProgressBar(
      std::move(label), config,
      [](std::string_view text) {
        if (quiet) return;
        std::fwrite(text.data(), 1, text.size(), stderr);
        std::fflush(stderr);
      },
      [start] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      });
}

// "sim 41.0 s of 900 s | coverage 34.5% of 90%"
std::string coverageStatus(double sim_time_s, double max_time_s, double coverage,
                           double stop_coverage) {
  char text[96];
  std::snprintf(text, sizeof(text), "sim %.1f s of %.0f s | coverage %.1f%% of %.0f%%", sim_time_s,
                max_time_s, 100.0 * coverage, 100.0 * stop_coverage);
  return text;
}

// "sim 41.0 s of 900 s | found 1/2"
// How far a mission is towards its time limit: the progress bar's bound on the time left.
double timeLimitFraction(double sim_time_s, double max_time_s) {
  return mission::missionFractionDone(sim_time_s, max_time_s, 0.0, 0.0);
}

std::string foundStatus(const mission::ScavengeProgressInfo& p, double max_time_s) {
  char text[96];
  std::snprintf(text, sizeof(text), "sim %.1f s of %.0f s | found %d/%d", p.sim_time_s, max_time_s,
                p.objects_found, p.objects);
  return text;
}

// One scavenger mission's progress: a bar for the first runs, then one for the hunt (each
// times its own phase: a hunt's simulated second costs more wall time than a first run's).
class ScavengeBars {
 public:
  ScavengeBars(const std::string& prefix, double max_time_s)
      : first_runs_(progressBar(prefix + "first runs")),
        hunt_(progressBar(prefix + "hunt")),
        max_time_s_(max_time_s) {}

  void update(const mission::ScavengeProgressInfo& p) {
    if (p.phase == mission::ScavengePhase::kFirstRun) {
      first_runs_.update(
          p.robots ? double(p.first_runs_done) / p.robots : 1.0,
          std::to_string(p.first_runs_done) + "/" + std::to_string(p.robots) + " robots done");
      return;
    }
    first_runs_.finish("");
    hunt_.update(
        mission::missionFractionDone(p.sim_time_s, max_time_s_, p.objects_found, p.objects),
        foundStatus(p, max_time_s_), timeLimitFraction(p.sim_time_s, max_time_s_));
  }
  void finish(const std::string& end_reason) { hunt_.finish(end_reason); }

 private:
  mission::ProgressBar first_runs_, hunt_;
  double max_time_s_;
};

// --world and --world-seed, as every command that loads a world has them.
void addWorldOptions(CLI::App& cmd, std::string& world, std::uint64_t& world_seed,
                     const std::string& description) {
  cmd.add_option("--world", world, description)->capture_default_str();
  cmd.add_option("--world-seed", world_seed, "Seed of the world generator")->capture_default_str();
}

// A world file (.yaml) or a generator's world.
sim::World loadWorld(const std::string& world, std::uint64_t generator_seed) {
  const fs::path path(world);
  return (path.extension() == ".yaml" || path.extension() == ".yml")
             ? io::loadWorldFile(path)
             : sim::generateWorld(world, generator_seed);
}

// The built-in sequence: the demo room rendered along its loop, written in the 7-Scenes
// layout so that it is read back like any recorded dataset.
fs::path writeDemoDataset(const fs::path& out, int frames) {
  const fs::path dir = out / "demo-dataset";
  fs::create_directories(dir);
  const sim::AnalyticScene scene = sim::demoRoom();
  const PinholeIntrinsics K = sim::demoCamera();
  const std::vector<Transform> poses = sim::demoTrajectory(frames);
  io::writeSevenScenesIntrinsics(dir, K);
  mission::ProgressBar bar = progressBar("rendering demo");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    io::writeSevenScenesFrame(dir, i, scene.renderDepth(K, poses[i]), poses[i]);
    bar.update(double(i + 1) / double(poses.size()),
               "frame " + std::to_string(i + 1) + "/" + std::to_string(poses.size()));
  }
  bar.finish(std::to_string(poses.size()) + " frames");
  return dir;
}

struct MapOptions {
  fs::path dataset;
  fs::path out = "hobos-output";
  float voxel_m = 0.05f;
  float truncation_m = 0.5f;
  float min_range_m = 0.5f;
  float max_range_m = 5.0f;
  double patch_distance_m = 3.0;
  double patch_angle_deg = 90.0;
  std::size_t patch_frames = 0;
  std::size_t max_frames = 0;
  std::size_t frame_step = 1;
  int threads = 0;
  bool carve = false;
  std::string weight = "quadratic";
  std::string distance = "projective";
  double max_incidence_deg = -1.0;  // -1: none, or 75 with --distance plane
  int demo_frames = 120;
};

void addMapCommand(CLI::App& app, MapOptions& o) {
  CLI::App* map = app.add_subcommand(
      "map",
      "Integrate an RGB-D sequence into a manifold TSDF map (patches), and write meshes, the "
      "map file, stats.json and report.html. Without --dataset, a built-in demo room is "
      "rendered first.");
  map->add_option("--dataset", o.dataset,
                  "Folder in the 7-Scenes/3DMatch layout (camera-intrinsics.txt, "
                  "frame-NNNNNN.depth.png, frame-NNNNNN.pose.txt) or the TUM RGB-D layout "
                  "(depth.txt, groundtruth.txt)")
      ->check(CLI::ExistingDirectory);
  map->add_option("--out", o.out, "Output folder (created if needed)")->capture_default_str();
  map->add_option("--voxel", o.voxel_m, "Voxel size in metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  map->add_option("--truncation", o.truncation_m, "Truncation distance d_max in metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  map->add_option("--min-range", o.min_range_m, "Ignore depth below this, metres")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  map->add_option("--max-range", o.max_range_m, "Ignore depth above this, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  map->add_option("--patch-distance", o.patch_distance_m,
                  "New patch after this translation from the patch origin, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  map->add_option("--patch-angle", o.patch_angle_deg,
                  "New patch after this rotation from the patch origin, degrees")
      ->check(CLI::Range(0.1, 360.0))
      ->capture_default_str();
  map->add_option("--patch-frames", o.patch_frames,
                  "New patch after this many frames (0: no limit)")
      ->capture_default_str();
  map->add_option("--frames", o.max_frames, "Integrate at most this many frames (0: all)")
      ->capture_default_str();
  map->add_option("--step", o.frame_step, "Integrate every n-th frame")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  map->add_option("--threads", o.threads, "Integration threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  map->add_flag("--carve", o.carve,
                "Carve free space (integrate d = d_max in front of the band) instead of the "
                "paper's rule of skipping |d| > d_max");
  map->add_option("--weight", o.weight,
                  "Measurement weight: quadratic (1/z^2 with drop-off) or constant")
      ->check(CLI::IsMember({"quadratic", "constant"}))
      ->capture_default_str();
  map->add_option("--distance", o.distance,
                  "Signed distance: projective (along the optical axis) or plane (to the "
                  "surface's tangent plane)")
      ->check(CLI::IsMember({"projective", "plane"}))
      ->capture_default_str();
  map->add_option("--max-incidence", o.max_incidence_deg,
                  "Skip pixels that see their surface at more than this angle from its normal, "
                  "degrees (0: keep all; default: 0, or 75 with --distance plane)")
      ->check(CLI::Range(0.0, 89.0));
  map->add_option("--demo-frames", o.demo_frames, "Frames of the built-in demo sequence")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
}

int runMap(const MapOptions& o) {
  mission::MapJobConfig config;
  config.map.voxel_size_m = o.voxel_m;
  config.map.integrator.truncation_m = o.truncation_m;
  config.map.integrator.min_range_m = o.min_range_m;
  config.map.integrator.max_range_m = o.max_range_m;
  config.map.integrator.carve_free_space = o.carve;
  config.map.integrator.num_threads = o.threads;
  config.map.integrator.weight_mode =
      o.weight == "constant" ? tsdf::WeightMode::kConstant : tsdf::WeightMode::kQuadraticDecay;
  config.map.integrator.distance_mode =
      o.distance == "plane" ? tsdf::DistanceMode::kPointToPlane : tsdf::DistanceMode::kProjective;
  const double incidence_deg =
      o.max_incidence_deg >= 0.0 ? o.max_incidence_deg : (o.distance == "plane" ? 75.0 : 0.0);
  config.map.integrator.max_incidence_rad = float(incidence_deg * M_PI / 180.0);
  config.map.lifetime.max_translation_m = o.patch_distance_m;
  config.map.lifetime.max_rotation_rad = o.patch_angle_deg * M_PI / 180.0;
  config.map.lifetime.max_frames = o.patch_frames;
  config.max_frames = o.max_frames;
  config.frame_step = o.frame_step;
  std::string error;
  if (!config.map.isValid(&error)) throw InputError("invalid mapping options: " + error);

  fs::create_directories(o.out);
  const fs::path dataset = o.dataset.empty() ? writeDemoDataset(o.out, o.demo_frames) : o.dataset;
  const auto sequence = io::openRgbdDataset(dataset);
  std::printf("dataset %s: %zu frames, %dx%d px\n", dataset.c_str(), sequence->size(),
              sequence->intrinsics().width_px, sequence->intrinsics().height_px);

  manifold::ManifoldMap map(config.robot, config.map);
  mission::ProgressBar bar = progressBar("mapping");
  mission::MapJobResult result =
      mission::integrateSequence(*sequence, config, map, [&](std::size_t done, std::size_t total) {
        bar.update(total ? double(done) / double(total) : 1.0,
                   "frame " + std::to_string(done) + "/" + std::to_string(total));
      });
  bar.finish(std::to_string(result.frames) + " frames");
  mission::writeMapOutputs(o.out, map, config, result);

  std::printf(
      "frames %zu, patches %zu, blocks %zu, observed voxels %zu, TSDF memory %.1f MiB\n"
      "integration %.1f ms/frame (%.2f s), mesh %zu triangles (%.2f s)\n"
      "wrote %s/map.ply (and map.glb), %s/patches/, %s/map.hmap (%.1f MiB), %s/stats.json (and "
      "stats.csv)\nreport: %s/report.html (open it in a browser)\n",
      result.frames, result.patches, result.blocks, result.observed_voxels,
      result.memory_bytes / 1048576.0,
      result.frames ? 1000.0 * result.seconds.integrate_s / result.frames : 0.0,
      result.seconds.integrate_s, result.mesh_triangles, result.seconds.mesh_s, o.out.c_str(),
      o.out.c_str(), o.out.c_str(), result.map_file_bytes / 1048576.0, o.out.c_str(),
      o.out.c_str());
  return 0;
}

// The drifting odometry's two main errors (sim::OdometryConfig).
void addOdometryOptions(CLI::App& cmd, double& drift_percent, double& yaw_walk_deg_per_sqrt_m) {
  cmd.add_option("--drift", drift_percent, "Odometry scale drift, percent of distance")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  cmd.add_option("--yaw-walk", yaw_walk_deg_per_sqrt_m,
                 "Odometry heading random walk, degrees per square root of metre")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
}

struct SimOptions {
  std::string world = "carpark";
  std::uint64_t seed = 1;
  int robots = 1;
  std::string route = "loop";
  int laps = 1;
  bool true_poses = false;
  double drift_percent = sim::OdometryConfig{}.drift_percent;
  double yaw_walk_deg_per_sqrt_m = sim::OdometryConfig{}.yaw_walk_deg_per_sqrt_m;
  bool align = false;
  float voxel_m = 0.05f;
  float truncation_m = 0.5f;
  std::vector<int> save_frames = {10};
  fs::path out = "hobos-sim";
};

void addSimCommand(CLI::App& app, SimOptions& o) {
  CLI::App* sim = app.add_subcommand(
      "sim",
      "Run robots along a scripted route in a simulated world; each maps its stereo-like "
      "depth with its drifting odometry. Writes maps, images, trajectories, metrics.json and "
      "report.html.");
  sim->add_option("--world", o.world,
                  "A world generator (carpark, storage, office, maze, hobos_u, hobos_holes) or a "
                  "world file (.yaml)")
      ->capture_default_str();
  sim->add_option("--seed", o.seed, "Seed of the world generator and of all noise")
      ->capture_default_str();
  sim->add_option("--robots", o.robots, "Number of robots")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sim->add_option("--route", o.route, "Route of the world to drive (e.g. loop)")
      ->capture_default_str();
  sim->add_option("--laps", o.laps, "Laps of a closed route (2: the paper's double loop)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  sim->add_flag("--true-poses", o.true_poses, "Map with ground-truth poses instead of odometry");
  addOdometryOptions(*sim, o.drift_percent, o.yaw_walk_deg_per_sqrt_m);
  sim->add_flag("--align", o.align,
                "Align and fuse every terminated patch (Algorithm 1 and a pose graph) in a "
                "background thread; writes the corrected trajectories and alignments.csv");
  sim->add_option("--voxel", o.voxel_m, "Voxel size in metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sim->add_option("--truncation", o.truncation_m, "Truncation distance d_max in metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sim->add_option("--save-frames", o.save_frames,
                  "Depth frame numbers whose depth and colour images are written as PNG")
      ->delimiter(',')
      ->capture_default_str();
  sim->add_option("--out", o.out, "Output folder")->capture_default_str();
}

int runSim(const SimOptions& o) {
  const sim::World world = loadWorld(o.world, o.seed);
  mission::SimMissionConfig config;
  config.robots = o.robots;
  config.route = o.route;
  config.laps = o.laps;
  config.seed = o.seed;
  config.map_with_true_poses = o.true_poses;
  config.saved_frames = o.save_frames;
  config.odometry.drift_percent = o.drift_percent;
  config.odometry.yaw_walk_deg_per_sqrt_m = o.yaw_walk_deg_per_sqrt_m;
  config.align_patches = o.align;
  config.map.voxel_size_m = o.voxel_m;
  config.map.integrator.truncation_m = o.truncation_m;
  std::printf("world %s: %zu triangles, %d robot(s), route '%s' x%d\n", world.name.c_str(),
              world.mesh.triangles.size(), o.robots, o.route.c_str(), o.laps);
  mission::ProgressBar bar = progressBar("simulating");
  const mission::SimMissionResult result =
      mission::runSimMission(world, config, [&](double sim_time_s, double route_done) {
        char status[64];
        std::snprintf(status, sizeof(status), "sim %.1f s | route %.0f%%", sim_time_s,
                      100.0 * route_done);
        bar.update(route_done, status);
      });
  bar.finish("sim " + std::to_string(int(std::lround(result.sim_time_s))) + " s");
  fs::create_directories(o.out);
  mission::writeSimOutputs(o.out, result, config);
  for (const mission::RobotRun& run : result.robots)
    std::printf(
        "%s: %d depth frames, %.1f m driven, odometry end error %.2f m, map mean error %.3f m, "
        "completeness %.1f%%%s\n",
        run.name.c_str(), run.depth_frames, run.trajectory.length_m, run.trajectory.final_error_m,
        run.accuracy.mean_error_m, 100.0 * run.accuracy.completeness,
        run.collided ? " (collided)" : "");
  for (const mission::RobotRun& run : result.robots) {
    if (!o.align) break;
    const mission::AlignmentSummary a = mission::summarizeAlignments(run.alignments);
    std::printf(
        "%s: %zu patches aligned (%zu corrected, %zu fused, %zu without reference, %zu ICP "
        "failures, %zu rejected), %.3f s median per patch; corrected end error %.2f m\n",
        run.name.c_str(), a.patches, a.corrected, a.fused, a.no_reference, a.icp_failed, a.rejected,
        a.median_time_s, run.corrected.final_error_m);
  }
  std::printf(
      "simulated %.1f s in %.1f s wall time (%.1fx real time), metrics %.1f s; wrote "
      "%s/metrics.json\nreport: %s/report.html (open it in a browser)\n",
      result.sim_time_s, result.wall_time_s,
      result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0.0, result.metrics_wall_s,
      o.out.c_str(), o.out.c_str());
  return 0;
}

// --serve, --serve-host and --serve-keep of the commands that run an exploration.
struct ServeOptions {
  int port = -1;  // -1: not served
  std::string host = "127.0.0.1";
  bool keep = false;

  void check() const {
    if (keep && port < 0) throw InputError("--serve-keep needs --serve PORT");
  }
  // The live view of the mission writing to `out`, or none without --serve.
  [[nodiscard]] std::unique_ptr<mission::ExploreLiveView> start(const fs::path& out) const {
    if (port < 0) return nullptr;
    auto live = std::make_unique<mission::ExploreLiveView>(
        mission::ReportServerConfig{out, host, std::uint16_t(port), {}});
    std::printf("live report: %s\n", live->server().pageUrl().c_str());
    std::fflush(stdout);
    return live;
  }
  // After the outputs are written: with --serve-keep, the folder until Ctrl-C.
  void finish(mission::ExploreLiveView* live, const fs::path& out) const {
    if (live == nullptr || !keep) return;
    std::printf("report: %s (serving %s until Ctrl-C)\n", live->server().pageUrl().c_str(),
                out.c_str());
    std::fflush(stdout);
    live->server().waitForInterrupt();
  }
};

void addServeOptions(CLI::App* cmd, ServeOptions& o) {
  cmd->add_option("--serve", o.port,
                  "While the mission runs, serve its report page live on this port of "
                  "--serve-host (0: any free port; open the address it prints): coverage and "
                  "trajectories as they grow, the map and metrics when it ends")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--serve-host", o.host, "The address --serve listens on")->capture_default_str();
  cmd->add_flag("--serve-keep", o.keep,
                "With --serve: once the outputs are written, go on serving the folder until "
                "Ctrl-C (without it the command exits, as without --serve)");
}

struct ExploreOptions {
  std::string world = "carpark";
  std::uint64_t world_seed = 1;
  std::uint64_t seed = 1;
  int robots = 3;
  std::string strategy = "nbv";
  std::string marking = "frustum";
  bool stop_on_truth = false;
  std::string planner = "lazy-prm-star";
  bool random_starts = false;
  bool true_poses = false;
  bool align = false;
  bool posterior = false;
  double drift_percent = sim::OdometryConfig{}.drift_percent;
  double yaw_walk_deg_per_sqrt_m = sim::OdometryConfig{}.yaw_walk_deg_per_sqrt_m;
  double stop_coverage = 0.9;
  double max_time_s = 900.0;
  double beta = 0.25;
  std::string radio = "ideal";
  bool measure_whole_patches = false;
  fs::path out = "hobos-explore";
  ServeOptions serve;
};

void addExploreCommand(CLI::App& app, ExploreOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "explore",
      "Explore a simulated world's box with a fleet (paper 000, Algorithm 2): next-best views "
      "J = U exp(-beta C) over one-to-many Lazy-PRM*, shared grids, patches and intentions. "
      "Runs to the stop coverage or the time limit; writes the merged map, trajectories, "
      "coverage.csv, metrics.json and report.html (all of it on one page for a browser).");
  addWorldOptions(*cmd, o.world, o.world_seed,
                  "A world generator (carpark, storage, office, maze, hobos_u, hobos_holes) or a "
                  "world file (.yaml)");
  cmd->add_option("--seed", o.seed, "Seed of the random starts and of all noise")
      ->capture_default_str();
  cmd->add_option("--robots", o.robots, "Number of robots")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--strategy", o.strategy,
                  "nbv (Eq. 5 with intentions) or nearest (nearest frontier, as explore_lite)")
      ->check(CLI::IsMember({"nbv", "nearest"}))
      ->capture_default_str();
  cmd->add_option("--marking", o.marking,
                  "frustum (the paper's rule: every cell in the sensor's pyramid) or visibility "
                  "(only the cells the depth rays crossed)")
      ->check(CLI::IsMember({"visibility", "frustum"}))
      ->capture_default_str();
  cmd->add_option("--planner", o.planner, "lazy-prm-star, ompl-lazy-prm-star or grid-astar")
      ->check(CLI::IsMember({"lazy-prm-star", "ompl-lazy-prm-star", "grid-astar"}))
      ->capture_default_str();
  cmd->add_flag("--random-starts", o.random_starts, "Random free starts instead of the world's");
  cmd->add_flag("--true-poses", o.true_poses, "Map with ground-truth poses instead of odometry");
  cmd->add_flag("--align", o.align,
                "Each robot aligns and fuses its terminated patches (Algorithm 1 and a pose "
                "graph) before sending them, and plans with its corrected pose");
  cmd->add_flag("--posterior", o.posterior,
                "With --align: the paper's posterior correction only (the map is corrected, the "
                "robot plans with its odometry pose)");
  addOdometryOptions(*cmd, o.drift_percent, o.yaw_walk_deg_per_sqrt_m);
  cmd->add_option("--stop-coverage", o.stop_coverage, "Grid coverage that ends the mission")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  cmd->add_flag("--stop-on-truth", o.stop_on_truth,
                "Stop on the ground-truth coverage instead of the grids' (for --marking "
                "visibility, whose grids never count the inside of objects)");
  cmd->add_option("--max-time", o.max_time_s, "Time limit in simulated seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--beta", o.beta, "Eq. (5)'s weight of the path length, 1/m")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--radio", o.radio,
                  "How HOBOSnet's frames travel: ideal (every link up, no limit, delay or loss) "
                  "or range (the simulated radio: range, walls, bandwidth, latency, loss)")
      ->check(CLI::IsMember({"ideal", "range"}))
      ->capture_default_str();
  cmd->add_flag("--measure-whole-patches", o.measure_whole_patches,
                "Also encode each sent patch whole, to compare with its delta updates "
                "(metrics.json: patch_updates)");
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
  addServeOptions(cmd, o.serve);
}

int runExplore(const ExploreOptions& o) {
  o.serve.check();
  const sim::World world = loadWorld(o.world, o.world_seed);
  mission::ExploreMissionConfig config;
  config.robots = o.robots;
  config.seed = o.seed;
  config.random_starts = o.random_starts;
  config.map_with_true_poses = o.true_poses;
  config.stop_coverage = o.stop_coverage;
  config.stop_on_truth = o.stop_on_truth;
  config.max_time_s = o.max_time_s;
  config.agent.align_patches = o.align;
  config.agent.align_apply_after_frames = 2;  // replays the same whatever the load
  config.agent.plan_with_corrected_pose = !o.posterior;
  config.odometry.drift_percent = o.drift_percent;
  config.odometry.yaw_walk_deg_per_sqrt_m = o.yaw_walk_deg_per_sqrt_m;
  config.agent.nbv.beta_per_m = o.beta;
  config.agent.nbv.strategy = o.strategy == "nbv" ? explore::ExploreStrategy::kNextBestView
                                                  : explore::ExploreStrategy::kNearestFrontier;
  config.agent.marking =
      o.marking == "frustum" ? explore::ViewMode::kFrustum : explore::ViewMode::kVisibility;
  config.agent.planner = o.planner == "ompl-lazy-prm-star" ? agent::PlannerKind::kOmplLazyPrm
                         : o.planner == "grid-astar"       ? agent::PlannerKind::kGridAStar
                                                           : agent::PlannerKind::kLazyPrmStar;
  config.radio = o.radio == "range" ? mission::RadioMode::kRange : mission::RadioMode::kIdeal;
  config.measure_whole_patches = o.measure_whole_patches;
  std::printf(
      "world %s: box %.1f x %.1f x %.1f m, %d robot(s), strategy %s, %s marking, %s radio\n",
      world.name.c_str(), world.explore_box.max.x() - world.explore_box.min.x(),
      world.explore_box.max.y() - world.explore_box.min.y(),
      world.explore_box.max.z() - world.explore_box.min.z(), o.robots, o.strategy.c_str(),
      o.marking.c_str(), o.radio.c_str());
  const std::unique_ptr<mission::ExploreLiveView> live = o.serve.start(o.out);
  mission::ProgressBar bar = progressBar("exploring");
  const mission::ExploreMissionResult result = mission::runExploreMission(
      world, config,
      [&](double sim_time_s, double coverage) {
        bar.update(
            mission::missionFractionDone(sim_time_s, o.max_time_s, coverage, o.stop_coverage),
            coverageStatus(sim_time_s, o.max_time_s, coverage, o.stop_coverage),
            timeLimitFraction(sim_time_s, o.max_time_s));
      },
      live ? live->observer() : mission::ExploreObserver{});
  bar.finish(result.end_reason);
  mission::writeExploreOutputs(o.out, result, config);
  if (live) live->finish(result);
  for (const mission::ExplorerRun& run : result.robots) {
    const auto [median, max] = mission::medianAndMax(run.nbv_times_s);
    std::printf("%s: %.1f m driven, %d views (median %.3f s, max %.3f s to plan)%s%s\n",
                run.name.c_str(), run.distance_m, run.views_planned, median, max,
                run.collided ? ", collided" : "",
                run.done_reason.empty() ? "" : (", stopped: " + run.done_reason).c_str());
    if (run.network && result.sim_time_s > 0.0)
      std::printf("  HOBOSnet: %.0f frames/min, %.1f kB/min sent; %llu fleet items received\n",
                  double(run.network->node.frames_sent) * 60.0 / result.sim_time_s,
                  double(run.network->node.bytes_sent) * 60.0 / result.sim_time_s / 1000.0,
                  static_cast<unsigned long long>(run.network->node.fleet_items_received));
  }
  const mission::CoverageSample last =
      result.coverage.empty() ? mission::CoverageSample{} : result.coverage.back();
  std::printf(
      "%s after %.1f s: grid coverage %.1f%%, ground truth %.1f%%; %.1f s wall time; wrote "
      "%s/metrics.json\nreport: %s/report.html (open it in a browser)\n",
      result.end_reason.c_str(), result.sim_time_s, 100.0 * last.grid, 100.0 * last.truth,
      result.wall_time_s, o.out.c_str(), o.out.c_str());
  o.serve.finish(live.get(), o.out);
  return 0;  // the live view sends what is pending (2 s at most) and stops
}

struct ViewOptions {
  fs::path folder;
  int port = 8080;
  std::string host = "127.0.0.1";
};

void addViewCommand(CLI::App& app, ViewOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Serve a mission's report (report.html and the files beside it) over HTTP until Ctrl-C, "
      "and print its address to open in a browser. Only the folder's files are served.");
  cmd->add_option("folder", o.folder, "The folder a mission wrote (its --out)")->required();
  cmd->add_option("--port", o.port, "Port to listen on (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--host", o.host, "Address to listen on (127.0.0.1: this machine only)")
      ->capture_default_str();
}

int runView(const ViewOptions& o) {
  mission::ReportServer server(
      mission::ReportServerConfig{o.folder, o.host, std::uint16_t(o.port), std::nullopt});
  std::printf("report: %s (serving %s until Ctrl-C)\n", server.pageUrl().c_str(), o.folder.c_str());
  std::fflush(stdout);
  server.waitForInterrupt();
  return 0;
}

// The scavenger hunt's vision options, for `scavenge` and `bench scavenge`: which locations of
// a view map the HMM takes for neighbours besides consecutive ones
// (vision::ViewMapConfig::link_views_within_m / _rad), and when a fix is taken.
struct VisionOptions {
  double within_m = 0.0;
  double within_deg = 180.0;
  bool fix_needs_agreement = false;
  double hmm_jump = mission::ScavengeMissionConfig().localizer.hmm.jump_probability;

  void apply(mission::ScavengeMissionConfig& c) const {
    c.first_run.view_map.link_views_within_m = within_m;
    c.first_run.view_map.link_views_within_rad = within_deg * M_PI / 180.0;
    c.localizer.fix_needs_naive_agreement = fix_needs_agreement;
    c.localizer.hmm.jump_probability = hmm_jump;
  }
};

void addVisionOptions(CLI::App& cmd, VisionOptions& o) {
  cmd.add_option("--link-views-within", o.within_m,
                 "vision: locations also neighbour in the HMM when views of theirs were "
                 "recorded this close, metres (0: only consecutive locations, as the paper)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--link-views-angle", o.within_deg,
                 "... and their optical axes within this angle, degrees")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd.add_flag("--fix-needs-agreement", o.fix_needs_agreement,
               "vision: correct the pose only when the best matched view is of the HMM's "
               "location");
  cmd.add_option("--hmm-jump", o.hmm_jump,
                 "vision: the HMM's probability of moving to any location in a step, mixed into "
                 "Eq. (3) (0: the paper's neighbours only)")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
}

struct ScavengeOptions {
  std::string world = "office";
  std::uint64_t world_seed = 1;
  std::uint64_t seed = 1;
  int robots = 3;
  int people = 6;
  double max_time_s = 900.0;
  std::string radio = "ideal";
  std::string localization = "vision";
  fs::path floor_plan;
  std::string deploy = "centralized";
  VisionOptions vision;
  fs::path out = "hobos-scavenge";
};

void addScavengeCommand(CLI::App& app, ScavengeOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "scavenge",
      "The HOBOS scavenger hunt: the fleet gets the floor plan and the list of objects, splits "
      "the plan by the Potts model, covers each region with D* Lite among walking people, "
      "recognizes the objects by SIFT and reports where they are over HOBOSnet. Writes "
      "metrics.json, objects.csv, the floor plan, regions.png and trajectories.");
  addWorldOptions(
      *cmd, o.world, o.world_seed,
      "A world generator (office, carpark, storage, ...) or a world file (.yaml) with objects");
  cmd->add_option("--seed", o.seed, "Seed of the deployment, the people and all noise")
      ->capture_default_str();
  cmd->add_option("--robots", o.robots, "Number of robots")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--people", o.people, "People walking through the building")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--max-time", o.max_time_s, "Time limit in simulated seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--radio", o.radio, "How HOBOSnet's frames travel: ideal or range")
      ->check(CLI::IsMember({"ideal", "range"}))
      ->capture_default_str();
  cmd->add_option("--localization", o.localization,
                  "vision: a first run gathers each robot's view map, then Markov localization "
                  "corrects the odometry; odometry: the drifting odometry alone")
      ->check(CLI::IsMember({"vision", "odometry"}))
      ->capture_default_str();
  cmd->add_option("--floor-plan", o.floor_plan,
                  "The floor plan the robots receive instead of the world's slice: a map_server "
                  "YAML (and its PGM) in the world frame, origin yaw 0; unknown cells are free "
                  "for D* Lite but not searched");
  cmd->add_option("--deploy", o.deploy,
                  "Who divides the plan: centralized (one computer, as the paper) or distributed "
                  "(the robots over HOBOSnet before they start)")
      ->check(CLI::IsMember({"centralized", "distributed"}))
      ->capture_default_str();
  addVisionOptions(*cmd, o.vision);
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
}

int runScavenge(const ScavengeOptions& o) {
  mission::ScavengeMissionConfig config;
  if (!o.floor_plan.empty()) {
    config.floor_plan = io::readMapServer(o.floor_plan);
    config.floor_plan_name = o.floor_plan.string();
  }
  const sim::World world = loadWorld(o.world, o.world_seed);
  config.robots = o.robots;
  config.seed = o.seed;
  config.people = o.people;
  config.max_time_s = o.max_time_s;
  config.network.radio =
      o.radio == "range" ? mission::RadioMode::kRange : mission::RadioMode::kIdeal;
  config.localization = o.localization == "odometry" ? mission::ScavengeLocalization::kOdometry
                                                     : mission::ScavengeLocalization::kVision;
  config.deployment_mode = o.deploy == "distributed" ? mission::DeploymentMode::kDistributed
                                                     : mission::DeploymentMode::kCentralized;
  o.vision.apply(config);
  std::printf(
      "world %s: %zu objects to find, %d robot(s), %d people, %s radio, %s localization, %s "
      "deployment\n",
      world.name.c_str(), world.objects.size(), o.robots, o.people, o.radio.c_str(),
      o.localization.c_str(), o.deploy.c_str());
  if (config.floor_plan)
    std::printf("floor plan %s: %d x %d cells of %g m\n", config.floor_plan_name.c_str(),
                config.floor_plan->width, config.floor_plan->height,
                config.floor_plan->resolution_m);
  ScavengeBars bars("", config.max_time_s);
  const mission::ScavengeMissionResult result = mission::runScavengeMission(
      world, config, [&](const mission::ScavengeProgressInfo& p) { bars.update(p); });
  bars.finish(result.end_reason);
  if (config.deployment_mode == mission::DeploymentMode::kDistributed)
    std::printf(
        "distributed deployment: %s after %.1f s, %llu frames, %llu bytes, %lld piece "
        "transfers (%lld squares)\n",
        result.deployment_agreed ? "agreed" : "NOT agreed", result.deployment_time_s,
        static_cast<unsigned long long>(result.deployment_frames),
        static_cast<unsigned long long>(result.deployment_bytes),
        static_cast<long long>(result.deployment_piece_transfers),
        static_cast<long long>(result.deployment_squares_carried));
  mission::writeScavengeOutputs(o.out, result, config);
  for (const mission::ObjectReport& obj : result.objects)
    if (obj.found)
      std::printf("%s: found by %s at %.1f s, %.2f m off\n", obj.name.c_str(),
                  result.robots[std::size_t(obj.robot)].name.c_str(), obj.time_s, obj.error_m);
    else
      std::printf("%s: not found\n", obj.name.c_str());
  for (const mission::ScavengerRun& run : result.robots) {
    const mission::LocalizationCounts seen = mission::countLocalization(run.localization_log);
    const auto percent = [&](std::size_t part) {
      return 100.0 * double(part) / double(seen.images);
    };
    if (seen.images > 0)
      std::printf(
          "%s: first run %.0f s, %.1f m, %zu bumps, %zu views in %zu locations; HMM right in "
          "%.0f%% of %zu images, same place in %.0f%% (naive %.0f%%, %.0f%%); %.2f m RMS off "
          "(odometry alone %.2f m)\n",
          run.name.c_str(), run.first_run_s, run.first_run_distance_m, run.first_run_bumps,
          run.map_views, run.map_locations, percent(seen.hmm_right), seen.images,
          percent(seen.hmm_same_place), percent(seen.naive_right), percent(seen.naive_same_place),
          run.localization.rmse_m, run.odometry_localization.rmse_m);
    if (run.images > 0) {
      const double n = double(run.images);
      std::printf("%s: %zu images, %.3f s each (SIFT %.3f, localization %.3f, recognition %.3f)\n",
                  run.name.c_str(), run.images, run.image_times.total_s / n,
                  run.image_times.sift_s / n, run.image_times.localization_s / n,
                  run.image_times.recognition_s / n);
    }
    const auto stops = [&](agent::StopOutcome outcome) {
      return agent::countStops(run.stops_done, outcome);
    };
    std::printf(
        "%s: region of %.0f m2, %zu/%zu stops (skipped: %zu no progress, %zu took too long, %zu "
        "no plan), %.1f m driven, %zu repairs, %zu bumps%s\n",
        run.name.c_str(), run.region_squares * config.plan_square_m * config.plan_square_m,
        stops(agent::StopOutcome::kReached), run.tour_world.size(),
        stops(agent::StopOutcome::kNoProgress), stops(agent::StopOutcome::kTookTooLong),
        stops(agent::StopOutcome::kNoPlan), run.distance_m, run.replans, run.bumps,
        run.done_reason.empty() ? "" : (", " + run.done_reason).c_str());
  }
  std::printf("%s after %.1f s; %.1f s wall time; wrote %s/metrics.json\n",
              result.end_reason.c_str(), result.sim_time_s, result.wall_time_s, o.out.c_str());
  return 0;
}

struct FleetOptions {
  fs::path config;
  fs::path out = "hobos-fleet";
  RobotId id = 0;
  ServeOptions serve;  // sim-server
};

void addFleetCommands(CLI::App& app, FleetOptions& o) {
  CLI::App* server = app.add_subcommand(
      "sim-server",
      "Serve a simulated world to robot processes (`hobos robot`) over loopback: depth frames, "
      "odometry and the simulated clock out, velocity commands in, in lockstep. Writes the "
      "same report as `hobos explore` when the mission ends.");
  server->add_option("--config", o.config, "The fleet's config file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  server->add_option("--out", o.out, "Output folder")->capture_default_str();
  addServeOptions(server, o.serve);
  CLI::App* robot = app.add_subcommand(
      "robot",
      "Run one robot's whole stack as its own process: it explores the world a sim server "
      "serves and talks HOBOSnet to the other robots over real UDP and TCP sockets.");
  robot->add_option("--id", o.id, "This robot's id (0 .. robots - 1)")->required();
  robot->add_option("--config", o.config, "The fleet's config file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
}

void logLine(const std::string& line) {
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

int runSimServer(const FleetOptions& o) {
  o.serve.check();
  const mission::FleetConfig config = mission::loadFleetConfig(o.config);
  const sim::World world = loadWorld(config.world, config.world_seed);
  const std::unique_ptr<mission::ExploreLiveView> live = o.serve.start(o.out);
  mission::ProgressBar bar = progressBar("fleet exploring");
  const double max_time_s = config.mission.max_time_s, stop = config.mission.stop_coverage;
  mission::SimServerEvents events;
  events.log = [&](const std::string& line) {
    bar.clear();
    logLine(line);
  };
  events.progress = [&](double sim_time_s, double coverage) {
    bar.update(mission::missionFractionDone(sim_time_s, max_time_s, coverage, stop),
               coverageStatus(sim_time_s, max_time_s, coverage, stop),
               timeLimitFraction(sim_time_s, max_time_s));
  };
  if (live) events.observer = live->observer();
  const mission::FleetMissionResult fleet = mission::runSimServer(world, config, events);
  bar.finish(fleet.mission.end_reason);
  const mission::ExploreMissionResult& result = fleet.mission;
  mission::writeExploreOutputs(o.out, result, config.mission);
  if (live) live->finish(result);
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const mission::ExplorerRun& run = result.robots[i];
    std::printf("%s: %.1f m driven, %d views, connected %u time(s)%s\n", run.name.c_str(),
                run.distance_m, run.views_planned, fleet.connections[i],
                run.done_reason.empty() ? "" : (", stopped: " + run.done_reason).c_str());
  }
  const mission::CoverageSample last =
      result.coverage.empty() ? mission::CoverageSample{} : result.coverage.back();
  std::printf(
      "%s after %.1f s: grid coverage %.1f%%, ground truth %.1f%%; %.1f s wall time; wrote "
      "%s/metrics.json\nreport: %s/report.html (open it in a browser)\n",
      result.end_reason.c_str(), result.sim_time_s, 100.0 * last.grid, 100.0 * last.truth,
      result.wall_time_s, o.out.c_str(), o.out.c_str());
  o.serve.finish(live.get(), o.out);
  return 0;
}

int runRobot(const FleetOptions& o) {
  const mission::FleetConfig config = mission::loadFleetConfig(o.config);
  if (int(o.id) >= config.mission.robots)
    throw InputError("--id " + std::to_string(o.id) + ": the fleet in " + o.config.string() +
                     " has " + std::to_string(config.mission.robots) + " robots");
  (void)mission::runRobotProcess(o.id, config, logLine);
  return 0;
}

struct BenchExploreOptions {
  std::string world = "carpark";
  std::uint64_t world_seed = 1;
  std::vector<int> team_sizes = {1, 2, 3};
  int runs = 5;
  std::vector<std::string> strategies = {"nbv", "nearest"};
  std::string marking = "frustum";
  double stop_coverage = 0.9;
  double max_time_s = 900.0;
  fs::path out = "hobos-bench-explore";
};

struct BenchAlignOptions {
  std::string world = "storage";
  std::uint64_t world_seed = 1;
  std::string route = "loop";
  int laps = 2;
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  double drift_percent = 1.0;
  double yaw_walk_deg_per_sqrt_m = 0.5;
  std::string mode = "background";
  int robots = 1;
  bool own_frames = false;
  bool target_all = false;
  double capture_m = 0.5;
  double min_fitness = 0.4;
  bool paper = false;
  double anchor_sigma_m = align::PatchPoseGraphConfig{}.anchor_extra_sigma_m;
  double anchor_sigma_deg = align::PatchPoseGraphConfig{}.anchor_extra_sigma_rad * 180.0 / M_PI;
  fs::path out = "hobos-bench-align";
};

void addBenchAlignCommand(CLI::App& bench, BenchAlignOptions& o) {
  CLI::App* cmd = bench.add_subcommand(
      "align",
      "Paper 000's map alignment experiment (Figs. 4 and 5): a double loop with drifting "
      "odometry, mapped without and with Algorithm 1; writes runs.csv, table.md and each "
      "mission's outputs");
  addWorldOptions(*cmd, o.world, o.world_seed,
                  "A world generator or a world file (.yaml) with the route");
  cmd->add_option("--route", o.route, "The closed route to drive")->capture_default_str();
  cmd->add_option("--laps", o.laps, "Laps (2: the paper's double loop)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--seeds", o.seeds, "Seeds of the noise and the odometry, one run each")
      ->delimiter(',')
      ->capture_default_str();
  addOdometryOptions(*cmd, o.drift_percent, o.yaw_walk_deg_per_sqrt_m);
  cmd->add_option("--robots", o.robots, "Robots driving the route")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->add_flag("--own-frames", o.own_frames,
                "Robots start in their own frames, co-localize at the world's landmark and "
                "then share their patches (the paper's Fig. 8)");
  cmd->add_flag("--target-all", o.target_all,
                "ICP against every overlapping patch, not only the reference");
  cmd->add_option("--capture", o.capture_m, "ICP's first correspondence distance, metres")
      ->check(CLI::Range(0.1, 5.0))
      ->capture_default_str();
  cmd->add_option("--min-fitness", o.min_fitness,
                  "Share of the candidate's samples ICP must find on the reference")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--mode", o.mode, "Alignment beside mapping (background) or inline (sync)")
      ->check(CLI::IsMember({"background", "sync"}))
      ->capture_default_str();
  cmd->add_flag("--paper", o.paper,
                "Algorithm 1 as the paper has it: no pose graph, earlier patches never move");
  cmd->add_option("--anchor-sigma", o.anchor_sigma_m,
                  "Pose graph: another robot's error on its patches, metres (added to ICP's)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--anchor-sigma-deg", o.anchor_sigma_deg,
                  "Pose graph: another robot's heading error on its patches, degrees")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
}

int runBenchAlign(const BenchAlignOptions& o) {
  const sim::World world = loadWorld(o.world, o.world_seed);
  mission::AlignExperimentConfig config;
  config.mission.route = o.route;
  config.mission.robots = o.robots;
  config.mission.start_in_own_frames = o.own_frames;
  config.mission.share_patches = o.own_frames || o.robots > 1;
  config.mission.laps = o.laps;
  config.mission.odometry.drift_percent = o.drift_percent;
  config.mission.odometry.yaw_walk_deg_per_sqrt_m = o.yaw_walk_deg_per_sqrt_m;
  config.mission.align_mode =
      o.mode == "sync" ? align::AlignMode::kSynchronous : align::AlignMode::kBackground;
  config.mission.alignment.target_all_overlapping = o.target_all;
  config.mission.alignment.icp.max_correspondence_m = o.capture_m;
  config.mission.alignment.icp.min_fitness = o.min_fitness;
  config.mission.alignment.target_margin_m = o.capture_m;
  config.mission.alignment.icp.max_translation_m = std::max(1.0, 1.5 * o.capture_m);
  config.mission.alignment.pose_graph = !o.paper;
  config.mission.alignment.graph.anchor_extra_sigma_m = o.anchor_sigma_m;
  config.mission.alignment.graph.anchor_extra_sigma_rad = o.anchor_sigma_deg * M_PI / 180.0;
  config.mission.saved_frames.clear();
  config.seeds = o.seeds;
  config.out = o.out;
  fs::create_directories(o.out);
  std::printf("world %s, route '%s' x%d, %zu seed(s), drift %.2f%% + %.2f deg/sqrt(m), %s\n",
              world.name.c_str(), o.route.c_str(), o.laps, o.seeds.size(), o.drift_percent,
              o.yaw_walk_deg_per_sqrt_m, o.paper ? "Algorithm 1 only" : "with the pose graph");
  std::fflush(stdout);
  std::vector<mission::AlignRunSummary> done;
  mission::ProgressBar bar = progressBar("bench align");
  const auto runs = mission::runAlignExperiment(
      world, config,
      [&](const mission::AlignRunSummary& r, int n, int total) {
        bar.clear();
        std::printf("[%d/%d] seed %llu:", n, total, static_cast<unsigned long long>(r.seed));
        for (std::size_t i = 0; i < r.odometry.size(); ++i)
          std::printf(" robot %zu %.1f m, end drift %.3f m -> %.3f m;", i, r.odometry[i].length_m,
                      r.odometry[i].final_error_m, r.corrected[i].final_error_m);
        std::printf(" map error %.4f m -> %.4f m, %.3f s per patch (median)\n",
                    r.map_odometry.mean_error_m, r.map_aligned.mean_error_m,
                    r.alignment.median_time_s);
        std::fflush(stdout);
        done.push_back(r);
        io::writeFileAtomically(o.out / "runs.csv",
                                [&](std::ostream& f) { f << mission::alignRunsCsv(done); });
      },
      [&](int running, int missions, double sim_time_s, double route_done) {
        char status[96];
        std::snprintf(status, sizeof(status), "mission %d/%d | sim %.1f s | route %.0f%%",
                      running + 1, missions, sim_time_s, 100.0 * route_done);
        bar.update((running + route_done) / missions, status);
      });
  bar.finish(std::to_string(runs.size()) + " seeds");
  const std::string table = mission::alignTableMarkdown(runs);
  io::writeFileAtomically(o.out / "table.md", [&](std::ostream& f) { f << table; });
  std::printf("\n%s\nwrote %s/runs.csv, %s/table.md and seed-*/{odometry,aligned}/\n",
              table.c_str(), o.out.c_str(), o.out.c_str());
  return 0;
}

struct BenchScavengeOptions {
  std::string world = "office";
  std::uint64_t world_seed = 1;
  std::vector<int> team_sizes = {1, 2, 4, 8};
  std::vector<std::uint64_t> seeds = {1};
  int people = 6;
  std::string localization = "vision";
  double max_time_s = 1800.0;
  VisionOptions vision;
  bool compare_hmm_neighbours = false;
  fs::path out = "hobos-bench-scavenge";
};

void addBenchScavengeCommand(CLI::App& bench, BenchScavengeOptions& o) {
  CLI::App* cmd = bench.add_subcommand(
      "scavenge",
      "The HOBOS paper's scaling: the scavenger hunt for each team size and seed, the time "
      "until every object is found and its speed-up against the smallest team; writes "
      "runs.csv, table.md and each mission's outputs");
  addWorldOptions(*cmd, o.world, o.world_seed,
                  "A world generator or a world file (.yaml) with objects");
  cmd->add_option("--robots", o.team_sizes, "Team sizes")
      ->delimiter(',')
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--seeds", o.seeds, "Seeds of the deployment, the people and the noise")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--people", o.people, "People walking through the building")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--localization", o.localization, "vision or odometry")
      ->check(CLI::IsMember({"vision", "odometry"}))
      ->capture_default_str();
  cmd->add_option("--max-time", o.max_time_s, "Time limit of a mission, simulated seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  addVisionOptions(*cmd, o.vision);
  cmd->add_flag("--compare-hmm-neighbours", o.compare_hmm_neighbours,
                "vision: beside each robot's HMM, judge open-loop HMMs on the same images with "
                "the paper's neighbours, and with views linked within 0.5 m, 1 m, and 1 m and 45 "
                "degrees (metrics.json: vision.hmm_right_by_neighbours)");
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
}

int runBenchScavenge(const BenchScavengeOptions& o) {
  const sim::World world = loadWorld(o.world, o.world_seed);
  mission::ScavengeExperimentConfig config;
  config.team_sizes = o.team_sizes;
  config.seeds = o.seeds;
  config.mission.people = o.people;
  config.mission.max_time_s = o.max_time_s;
  config.mission.first_run.max_time_s = o.max_time_s;
  o.vision.apply(config.mission);
  if (o.compare_hmm_neighbours)
    config.mission.compare_hmm_neighbours = {
        {0.0, M_PI}, {0.5, M_PI}, {1.0, M_PI}, {1.0, 45.0 * M_PI / 180.0}};
  config.mission.localization = o.localization == "odometry"
                                    ? mission::ScavengeLocalization::kOdometry
                                    : mission::ScavengeLocalization::kVision;
  config.out = o.out;
  fs::create_directories(o.out);
  std::vector<mission::ScavengeRunSummary> done;
  std::unique_ptr<ScavengeBars> bars;  // of the mission running
  int barred = -1;
  const auto runs = mission::runScavengeExperiment(
      world, config,
      [&](const mission::ScavengeRunSummary& r, int count, int total) {
        if (bars) bars->finish(r.end_reason);
        std::printf(
            "[%d/%d] %d robot(s), seed %llu: %d/%d found%s, %.2f m off on average; %s "
            "after %.1f s (%.0f s wall)\n",
            count, total, r.robots, static_cast<unsigned long long>(r.seed), r.found, r.objects,
            r.all_found_s >= 0.0 ? (" at " + std::to_string(r.all_found_s) + " s").c_str() : "",
            r.mean_error_m, r.end_reason.c_str(), r.sim_time_s, r.wall_time_s);
        std::fflush(stdout);
        done.push_back(r);
        const std::string csv = mission::scavengeRunsCsv(done);
        io::writeFileAtomically(o.out / "runs.csv", [&](std::ostream& f) { f << csv; });
      },
      [&](int running, int missions, const mission::ScavengeProgressInfo& p) {
        if (running != barred) {
          bars = std::make_unique<ScavengeBars>("[" + std::to_string(running + 1) + "/" +
                                                    std::to_string(missions) + "] " +
                                                    std::to_string(p.robots) + " robot(s): ",
                                                o.max_time_s);
          barred = running;
        }
        bars->update(p);
      });
  const std::string table = mission::scavengeTableMarkdown(runs);
  io::writeFileAtomically(o.out / "table.md", [&](std::ostream& f) { f << table; });
  std::printf("\n%s\nwrote %s/runs.csv and %s/table.md\n", table.c_str(), o.out.c_str(),
              o.out.c_str());
  return 0;
}

void addBenchCommand(CLI::App& app, BenchExploreOptions& o, BenchAlignOptions& align_options,
                     BenchScavengeOptions& scavenge_options) {
  CLI::App* bench = app.add_subcommand("bench", "Experiments that measure HOBOS");
  bench->require_subcommand(1);
  addBenchAlignCommand(*bench, align_options);
  addBenchScavengeCommand(*bench, scavenge_options);
  CLI::App* cmd = bench->add_subcommand(
      "explore",
      "Paper 000's Table I: missions from random starts for each strategy and team size, "
      "stopped at the stop coverage; writes runs.csv and table.md");
  addWorldOptions(*cmd, o.world, o.world_seed, "A world generator or a world file (.yaml)");
  cmd->add_option("--robots", o.team_sizes, "Team sizes")
      ->delimiter(',')
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--runs", o.runs, "Missions per team size and strategy (seeds 1..runs)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--strategies", o.strategies, "nbv and/or nearest")
      ->delimiter(',')
      ->check(CLI::IsMember({"nbv", "nearest"}))
      ->capture_default_str();
  cmd->add_option("--marking", o.marking, "frustum (the paper's) or visibility")
      ->check(CLI::IsMember({"visibility", "frustum"}))
      ->capture_default_str();
  cmd->add_option("--stop-coverage", o.stop_coverage, "Grid coverage that ends a mission")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  cmd->add_option("--max-time", o.max_time_s, "Time limit of a mission, simulated seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
}

int runBenchExplore(const BenchExploreOptions& o) {
  const sim::World world = loadWorld(o.world, o.world_seed);
  mission::ExploreExperimentConfig config;
  config.team_sizes = o.team_sizes;
  config.runs = o.runs;
  config.strategies.clear();
  for (const std::string& s : o.strategies)
    config.strategies.push_back(s == "nbv" ? explore::ExploreStrategy::kNextBestView
                                           : explore::ExploreStrategy::kNearestFrontier);
  config.mission.stop_coverage = o.stop_coverage;
  config.mission.max_time_s = o.max_time_s;
  config.mission.agent.marking =
      o.marking == "frustum" ? explore::ViewMode::kFrustum : explore::ViewMode::kVisibility;
  config.mission.stop_on_truth = o.marking == "visibility";
  fs::create_directories(o.out);
  std::string csv =
      "strategy,robots,seed,reached,time_s,distance_per_robot_m,grid_coverage,truth_coverage,"
      "nbv_median_s,nbv_max_s,collided,end_reason\n";
  mission::ProgressBar bar = progressBar("bench explore");
  const auto runs = mission::runExploreExperiment(
      world, config,
      [&](const mission::ExploreRunSummary& r, int done, int total) {
        bar.clear();
        std::printf(
            "[%d/%d] %s, %d robot(s), seed %llu: %s at %.1f s, %.1f m per robot, truth "
            "coverage %.3f%s\n",
            done, total, r.strategy.c_str(), r.robots, static_cast<unsigned long long>(r.seed),
            r.end_reason.c_str(), r.time_s, r.distance_m, r.truth_coverage,
            r.collided ? ", a robot collided" : "");
        std::fflush(stdout);
        char line[512];
        std::snprintf(line, sizeof(line), "%s,%d,%llu,%d,%.2f,%.2f,%.4f,%.4f,%.4f,%.4f,%d,\"%s\"\n",
                      r.strategy.c_str(), r.robots, static_cast<unsigned long long>(r.seed),
                      int(r.reached), r.time_s, r.distance_m, r.grid_coverage, r.truth_coverage,
                      r.nbv_median_s, r.nbv_max_s, int(r.collided), r.end_reason.c_str());
        csv += line;
        io::writeFileAtomically(o.out / "runs.csv", [&](std::ostream& f) { f << csv; });
      },
      [&](int running, int missions, double sim_time_s, double coverage) {
        const double within =
            mission::missionFractionDone(sim_time_s, o.max_time_s, coverage, o.stop_coverage);
        bar.update((running + within) / missions,
                   "mission " + std::to_string(running + 1) + "/" + std::to_string(missions) +
                       " | " + coverageStatus(sim_time_s, o.max_time_s, coverage, o.stop_coverage));
      });
  bar.finish(std::to_string(runs.size()) + " missions");
  const std::string table = mission::experimentTableMarkdown(mission::summarizeExperiment(runs));
  io::writeFileAtomically(o.out / "table.md", [&](std::ostream& f) { f << table; });
  std::printf("\n%s\nwrote %s/runs.csv and %s/table.md\n", table.c_str(), o.out.c_str(),
              o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"HOBOS: a fleet of robots that explores, maps and searches a space together."};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet after the command too
  app.add_flag("-q,--quiet", quiet, "No progress bar or progress lines on stderr");
  MapOptions map_options;
  addMapCommand(app, map_options);
  SimOptions sim_options;
  addSimCommand(app, sim_options);
  ExploreOptions explore_options;
  addExploreCommand(app, explore_options);
  ViewOptions view_options;
  addViewCommand(app, view_options);
  FleetOptions fleet_options;
  addFleetCommands(app, fleet_options);
  ScavengeOptions scavenge_options;
  addScavengeCommand(app, scavenge_options);
  BenchExploreOptions bench_explore_options;
  BenchAlignOptions bench_align_options;
  BenchScavengeOptions bench_scavenge_options;
  addBenchCommand(app, bench_explore_options, bench_align_options, bench_scavenge_options);
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("map")) return runMap(map_options);
    if (app.got_subcommand("sim")) return runSim(sim_options);
    if (app.got_subcommand("explore")) return runExplore(explore_options);
    if (app.got_subcommand("view")) return runView(view_options);
    if (app.got_subcommand("sim-server")) return runSimServer(fleet_options);
    if (app.got_subcommand("robot")) return runRobot(fleet_options);
    if (app.got_subcommand("scavenge")) return runScavenge(scavenge_options);
    if (app.got_subcommand("bench")) {
      if (app.get_subcommand("bench")->got_subcommand("scavenge"))
        return runBenchScavenge(bench_scavenge_options);
      if (app.get_subcommand("bench")->got_subcommand("align"))
        return runBenchAlign(bench_align_options);
      return runBenchExplore(bench_explore_options);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "hobos: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hobos: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
