#include "hobos/mission/scavenge_mission.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>

#include "hobos/core/error.h"
#include "hobos/deploy/coverage_tour.h"
#include "hobos/io/world_file.h"
#include "hobos/mission/scavenge_floor_plan.h"
#include "hobos/sim/moving_people.h"
#include "hobos/sim/occupancy_slice.h"
#include "hobos/sim/procedural_texture.h"
#include "hobos/sim/proximity_sensors.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/sim_clock.h"
#include "hobos/vision/grey_image.h"

namespace hobos::mission {

namespace {

vision::GreyImage greyOf(const sim::ColorImage& image) {
  return vision::greyFromRgb(image.width_px, image.height_px, image.rgb);
}

// The camera on the robot: at height_m, looking forward and pitched down (camera frame: z
// forward, y down; a positive pitch turns z towards the floor).
Transform robotCamera(double height_m, double pitch_down_rad) {
  return robotFromCamera(height_m) * Eigen::AngleAxisd(-pitch_down_rad, Vec3d::UnitX());
}

// The camera of a robot standing at (x, y) on the floor, facing `yaw`.
Transform cameraAt(double x, double y, double yaw, double floor_z, const ScavengeMissionConfig& c) {
  return sim::toTransform({x, y, yaw}, floor_z) *
         robotCamera(c.camera_height_m, c.camera_pitch_down_rad);
}

// A product label for object k: kLabelTextureM metres of the simulator's procedural texture
// (from a seed of its own) on each face, so that every object looks different and its small
// spots show many more keys than the walls' large ones.
constexpr float kLabelTextureM = 2.5f;
sim::ColorImage labelImage(std::size_t k, int size_px) {
  const sim::ProceduralTexture texture(9001 + 7919 * k);
  sim::ColorImage image(size_px, size_px);
  const float scale = kLabelTextureM / float(size_px);
  for (int v = 0; v < size_px; ++v)
    for (int u = 0; u < size_px; ++u) {
      const Vec3f albedo = texture.albedo(Vec3f(u * scale, v * scale, 0.0f), 3, scale);
      for (int c = 0; c < 3; ++c)
        image.at(u, v)[c] = std::uint8_t(std::clamp(albedo(c) * 255.0f, 0.0f, 255.0f));
    }
  return image;
}

// Labels on the four sides and the top of every object, 3 mm off its faces, added to `mesh`
// as surfaces of their own and shown by `images`.
void labelObjects(const sim::World& world, sim::WorldMesh* mesh, sim::SurfaceImages* images) {
  constexpr double kOff = 0.003;
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    const sim::ObjectToFind& o = world.objects[k];
    const Eigen::Matrix3d R = Eigen::AngleAxisd(o.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
    const Vec3d half = 0.5 * o.size_m;
    const Vec3d up = Vec3d::UnitZ();
    for (int side = 0; side < 4; ++side) {
      const int axis = side % 2;  // 0: x faces, 1: y faces
      const double sign = side < 2 ? 1.0 : -1.0;
      const Vec3d normal = sign * R.col(axis);
      const Vec3d right = (-normal).cross(up);  // as a viewer facing the label sees it
      const double width = 2.0 * half(1 - axis), height = 2.0 * half.z();
      sim::TexturedQuad quad;
      quad.corner_world =
          o.position_world + (half(axis) + kOff) * normal - 0.5 * width * right + 0.5 * height * up;
      quad.u_axis_world = width * right;
      quad.v_axis_world = -height * up;
      quad.image = labelImage(k * 5 + std::size_t(side), 256);
      images->place(std::move(quad), o.name + ":label" + std::to_string(side), mesh);
    }
    sim::TexturedQuad top;
    top.corner_world =
        o.position_world + (half.z() + kOff) * up - half.x() * R.col(0) + half.y() * R.col(1);
    top.u_axis_world = 2.0 * half.x() * R.col(0);
    top.v_axis_world = -2.0 * half.y() * R.col(1);
    top.image = labelImage(k * 5 + 4, 256);
    images->place(std::move(top), o.name + ":top", mesh);
  }
}

// The object database (HOBOS paper: "imaging the objects of interest from multiple
// viewpoints"): each object alone (its own surface, so its own texture), seen by the robots'
// camera from `views` directions around it at `distance_m`. Keys off the object (its outline
// against the empty background) are dropped: they would not match in a real scene.
agent::ObjectCatalog buildCatalog(const sim::World& world, const sim::WorldMesh& seen,
                                  const sim::SurfaceImages& labels,
                                  const ScavengeMissionConfig& config, double floor_z) {
  agent::ObjectCatalog catalog;
  const sim::ColorCamera camera(config.camera);
  const auto first_object_surface = std::uint32_t(world.mesh.surface_names.size());
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    const sim::ObjectToFind& object = world.objects[k];
    sim::WorldMesh alone = seen;
    alone.triangles.clear();
    alone.surface_ids.clear();
    for (std::size_t t = 0; t < seen.triangles.size(); ++t)
      if (const std::string& surface = seen.surface_names[seen.surface_ids[t]];
          seen.surface_ids[t] == first_object_surface + k ||
          surface.starts_with(object.name + ":")) {
        alone.triangles.push_back(seen.triangles[t]);
        alone.surface_ids.push_back(seen.surface_ids[t]);
      }
    const sim::RayCaster caster(alone);
    for (int v = 0; v < config.catalog_views; ++v) {
      const double a = 2.0 * M_PI * v / config.catalog_views;
      const double x = object.position_world.x() + config.catalog_view_distance_m * std::cos(a);
      const double y = object.position_world.y() + config.catalog_view_distance_m * std::sin(a);
      const sim::ColorImage image =
          camera.render(caster, labels, cameraAt(x, y, a + M_PI, floor_z, config));
      const vision::ImageFeatures all =
          vision::extractSiftFeatures(greyOf(image), config.agent.sift);
      vision::ImageFeatures on_object;
      const auto background = [&](double u, double w) {
        const int iu = int(std::lround(u)), iv = int(std::lround(w));
        if (iu < 0 || iv < 0 || iu >= image.width_px || iv >= image.height_px) return true;
        const std::uint8_t* p = image.at(iu, iv);
        return p[0] == 0 && p[1] == 0 && p[2] == 0;
      };
      for (std::size_t i = 0; i < all.size(); ++i) {
        const vision::SiftKeypoint& key = all.keypoints[i];
        const double r = std::max(2.0, 0.5 * key.size_px);
        bool inside = true;
        for (int s = 0; s < 8 && inside; ++s)
          inside = !background(key.u_px + r * std::cos(s * M_PI / 4),
                               key.v_px + r * std::sin(s * M_PI / 4));
        if (!inside) continue;
        on_object.keypoints.push_back(key);
        const auto d = all.descriptor(i);
        on_object.descriptors.insert(on_object.descriptors.end(), d.begin(), d.end());
      }
      on_object = vision::strongestKeypoints(on_object, config.catalog_max_keys);
      if (on_object.empty()) continue;  // seen edge-on or too small: no view
      catalog.database.addView(
          object.name, object.name + "@" + std::to_string(v * 360 / config.catalog_views) + "deg",
          std::move(on_object));
      catalog.view_distance_m.push_back(config.catalog_view_distance_m);
    }
    if (std::find(catalog.database.objects().begin(), catalog.database.objects().end(),
                  object.name) == catalog.database.objects().end())
      throw InputError("object '" + object.name +
                       "' shows no SIFT keys from any view: it cannot be recognized");
  }
  return catalog;
}

// Regions to robots: the assignment of least total distance from each robot's start to its
// region's centre (all permutations: at most 8 robots in the paper's range, 9! beyond).
std::vector<int> assignRegions(const deploy::FloorPlan& plan, const deploy::Partition& regions,
                               const std::vector<Eigen::Vector2d>& starts, double square_m,
                               double origin_x, double origin_y) {
  const int n = int(starts.size());
  std::vector<Eigen::Vector2d> centre(std::size_t(n), Eigen::Vector2d::Zero());
  std::vector<int> count(std::size_t(n), 0);
  for (int s = 0; s < plan.size(); ++s) {
    const int r = regions.label[std::size_t(s)];
    if (r < 0) continue;
    centre[std::size_t(r)] += Eigen::Vector2d(origin_x + (plan.xOf(s) + 0.5) * square_m,
                                              origin_y + (plan.yOf(s) + 0.5) * square_m);
    ++count[std::size_t(r)];
  }
  for (int r = 0; r < n; ++r) centre[std::size_t(r)] /= std::max(1, count[std::size_t(r)]);
  std::vector<int> order(static_cast<std::size_t>(n));
  std::vector<int> best;
  std::iota(order.begin(), order.end(), 0);
  double best_cost = std::numeric_limits<double>::infinity();
  do {
    double cost = 0.0;
    for (int i = 0; i < n; ++i)
      cost += (starts[std::size_t(i)] - centre[std::size_t(order[std::size_t(i)])]).norm();
    if (cost < best_cost) {
      best_cost = cost;
      best = order;
    }
  } while (n <= 9 && std::next_permutation(order.begin(), order.end()));
  return best.empty() ? order : best;
}

// People walking between random free points of the plan (three each, there and back).
std::vector<sim::Walker> makePeople(const sim::OccupancySlice& nav,
                                    const ScavengeMissionConfig& config, double floor_z) {
  std::mt19937_64 rng(config.seed * 104729 + 17);
  std::vector<int> free_cells;
  for (int y = 2; y + 2 < nav.height; ++y)
    for (int x = 2; x + 2 < nav.width; ++x) {
      bool clear = true;  // 0.3 m from anything on the plan
      const int r = int(std::ceil(0.3 / nav.cell_m));
      for (int dy = -r; dy <= r && clear; ++dy)
        for (int dx = -r; dx <= r && clear; ++dx) clear = !nav.isBlocked(x + dx, y + dy);
      if (clear) free_cells.push_back(y * nav.width + x);
    }
  std::vector<sim::Walker> people;
  if (free_cells.empty()) return people;
  std::uniform_int_distribution<std::size_t> pick(0, free_cells.size() - 1);
  for (int p = 0; p < config.people; ++p) {
    sim::Walker w;
    w.name = "person" + std::to_string(p);
    w.speed_mps = config.people_speed_mps;
    w.floor_z_m = floor_z;
    for (int k = 0; k < 3; ++k) {
      const int c = free_cells[pick(rng)];
      w.waypoints_world.push_back(nav.center(c % nav.width, c / nav.width));
    }
    people.push_back(std::move(w));
  }
  return people;
}

// The cost of each location for an image: that of its map view nearest the true camera pose,
// by |dp| + 0.5 m per radian between the optical axes (the pose judge of docs/benchmarks.md).
// The right location is the cheapest. A location within kSamePlaceCost of it shows the same
// place: a tour that passes a spot twice gives it two locations.
constexpr double kSamePlaceCost = 0.5;

std::vector<double> locationCosts(const vision::ViewMap& map, const Transform& T_world_camera) {
  std::vector<double> costs(std::size_t(map.locationCount()),
                            std::numeric_limits<double>::infinity());
  for (int v = 0; v < map.viewCount(); ++v) {
    const Transform& T = *map.view(v).T_world_camera;
    const double angle =
        std::acos(std::clamp(T.linear().col(2).dot(T_world_camera.linear().col(2)), -1.0, 1.0));
    double& cost = costs[std::size_t(map.locationOf(v))];
    cost = std::min(cost, (T.translation() - T_world_camera.translation()).norm() + 0.5 * angle);
  }
  return costs;
}

// Judges the robot's HMM and naive match, and steps the open-loop HMMs compared with its own.
void judgeLocalization(const vision::ViewMap& map, const agent::LocalizationStep& step,
                       double time_s, const sim::Pose2d& truth, const Transform& T_world_camera,
                       std::vector<vision::MarkovLocalizer>& compared_hmms, ScavengerRun& run) {
  const std::vector<double> costs = locationCosts(map, T_world_camera);
  if (costs.empty()) return;
  const auto right = int(std::min_element(costs.begin(), costs.end()) - costs.begin());
  for (std::size_t k = 0; k < compared_hmms.size(); ++k)
    run.hmm_right_by_neighbours[k] +=
        compared_hmms[k].update(step.location_matches).location == right;
  auto samePlace = [&](int location) {
    return location >= 0 && location < int(costs.size()) &&
           costs[std::size_t(location)] <= costs[std::size_t(right)] + kSamePlaceCost;
  };
  run.localization_log.push_back({time_s, right, step.location.location, step.naive_location,
                                  samePlace(step.location.location), samePlace(step.naive_location),
                                  step.location.probability, step.fixed, step.rays, step.outliers,
                                  step.fix, truth, step.why_not});
}

}  // namespace

LocalizationCounts countLocalization(const std::vector<LocalizationRecord>& log) {
  LocalizationCounts c;
  c.images = log.size();
  for (const LocalizationRecord& r : log) {
    c.hmm_right += r.hmm_location == r.right_location;
    c.naive_right += r.naive_location == r.right_location;
    c.hmm_same_place += r.hmm_same_place;
    c.naive_same_place += r.naive_same_place;
    c.fixes += r.fixed;
  }
  return c;
}

ScavengeMissionConfig::ScavengeMissionConfig() {
  camera.width_px = 640;
  camera.height_px = 480;
  agent.navigation.tracker.reference_speed_mps = 0.3;  // the ER1 is slower than a Pioneer
  agent.navigation.tracker.max_speed_mps = 0.3;
  // The hunt's tour leaves the first run's order, where Eq. (3) alone leaves the HMM behind
  // for minutes (benchmarks.md, "The HMM's jump probability in the hunt").
  localizer.hmm.jump_probability = 0.01;
}

bool ScavengeMissionConfig::isValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  std::string inner;
  if (robots < 1 || robots > 64) return fail("1..64 robots");
  if (!(max_time_s > 0.0)) return fail("max_time_s must be > 0");
  if (!(control_hz > 0.0) || !(image_hz > 0.0) || image_hz > control_hz ||
      !(people_update_hz > 0.0))
    return fail("rates: 0 < image_hz <= control_hz, people_update_hz > 0");
  if (!(plan_square_m > 0.0) || !(nav_cell_m > 0.0)) return fail("plan and nav cells must be > 0");
  if (!(slice_min_m < slice_max_m)) return fail("slice_min_m < slice_max_m");
  if (tour_stride < 1) return fail("tour_stride must be >= 1");
  if (people < 0) return fail("people must be >= 0");
  if (catalog_views < 1 || !(catalog_view_distance_m > 0.0) || catalog_max_keys < 0)
    return fail("catalog views, distance and keys");
  if (!camera.isValid(&inner)) return fail("camera: " + inner);
  if (!robot.isValid(&inner)) return fail("robot: " + inner);
  if (!odometry.isValid(&inner)) return fail("odometry: " + inner);
  if (!agent.isValid(&inner)) return fail("agent: " + inner);
  if (!first_run.isValid(&inner)) return fail(inner);
  if (!localizer.isValid(&inner)) return fail("localizer: " + inner);
  for (const HmmNeighbours& n : compare_hmm_neighbours)
    if (!(n.within_m >= 0.0) || !(n.within_rad >= 0.0 && n.within_rad <= M_PI))
      return fail("compare_hmm_neighbours: within_m >= 0 and within_rad in [0, pi]");
  if (!deployment.isValid(&inner)) return fail("deployment: " + inner);
  if (deployment_mode == DeploymentMode::kDistributed && !distributed_deployment.isValid(&inner))
    return fail("distributed deployment: " + inner);
  if (network.radio == RadioMode::kInProcess) return fail("radio: ideal or range");
  if (!network.net.isValid(&inner)) return fail(inner);
  if (!(state_period_s > 0.0)) return fail("state_period_s must be > 0");
  return true;
}

ScavengeMissionResult runScavengeMission(const sim::World& world,
                                         const ScavengeMissionConfig& config,
                                         const ScavengeProgress& progress) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("invalid scavenger mission: " + error);
  if (world.objects.empty()) throw InputError("world '" + world.name + "' has no objects to find");
  if (world.explore_box.empty())
    throw InputError("world '" + world.name + "' has no box (its floor plan's extent)");
  if (int(world.robot_starts.size()) < config.robots)
    throw InputError("world '" + world.name + "' has " + std::to_string(world.robot_starts.size()) +
                     " robot starts, " + std::to_string(config.robots) + " robots asked for");
  const auto wall_start = std::chrono::steady_clock::now();
  sim::WorldMesh seen = sim::meshWithObjects(world);
  sim::SurfaceImages labels;
  labelObjects(world, &seen, &labels);
  const sim::RayCaster caster(seen);
  const double floor_z = world.robot_starts.front().position_world.z();
  Aabb slice_box = world.explore_box;
  slice_box.min.z() = floor_z;
  ScavengeMissionResult result;
  result.world = world.name;

  // The floor plan the robots receive (the building without the objects and people, or the
  // plan given): deployment squares and D* Lite's grid.
  const ScavengeFloorPlan floor_plan = scavengeFloorPlan(world, slice_box, config);
  const deploy::FloorPlan& plan = floor_plan.squares;
  deploy::DeploymentConfig deployment = config.deployment;
  deployment.seed = config.seed;
  deploy::Deployment d;
  if (config.deployment_mode == DeploymentMode::kDistributed) {
    // The robots, standing at their starts, divide the plan among themselves over HOBOSnet.
    std::vector<Transform> T_world_start;
    for (int i = 0; i < config.robots; ++i) {
      const sim::RobotStart& s = world.robot_starts[std::size_t(i)];
      T_world_start.push_back(Eigen::Translation3d(s.position_world) *
                              Eigen::AngleAxisd(s.yaw_rad, Vec3d::UnitZ()));
    }
    DistributedDeploymentConfig distributed = config.distributed_deployment;
    distributed.potts.potts = deployment.potts;
    const DistributedDeploymentResult dd = runDistributedDeployment(
        plan, config.robots, deployment, distributed, config.network, T_world_start, &caster);
    d = dd.start;
    d.equalized = dd.partition;
    result.deployment_time_s = dd.sim_time_s;
    result.deployment_frames = dd.frames_sent;
    result.deployment_bytes = dd.bytes_sent;
    result.deployment_agreed = dd.agreed;
    for (const deploy::DistributedPottsStats& s : dd.robots) {
      result.deployment_piece_transfers += s.piece_transfers;
      result.deployment_squares_carried += s.squares_carried;
    }
  } else {
    d = deploy::deployAgents(plan, config.robots, deployment);
  }
  result.floor_plan = d.region;
  result.regions = d.equalized;
  result.deployment = deploy::measurePartition(d.region, d.equalized);
  result.plan_origin_x_m = floor_plan.squares_origin_x_m;
  result.plan_origin_y_m = floor_plan.squares_origin_y_m;
  const plan::GridMap& nav = floor_plan.nav;
  // The people walk the real building, whatever plan the robots have.
  const sim::OccupancySlice nav_slice = sim::occupancySlice(
      world.mesh, slice_box, config.nav_cell_m, config.slice_min_m, config.slice_max_m);

  const auto catalog = std::make_shared<const agent::ObjectCatalog>(
      buildCatalog(world, seen, labels, config, floor_z));
  std::vector<Eigen::Vector2d> start_xy;
  for (int i = 0; i < config.robots; ++i)
    start_xy.push_back(world.robot_starts[std::size_t(i)].position_world.head<2>());
  const std::vector<int> region_of =
      assignRegions(d.region, d.equalized, start_xy, config.plan_square_m,
                    floor_plan.squares_origin_x_m, floor_plan.squares_origin_y_m);

  const Transform T_robot_camera =
      robotCamera(config.camera_height_m, config.camera_pitch_down_rad);
  const sim::ColorCamera camera(config.camera);
  const std::vector<int> areas = d.equalized.areas();
  std::vector<sim::DiffDriveConfig> bodies;
  for (int i = 0; i < config.robots; ++i) {
    const sim::RobotStart& s = world.robot_starts[std::size_t(i)];
    if (const std::string problem =
            io::robotStartProblem(caster, seen, s, config.robot.footprint_radius_m);
        !problem.empty())
      throw InputError(problem);
    ScavengerRun run;
    run.name = s.name.empty() ? "robot" + std::to_string(i) : s.name;
    run.start = {s.position_world.x(), s.position_world.y(), s.yaw_rad};
    run.region = region_of[std::size_t(i)];
    run.region_squares = areas[std::size_t(run.region)];
    for (const int stop :
         deploy::coverageTour(d.region, d.equalized, run.region, config.tour_stride))
      run.tour_world.push_back(floor_plan.squareCenter(d.region.xOf(stop), d.region.yOf(stop)));
    sim::DiffDriveConfig body = config.robot;
    body.floor_z_m = s.position_world.z();
    bodies.push_back(body);
    result.robots.push_back(std::move(run));
  }

  // The first run, each robot on its own (the robots do not see each other), through the
  // building without people and objects.
  const bool by_vision = config.localization == ScavengeLocalization::kVision;
  std::vector<FirstRun> first_runs(std::size_t(config.robots));
  if (by_vision) {
    const sim::RayCaster building(world.mesh);
    FirstRunConfig first_run = config.first_run;  // the hunt's control rate and keys
    first_run.control_hz = config.control_hz;
    first_run.sift = config.agent.sift;
    std::mutex progress_mutex;
    int first_runs_done = 0;
    if (progress)  // the first runs start (a progress bar times them from here)
      progress({ScavengePhase::kFirstRun, 0.0, 0, config.robots, 0, int(world.objects.size())});
    tbb::parallel_for(std::size_t{0}, first_runs.size(), [&](std::size_t i) {
      ScavengerRun& run = result.robots[i];
      first_runs[i] = driveFirstRun(building, nav, run.tour_world, run.start, bodies[i],
                                    config.agent.navigation, camera, T_robot_camera, first_run,
                                    config.seed * 7717 + i);
      run.first_run_s = first_runs[i].time_s;
      run.first_run_distance_m = first_runs[i].distance_m;
      run.first_run_bumps = first_runs[i].bumps;
      run.map_views = std::size_t(first_runs[i].map->viewCount());
      run.map_locations = std::size_t(first_runs[i].map->locationCount());
      const std::lock_guard lock(progress_mutex);
      ++first_runs_done;
      if (progress)
        progress({ScavengePhase::kFirstRun, run.first_run_s, first_runs_done, config.robots, 0,
                  int(world.objects.size())});
    });
  }

  struct Robot {
    sim::DiffDriveRobot body;
    sim::DriftingOdometry odometry;
    std::vector<sim::ProximitySensor> infrared;
    std::unique_ptr<agent::ScavengerAgent> agent;
    std::vector<vision::MarkovLocalizer> compared_hmms;  // config.compare_hmm_neighbours
  };
  std::vector<Robot> robots;
  for (int i = 0; i < config.robots; ++i) {
    const ScavengerRun& run = result.robots[std::size_t(i)];
    std::vector<sim::ProximitySensor> infrared;
    for (sim::ProximitySensorConfig c : sim::hobosInfraredPair()) {
      c.seed = config.seed * 31 + std::uint64_t(i) * 2 + infrared.size();
      infrared.emplace_back(c);
    }
    std::unique_ptr<agent::VisualLocalizer> localizer;
    std::vector<vision::MarkovLocalizer> compared_hmms;
    if (by_vision) {
      const auto& map = first_runs[std::size_t(i)].map;
      localizer = std::make_unique<agent::VisualLocalizer>(map, T_robot_camera, camera.intrinsics(),
                                                           config.localizer);
      for (const ScavengeMissionConfig::HmmNeighbours& n : config.compare_hmm_neighbours)
        compared_hmms.emplace_back(
            vision::linkedByPose(*map, n.within_m, n.within_rad).transitionMatrix(),
            config.localizer.hmm);
      result.robots[std::size_t(i)].hmm_right_by_neighbours.assign(compared_hmms.size(), 0);
    }
    robots.push_back(Robot{
        sim::DiffDriveRobot(bodies[std::size_t(i)], run.start),
        sim::DriftingOdometry(config.odometry, config.seed * 1000 + std::uint64_t(i), run.start),
        std::move(infrared),
        std::make_unique<agent::ScavengerAgent>(RobotId(i), nav, run.tour_world, catalog,
                                                T_robot_camera, config.agent, std::move(localizer)),
        std::move(compared_hmms)});
  }
  for (const sim::ObjectToFind& o : world.objects) {
    ObjectReport report;
    report.name = o.name;
    report.true_world = o.position_world;
    result.objects.push_back(report);
  }

  // People: walking through the building, seen by the cameras and the infrared sensors.
  const std::vector<sim::Walker> people = makePeople(nav_slice, config, floor_z);
  result.people = int(people.size());
  std::unique_ptr<sim::RayCaster> people_caster;

  SimFleetNetworkConfig network_config = config.network;
  network_config.robots = config.robots;
  network_config.seed = config.seed;
  sim::SimClock clock(sim::SimClockConfig{std::int64_t(std::llround(1e9 / config.control_hz))});
  clock.advance(std::int64_t(std::ceil(result.deployment_time_s / clock.step_s())));
  SimFleetNetwork network(network_config, clock.step_ns());
  const sim::Rate image_rate = clock.rate(config.image_hz);
  const sim::Rate people_rate = clock.rate(config.people_update_hz);
  const sim::Rate state_rate = clock.rate(1.0 / config.state_period_s);
  const sim::Rate second_rate = clock.rate(1.0);
  const double dt = clock.step_s();
  const std::size_t n = robots.size();
  network.transport().tick(clock.now_s());
  int found = 0;
  while (true) {
    const double now = clock.now_s();
    std::vector<Transform> bases;
    for (const Robot& r : robots) bases.push_back(r.body.T_world_base());
    network.updateLinks(clock.tick(), bases, caster);
    network.transport().advanceTo(now);
    for (std::size_t i = 0; i < n; ++i)
      for (const net::NetAction& action : network.transport().takeDelivered(i))
        if (const auto* object = std::get_if<net::DeliverFoundObject>(&action))
          robots[i].agent->onFoundByFleet(int(object->object.id));
    if (!people.empty() && people_rate.due(clock.tick()))
      people_caster = std::make_unique<sim::RayCaster>(sim::peopleMesh(people, now));
    for (std::size_t i = 0; i < n; ++i) {
      Robot& r = robots[i];
      r.agent->onOdometry(now, r.odometry.estimate(), r.body.config().floor_z_m);
      std::vector<agent::RangeReading> readings;
      for (std::size_t k = 0; k < r.infrared.size(); ++k) {
        const std::uint64_t draw = std::uint64_t(clock.tick()) * 2 + k;
        std::optional<double> range = r.infrared[k].read(caster, r.body.T_world_base(), draw);
        if (people_caster)
          if (const auto p = r.infrared[k].read(*people_caster, r.body.T_world_base(), draw);
              p && (!range || *p < *range))
            range = p;
        readings.push_back({r.infrared[k].config().T_robot_sensor, range});
      }
      r.agent->onRanges(std::move(readings));
    }
    if (image_rate.due(clock.tick())) {
      sim::WorldMesh with_people = seen;
      if (!people.empty()) with_people.append(sim::peopleMesh(people, now));
      const sim::RayCaster scene(with_people);
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        Robot& r = robots[i];
        if (r.agent->done()) return;
        const Transform T_world_camera = r.body.T_world_base() * T_robot_camera;
        const sim::ColorImage image =
            camera.render(scene, labels, T_world_camera, std::uint64_t(clock.tick()) * 64 + i);
        r.agent->onImage(now, greyOf(image), camera.intrinsics());
        if (const auto& step = r.agent->lastLocalization(); step && r.agent->localizer())
          judgeLocalization(r.agent->localizer()->map(), *step, now, r.body.pose(), T_world_camera,
                            r.compared_hmms, result.robots[i]);
      });
    }
    bool all_done = true;
    for (std::size_t i = 0; i < n; ++i) {
      Robot& r = robots[i];
      ScavengerRun& run = result.robots[i];
      const double z = r.body.config().floor_z_m;
      run.true_trajectory.push_back({now, r.body.T_world_base()});
      run.estimated_trajectory.push_back({now, sim::toTransform(r.agent->pose(), z)});
      run.odometry_trajectory.push_back({now, r.odometry.T_world_robot(z)});
      const sim::Velocity command = r.agent->step(now);
      for (const agent::ObjectSighting& s : r.agent->takeSightings()) {
        run.sightings.push_back(s);
        network.transport().node(i).reportObjectFound(net::ObjectId(s.object), s.position_world);
        ObjectReport& report = result.objects[std::size_t(s.object)];
        if (report.found) continue;
        report.found = true;
        report.robot = int(i);
        report.time_s = now;
        report.estimated_world = s.position_world;
        report.error_m = (s.position_world.head<2>() - report.true_world.head<2>()).norm();
        ++found;
        if (progress)
          progress({ScavengePhase::kHunt, now, config.robots, config.robots, found,
                    int(result.objects.size())});
      }
      all_done = all_done && r.agent->done();
      const sim::StepResult step = r.body.step(dt, command, caster);
      r.odometry.update(step.delta);
      run.distance_m += step.distance_m;
      if (step.collided) {  // the bumper: the robot stopped at the contact
        ++run.bumps;
        r.agent->onBump(now, r.body.T_world_base().inverse() * step.contact_point_world);
      }
    }
    if (state_rate.due(clock.tick()))
      for (std::size_t i = 0; i < n; ++i) {
        const sim::Pose2d e = robots[i].agent->pose();
        network.transport().handle(
            i, network.transport().node(i).broadcastState({Vec3d(e.x_m, e.y_m, floor_z), now}, now),
            now);
      }
    network.transport().tick(now);
    if (progress && second_rate.due(clock.tick()))
      progress({ScavengePhase::kHunt, now, config.robots, config.robots, found,
                int(result.objects.size())});
    clock.advance();
    // The end: every object reported, and (over HOBOSnet) known to every robot.
    if (found == int(result.objects.size()) && result.all_found_s < 0.0) result.all_found_s = now;
    bool all_known = found == int(result.objects.size());
    for (std::size_t i = 0; i < n && all_known; ++i)
      all_known = network.transport().node(i).objects().size() == result.objects.size();
    if (all_known) {
      result.end_reason = "every object found and known to every robot";
      break;
    }
    if (all_done) {
      result.end_reason = "every robot is done";
      break;
    }
    if (clock.now_s() >= config.max_time_s) {
      result.end_reason = "time limit reached";
      break;
    }
  }
  result.sim_time_s = clock.now_s();
  for (std::size_t i = 0; i < n; ++i) {
    ScavengerRun& run = result.robots[i];
    const agent::ScavengerAgent& a = *robots[i].agent;
    run.stops_done = a.navigator().stopsDone();
    run.replans = a.navigator().replans();
    run.cells_sensed = a.navigator().cellsSensed();
    run.images = a.imagesProcessed();
    run.image_times = a.imageTimes();
    run.done_reason = a.doneReason();
    run.objects_known = network.transport().node(i).objects().size();
    run.localization = trajectoryError(run.true_trajectory, run.estimated_trajectory);
    run.odometry_localization = trajectoryError(run.true_trajectory, run.odometry_trajectory);
    if (const agent::VisualLocalizer* localizer = a.localizer())
      run.fixes_refused = localizer->refused();
    run.network = network.transport().node(i).stats();
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace hobos::mission
