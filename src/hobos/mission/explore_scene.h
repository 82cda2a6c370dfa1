#pragma once
// The world side of an exploration mission, shared by the in-process mission
// (explore_mission.h) and the sim server of a fleet of robot processes (sim_server.h): the
// world as the cameras see it, the robots' starts, their simulated bodies, and the ground
// truth of coverage (the box's observable cells, those not inside solid objects, that some
// camera really saw, marked with the true poses).

#include <cstddef>
#include <functional>
#include <vector>

#include "hobos/explore/exploration_grid.h"
#include "hobos/mission/explore_mission.h"
#include "hobos/sim/mesh_distance.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::mission {

class ExploreScene {
 public:
  // Places the robots (the world's starts or random free ones) and checks them. Throws
  // InputError when the world or config does not allow the mission (no box, a start outside
  // it or in collision, too few starts).
  ExploreScene(const sim::World& world, const ExploreMissionConfig& config);
  ExploreScene(const ExploreScene&) = delete;
  ExploreScene& operator=(const ExploreScene&) = delete;

  [[nodiscard]] const sim::WorldMesh& mesh() const { return seen_world_; }
  [[nodiscard]] const sim::RayCaster& caster() const { return caster_; }
  [[nodiscard]] const std::vector<sim::RobotStart>& starts() const { return starts_; }
  // The exploration grid every robot keeps of the box (the agent's grid_cell_m).
  [[nodiscard]] const explore::ExplorationGridConfig& gridConfig() const { return truth_.config(); }
  [[nodiscard]] std::size_t boxCells() const { return truth_.numCells(); }
  [[nodiscard]] std::size_t observableCells() const { return observable_cells_; }

  // What a camera really saw (true pose), for the ground-truth coverage.
  void markSeen(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                const Transform& T_world_camera);
  // Coverage at time_s: explored_by_fleet(cell) tells whether some robot's grid holds the
  // cell explored.
  [[nodiscard]] CoverageSample coverage(
      double time_s, const std::function<bool(explore::CellId)>& explored_by_fleet) const;
  // The vertices of a map against the world's surface.
  [[nodiscard]] MapAccuracy accuracy(const TriangleMesh& mesh) const;

 private:
  sim::WorldMesh seen_world_;
  sim::RayCaster caster_;
  sim::MeshDistance distance_;
  std::vector<sim::RobotStart> starts_;
  explore::VisibleMarkingConfig visible_;
  explore::ExplorationGrid truth_;
  std::vector<char> solid_;
  std::size_t observable_cells_ = 0;
};

// One robot's simulated body, odometry and depth camera, at its start.
struct SimulatedExplorer {
  sim::DiffDriveRobot body;
  sim::DriftingOdometry odometry;
  sim::DepthCamera camera;

  [[nodiscard]] double floorZ() const { return body.config().floor_z_m; }
};
[[nodiscard]] SimulatedExplorer makeSimulatedExplorer(const ExploreMissionConfig& config,
                                                      const sim::RobotStart& start, int index);

}  // namespace hobos::mission
