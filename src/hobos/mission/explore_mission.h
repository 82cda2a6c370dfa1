#pragma once
// The exploration mission of paper 000, Section V-C: N robots explore the world's box
// together, each running its own ExplorerAgent on what its sensors and odometry give it and
// what the others send over HOBOSnet (the HOBOS paper's delay-tolerant protocol, carried by a
// simulated radio on the simulation clock: ideal links, or the simulator's link model with
// range, walls, bandwidth, latency and loss), until the team's grid
// coverage reaches the stop level (paper: 90%) or a time limit. Coverage is measured two
// ways: as the grids count it (the paper's metric: explored cells of the box), and against
// ground truth (the part of the box's observable cells, those not inside solid objects,
// that some camera really saw, marked with the true poses).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/agent/explorer_agent.h"
#include "hobos/agent/fleet_link.h"
#include "hobos/core/mesh.h"
#include "hobos/mission/patch_traffic.h"
#include "hobos/mission/sim_fleet_network.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/net/net_config.h"
#include "hobos/net/net_stats.h"
#include "hobos/net/transport/radio_transport.h"
#include "hobos/sim/depth_camera.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/odometry.h"
#include "hobos/sim/radio.h"
#include "hobos/sim/world.h"

namespace hobos::mission {

struct ExploreMissionConfig {
  int robots = 3;
  agent::ExplorerAgentConfig agent;
  double depth_hz = 5.0;     // paper: depth at 5 Hz
  double control_hz = 20.0;  // paper: control at 20 Hz
  double stop_coverage = 0.9;
  // Which coverage ends the mission: the grids' (the paper's) or the ground truth's (for the
  // visibility marking, whose grids never count the inside of solid objects).
  bool stop_on_truth = false;
  double max_time_s = 900.0;
  // Starts: the world's (first `robots` of them), or random free poses in the box.
  bool random_starts = false;
  std::uint64_t seed = 1;
  bool map_with_true_poses = false;
  sim::DepthCameraConfig camera;
  sim::DiffDriveConfig robot;
  sim::OdometryConfig odometry;
  double coverage_period_s = 1.0;
  RadioMode radio = RadioMode::kIdeal;
  sim::RadioConfig radio_model;  // kRange: the link budget (defaults: sim/radio.h)
  // Every robot's HOBOSnet node (fleet_robots is set to the mission's robots; kIdeal lifts
  // the tick budget, the links having no bandwidth limit).
  net::NetConfig net;
  net::RadioTransportConfig radio_transport;  // broadcast bandwidth: kRange's slowest rate
  double antenna_height_m = 0.5;              // above the floor
  // The HOBOS paper's state update: each robot's general info to the fleet this often. It
  // also starts the discovery that finds robots again after a partition.
  double state_period_s = 5.0;
  // Also encodes, at each patch update sent, the whole patch (since generation 0), to compare
  // the delta updates with sending whole patches (ExploreMissionResult::patches).
  bool measure_whole_patches = false;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// One robot's traffic over HOBOSnet (kIdeal and kRange).
struct NetworkRun {
  net::NetStats node;                // the protocol's counters
  net::RadioTrafficStats radio;      // its radio's (frames on the air, lost, airtime)
  agent::FleetLinkStats link;        // the agent's messages, by kind
  std::size_t versions_waiting = 0;  // patch versions received early, at the end
};

struct CoverageSample {
  double time_s = 0.0;
  double grid = 0.0;   // explored cells of the box, union of the robots' grids
  double truth = 0.0;  // observable cells seen, against ground truth
};

// One robot at a coverage sample (ExploreMissionConfig::coverage_period_s).
struct RobotSample {
  double time_s = 0.0;
  double grid = 0.0;  // explored cells of the box in its own grid (what it saw and received)
  // Its HOBOSnet traffic so far (0 for RadioMode::kInProcess).
  std::uint64_t bytes_sent = 0, bytes_received = 0;
};

// A next-best view a robot chose: where it intended to go (paper 000, Section IV-D).
struct PlannedView {
  double time_s = 0.0;
  Vec3d position_world = Vec3d::Zero();
  double yaw_rad = 0.0;
  double score = 0.0;  // J
};

struct ExplorerRun {
  std::string name;
  sim::Pose2d start;
  double distance_m = 0.0;  // true path length driven
  std::vector<StampedPose> true_trajectory, estimated_trajectory;
  // With the agent's align_patches: Algorithm 1's records, and the pose of each depth frame
  // corrected by them (paper 000, Fig. 4).
  std::vector<align::AlignmentRecord> alignments;
  std::vector<StampedPose> corrected_trajectory;
  // The pose the robot planned with at each step: odometry, or odometry corrected as it went
  // (the agent's plan_with_corrected_pose).
  std::vector<StampedPose> planning_trajectory;
  std::vector<double> nbv_times_s;  // wall time of each next-best-view computation
  std::vector<PlannedView> planned_views;
  std::vector<RobotSample> samples;  // at the mission's coverage samples
  int views_planned = 0, views_failed = 0;
  bool collided = false;
  std::string done_reason;  // empty while exploring
  std::size_t dropped_messages = 0;
  std::optional<NetworkRun> network;  // none for RadioMode::kInProcess
  TriangleMesh mesh;                  // its whole map (private and public patches), world frame
};

struct ExploreMissionResult {
  std::string world;
  std::string strategy;
  std::vector<ExplorerRun> robots;
  std::vector<CoverageSample> coverage;
  double stop_time_s = -1.0;  // when the grid coverage reached the stop level (-1: never)
  std::string end_reason;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::size_t box_cells = 0, observable_cells = 0;
  std::size_t messages[4] = {0, 0, 0, 0};  // by agent::MessageKind
  std::size_t message_bytes = 0;
  RadioMode radio = RadioMode::kIdeal;
  PatchTraffic patches;
  // kRange: the links over the mission, sampled at each radio update (RadioConfig::update_hz).
  double links_up_fraction = 1.0;     // mean share of robot pairs whose link is up
  double partitioned_fraction = 0.0;  // share of the samples in which some robots could not
                                      // reach each other even through others
  int max_partitions = 1;             // the most groups the fleet was cut into
  TriangleMesh merged_mesh;           // every robot's private patches, coloured by robot
  // The frontier at the end: centres of the border cells of the union of the robots' grids.
  std::vector<Vec3d> frontier_world;
  double grid_cell_m = 0.0;
  MapAccuracy merged_map;             // its vertices against the world's surface
};

using ExploreProgress = std::function<void(double sim_time_s, double grid_coverage)>;

// Watches the mission as it goes: called once before the first step and then at each coverage
// sample, on the mission's thread, with the result so far. It holds the robots' names, the
// coverage samples, each robot's samples and its true and estimated trajectories; the maps,
// planned views, alignments, network totals and end fields are filled only at the end. An
// observer that takes long slows the mission: it should copy what it needs and return.
using ExploreObserver = std::function<void(const ExploreMissionResult& so_far)>;

// Throws InputError when the world or config does not allow the mission (a box that does
// not contain the robots, a start in collision, too few starts).
[[nodiscard]] ExploreMissionResult runExploreMission(const sim::World& world,
                                                     const ExploreMissionConfig& config,
                                                     const ExploreProgress& progress = {},
                                                     const ExploreObserver& observer = {});

}  // namespace hobos::mission
