#include "hobos/mission/explore_scene.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <random>

#include "hobos/core/error.h"
#include "hobos/explore/cell_status.h"
#include "hobos/explore/sensor_marking.h"
#include "hobos/io/world_file.h"

namespace hobos::mission {

namespace {

// Whether a point is inside a solid: behind the closest triangle (the mesh's outward
// winding; exact for the boxes of generated worlds, whose rooms wind inwards).
bool insideSolid(const sim::MeshDistance& distance, const sim::WorldMesh& mesh, const Vec3d& p) {
  const std::optional<sim::ClosestPoint> q = distance.closest(p);
  if (!q || q->distance_m <= 0.0) return false;
  const auto& t = mesh.triangles[q->triangle];
  const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
              c = mesh.vertices[t[2]].cast<double>();
  return (p - q->point_world).dot((b - a).cross(c - a)) < 0.0;
}

// Cells whose centre is inside a solid: never observable.
std::vector<char> solidCells(const explore::ExplorationGrid& grid, const sim::WorldMesh& mesh,
                             const sim::MeshDistance& distance) {
  std::vector<char> solid(grid.numCells(), 0);
  tbb::parallel_for(std::size_t{0}, grid.numCells(), [&](std::size_t id) {
    solid[id] = insideSolid(distance, mesh, grid.centerOf(grid.cellAt(explore::CellId(id))));
  });
  return solid;
}

std::vector<sim::RobotStart> randomStarts(const sim::World& world, const sim::RayCaster& caster,
                                          const sim::WorldMesh& mesh,
                                          const sim::MeshDistance& distance, int count,
                                          double radius_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Aabb& box = world.explore_box;
  std::uniform_real_distribution<double> ux(box.min.x() + 0.5, box.max.x() - 0.5);
  std::uniform_real_distribution<double> uy(box.min.y() + 0.5, box.max.y() - 0.5);
  std::uniform_real_distribution<double> uyaw(-M_PI, M_PI);
  std::vector<sim::RobotStart> starts;
  for (int tries = 0; tries < 100000 && int(starts.size()) < count; ++tries) {
    sim::RobotStart s;
    s.name = "robot" + std::to_string(starts.size());
    s.position_world = Vec3d(
        ux(rng), uy(rng),
        world.robot_starts.empty() ? box.min.z() : world.robot_starts.front().position_world.z());
    s.yaw_rad = uyaw(rng);
    if (!io::robotStartProblem(caster, mesh, s, radius_m + 0.3).empty()) continue;
    bool in_solid = false;  // e.g. inside a car made of several boxes
    for (const double h : {0.1, 0.3, 0.45})
      in_solid = in_solid || insideSolid(distance, mesh, s.position_world + Vec3d(0, 0, h));
    if (in_solid) continue;
    bool apart = true;
    for (const auto& o : starts) apart &= (o.position_world - s.position_world).norm() > 1.5;
    if (apart) starts.push_back(s);
  }
  if (int(starts.size()) < count)
    throw InputError("world '" + world.name + "': could not place " + std::to_string(count) +
                     " robots at random free starts in the box");
  return starts;
}

std::vector<sim::RobotStart> placeRobots(const sim::World& world,
                                         const ExploreMissionConfig& config,
                                         const sim::RayCaster& caster, const sim::WorldMesh& mesh,
                                         const sim::MeshDistance& distance) {
  const Aabb& box = world.explore_box;
  if (box.empty()) throw InputError("world '" + world.name + "' has no box to explore");
  std::vector<sim::RobotStart> starts;
  if (config.random_starts) {
    starts = randomStarts(world, caster, mesh, distance, config.robots,
                          config.robot.footprint_radius_m, config.seed);
  } else {
    if (int(world.robot_starts.size()) < config.robots)
      throw InputError("world '" + world.name + "' has " +
                       std::to_string(world.robot_starts.size()) + " robot starts, " +
                       std::to_string(config.robots) + " robots asked for");
    starts.assign(world.robot_starts.begin(), world.robot_starts.begin() + config.robots);
  }
  for (const sim::RobotStart& s : starts) {
    if (!box.contains(s.position_world))
      throw InputError("robot '" + s.name + "' starts outside the box to explore");
    if (const std::string problem =
            io::robotStartProblem(caster, mesh, s, config.robot.footprint_radius_m);
        !problem.empty())
      throw InputError(problem);
  }
  return starts;
}

explore::ExplorationGridConfig gridOf(const Aabb& box, double cell_m) {
  explore::ExplorationGridConfig c;
  c.box_world = box;
  c.cell_size_m = cell_m;
  return c;
}

}  // namespace

ExploreScene::ExploreScene(const sim::World& world, const ExploreMissionConfig& config)
    : seen_world_(sim::meshWithObjects(world)),
      caster_(seen_world_),
      distance_(seen_world_),
      starts_(placeRobots(world, config, caster_, seen_world_, distance_)),
      visible_(config.agent.visible),
      truth_(gridOf(world.explore_box, config.agent.grid_cell_m)),
      solid_(solidCells(truth_, seen_world_, distance_)) {
  observable_cells_ = truth_.numCells() - std::size_t(std::count(solid_.begin(), solid_.end(), 1));
}

void ExploreScene::markSeen(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                            const Transform& T_world_camera) {
  explore::markVisible(truth_, depth, intrinsics, T_world_camera, visible_);
}

CoverageSample ExploreScene::coverage(
    double time_s, const std::function<bool(explore::CellId)>& explored_by_fleet) const {
  CoverageSample s;
  s.time_s = time_s;
  std::size_t explored = 0, seen = 0;
  for (std::size_t id = 0; id < truth_.numCells(); ++id) {
    explored += explored_by_fleet(explore::CellId(id));
    seen += !solid_[id] && truth_.isExplored(truth_.cellAt(explore::CellId(id)));
  }
  s.grid = double(explored) / double(truth_.numCells());
  s.truth = observable_cells_ ? double(seen) / double(observable_cells_) : 0.0;
  return s;
}

MapAccuracy ExploreScene::accuracy(const TriangleMesh& mesh) const {
  return mapAccuracy(mesh, seen_world_, {}, 0.0);
}

SimulatedExplorer makeSimulatedExplorer(const ExploreMissionConfig& config,
                                        const sim::RobotStart& s, int index) {
  const sim::Pose2d start{s.position_world.x(), s.position_world.y(), s.yaw_rad};
  sim::DiffDriveConfig body = config.robot;
  body.floor_z_m = s.position_world.z();
  sim::DepthCameraConfig camera = config.camera;
  camera.seed = config.seed * 7919 + std::uint64_t(index);
  return SimulatedExplorer{
      sim::DiffDriveRobot(body, start),
      sim::DriftingOdometry(
          config.map_with_true_poses ? sim::OdometryConfig::exact() : config.odometry,
          config.seed * 1000 + std::uint64_t(index), start),
      sim::DepthCamera(camera)};
}

}  // namespace hobos::mission
