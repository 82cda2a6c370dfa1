#pragma once
// The HOBOS scavenger hunt (HOBOS paper): a fleet of camera robots is given a building's floor
// plan and a list of objects, and is to find the objects and report where they are.
//  - Deployment ("Optimal Deployment"): the plan is split into one region per robot by the
//    Potts model (deploy/deployment.h); each robot takes the region nearest its start (the
//    assignment of least total distance) and covers it by a boustrophedon tour of stops.
//  - Navigation ("Path Planning and Navigation"): D* Lite on the floor plan, infrared sensors
//    for what the plan does not show; people walk through the building.
//  - Object recognition ("Object Recognition"): each object wears labels of its own (a dense
//    procedural texture on its sides and top); a database of views of each object, SIFT keys
//    matched in the robots' camera images, "present" above 10% of a view's keys; the robot
//    estimates the object's position from its pose, the bearing and the keys' scale.
//  - Communication: found objects spread over HOBOSnet (its general info and objects found).
//  - Localization ("Localization"): each robot first drives its tour once, before the hunt,
//    to gather its view map (scavenge_first_run.h); in the hunt it localizes by vision Markov
//    localization on the same images it searches (agent/visual_localizer.h). Or by odometry
//    alone, drifting as configured.
// The mission ends when every object is found, every robot is done, or time is up.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hobos/agent/scavenger_agent.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/io/map_server_file.h"
#include "hobos/mission/distributed_deployment.h"
#include "hobos/mission/scavenge_first_run.h"
#include "hobos/mission/sim_fleet_network.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/net/net_stats.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/odometry.h"
#include "hobos/sim/world.h"

namespace hobos::mission {

enum class ScavengeLocalization : std::uint8_t { kOdometry, kVision };

// Who divides the plan: one computer, as the paper did (deploy::deployAgents), or the robots
// together over HOBOSnet from their starts (distributed_deployment.h), the mission's clock
// starting when they agree.
enum class DeploymentMode : std::uint8_t { kCentralized, kDistributed };

struct ScavengeMissionConfig {
  int robots = 3;
  std::uint64_t seed = 1;  // deployment, people, sensor noise, odometry drift
  double max_time_s = 900.0;
  double control_hz = 20.0;  // odometry, infrared and commands
  double image_hz = 2.0;     // camera images searched for objects
  // The floor plan the robots receive: the world's surface between these heights above the
  // floor, on squares of plan_square_m for deployment and nav_cell_m for D* Lite.
  double plan_square_m = 0.25;
  double nav_cell_m = 0.1;
  double slice_min_m = 0.05, slice_max_m = 1.2;
  // The floor plan the robots receive instead of the world's slice: a map_server map in the
  // world frame (mission/scavenge_floor_plan.h), named in messages by floor_plan_name. The
  // simulator still simulates the world's own geometry.
  std::optional<io::MapServerMap> floor_plan;
  std::string floor_plan_name = "(given)";
  int tour_stride = 8;  // deployment squares between two stops of a tour (2 m)
  int people = 6;       // walking between random points of the free floor
  double people_speed_mps = 0.8;
  double people_update_hz = 5.0;  // how often the people's positions reach the sensors
  sim::ColorCameraConfig camera;  // 640 x 480 here
  double camera_height_m = 0.45;
  double camera_pitch_down_rad = 15.0 * M_PI / 180.0;  // the objects stand on the floor
  // The object database: views of each object from around it at this distance.
  int catalog_views = 8;
  double catalog_view_distance_m = 1.2;
  // The strongest keys of each view kept (0: all). A label seen at 1.2 m shows 340-780 keys;
  // matching all of them against a 640 x 480 scene took most of each image's time.
  int catalog_max_keys = 200;
  sim::DiffDriveConfig robot;
  sim::OdometryConfig odometry;
  agent::ScavengerAgentConfig agent;
  ScavengeLocalization localization = ScavengeLocalization::kVision;
  FirstRunConfig first_run;                // with vision: the run that gathers the view maps
  agent::VisualLocalizerConfig localizer;  // its HMM with a jump probability of 0.01 (not Eq. 3)
  // With vision: more HMMs beside each robot's own, fed the same observations but open loop
  // (they give no fixes), each with the first run's neighbours plus the links by recorded
  // pose given here (vision::linkedByPose; 0 m: the paper's neighbours alone). Each is judged
  // as the robot's own (ScavengerRun::hmm_right_by_neighbours): neighbour settings compared on
  // one hunt's images.
  struct HmmNeighbours {
    double within_m = 0.0;
    double within_rad = M_PI;
  };
  std::vector<HmmNeighbours> compare_hmm_neighbours;
  deploy::DeploymentConfig deployment;
  DeploymentMode deployment_mode = DeploymentMode::kCentralized;
  DistributedDeploymentConfig distributed_deployment;  // kDistributed (its potts: deployment's)
  SimFleetNetworkConfig network;  // radio, link model, protocol (robots and seed set here)
  double state_period_s = 5.0;    // general info to the fleet (HOBOS paper, "State Update")

  ScavengeMissionConfig();
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// The first report of an object by some robot.
struct ObjectReport {
  std::string name;
  bool found = false;
  int robot = -1;
  double time_s = -1.0;
  Vec3d estimated_world = Vec3d::Zero(), true_world = Vec3d::Zero();
  double error_m = 0.0;  // horizontal distance between them
};

// One hunt image's vision localization beside the truth (a robot's localization.csv).
struct LocalizationRecord {
  double time_s = 0.0;
  // The right location: that of the map view nearest the true camera pose, by |dp| + 0.5 m per
  // radian between the optical axes.
  int right_location = -1;
  int hmm_location = -1, naive_location = -1;
  // ... and whether they show the same place: their nearest view within 0.5 of the right
  // location's by that cost (a place the tour passed twice has two locations).
  bool hmm_same_place = false, naive_same_place = false;
  double hmm_probability = 0.0;  // the HMM location's posterior
  bool fixed = false;            // a fix was accepted
  int rays = 0, outliers = 0;
  sim::Pose2d fix{};    // the fix, when there was one
  sim::Pose2d truth{};  // the robot's true pose
  std::string why_not;  // no fix: why
};

// A localization log's images, and those whose HMM location (naive best-view location) is the
// right one or shows the same place, and those that gave a fix.
struct LocalizationCounts {
  std::size_t images = 0, hmm_right = 0, naive_right = 0, hmm_same_place = 0, naive_same_place = 0,
              fixes = 0;
};
[[nodiscard]] LocalizationCounts countLocalization(const std::vector<LocalizationRecord>& log);

struct ScavengerRun {
  std::string name;
  sim::Pose2d start;
  int region = -1, region_squares = 0;
  std::vector<Eigen::Vector2d> tour_world;
  std::vector<agent::StopRecord> stops_done;  // the tour's stops it was done with, in order
  std::size_t replans = 0, cells_sensed = 0;
  std::size_t images = 0;
  agent::ScavengerAgent::ImageTimes image_times;  // wall time: SIFT, localization, recognition
  double distance_m = 0.0;
  std::size_t bumps = 0;  // times the robot touched geometry (then backed off and replanned)
  std::string done_reason;
  std::vector<agent::ObjectSighting> sightings;  // what this robot recognized itself
  std::size_t objects_known = 0;                 // by itself and from the fleet, at the end
  std::vector<StampedPose> true_trajectory, estimated_trajectory, odometry_trajectory;
  TrajectoryError localization;           // the robot's pose (as it localizes) against the truth
  TrajectoryError odometry_localization;  // its odometry alone against the truth
  // Vision localization: the first run and the view map it gave, then the hunt's images.
  double first_run_s = 0.0, first_run_distance_m = 0.0;
  std::size_t first_run_bumps = 0;
  std::size_t map_views = 0, map_locations = 0;
  std::vector<LocalizationRecord> localization_log;  // per hunt image
  std::size_t fixes_refused = 0;                     // images whose every view was an outlier
  std::vector<std::size_t> hmm_right_by_neighbours;  // per config.compare_hmm_neighbours
  net::NetStats network;
};

struct ScavengeMissionResult {
  std::string world;
  std::vector<ScavengerRun> robots;
  std::vector<ObjectReport> objects;  // in the world's order
  double all_found_s = -1.0;
  std::string end_reason;
  double sim_time_s = 0.0, wall_time_s = 0.0;
  deploy::FloorPlan floor_plan;  // the deployment squares
  deploy::Partition regions;     // after the Potts model
  deploy::PartitionMetrics deployment;
  // kDistributed: the simulated time the robots took to agree (the mission starts then), the
  // frames and bytes their radios sent, and whether they agreed (else: the fleet's partition).
  double deployment_time_s = 0.0;
  std::uint64_t deployment_frames = 0, deployment_bytes = 0;
  // Distributed: the piece transfers the robots' offers made, and the squares they carried.
  std::int64_t deployment_piece_transfers = 0, deployment_squares_carried = 0;
  bool deployment_agreed = true;
  double plan_origin_x_m = 0.0, plan_origin_y_m = 0.0;
  int people = 0;
};

// Progress: when the first runs start and after each robot's, then every simulated second of
// the hunt and at each object found.
enum class ScavengePhase : std::uint8_t { kFirstRun, kHunt };
struct ScavengeProgressInfo {
  ScavengePhase phase = ScavengePhase::kHunt;
  double sim_time_s = 0.0;  // of the hunt, or of the first run just finished (0: none yet)
  int first_runs_done = 0, robots = 0;
  int objects_found = 0, objects = 0;
};
using ScavengeProgress = std::function<void(const ScavengeProgressInfo&)>;

// Throws InputError when the world or config does not allow the mission (no objects, too few
// robot starts, a start in collision, an invalid config, a floor plan that does not fit:
// scavengeFloorPlan in mission/scavenge_floor_plan.h).
[[nodiscard]] ScavengeMissionResult runScavengeMission(const sim::World& world,
                                                       const ScavengeMissionConfig& config,
                                                       const ScavengeProgress& progress = {});

}  // namespace hobos::mission
