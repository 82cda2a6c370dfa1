#include "hobos/mission/map_report.h"

namespace hobos::mission {

ReportPage mapReportPage(const manifold::ManifoldMap& map, const TriangleMesh& mesh,
                         const MapJobResult& result, const nlohmann::json& stats) {
  ReportPage page;
  page.title = "hobos map: " + std::to_string(result.frames) + " frames, " +
               std::to_string(result.patches) + (result.patches == 1 ? " patch" : " patches");
  page.metrics = stats;
  page.mesh = mesh;
  const RobotId robot = map.privateMap().robot();
  page.robots.push_back({"robot " + std::to_string(robot), manifold::robotColor(robot)});
  ReportTrajectory camera{0, TrajectoryKind::kRecorded, {}};
  ReportSeries integrate{"integrate", "integration", std::nullopt, false, {}, {}};
  ReportSeries patch{"patch", "patch", std::nullopt, false, {}, {}};
  for (const MapFrameSample& s : result.samples) {
    camera.positions_world.push_back(s.camera_world);
    integrate.time_s.push_back(double(s.frame));
    integrate.values.push_back(s.integrate_ms);
    patch.time_s.push_back(double(s.frame));
    patch.values.push_back(double(s.patch));
  }
  page.trajectories.push_back(std::move(camera));
  page.plots.push_back({"integrate", "Integration time per frame", "ms", {std::move(integrate)}, "frame"});
  page.plots.push_back({"patch", "Patch of each frame", "patch number", {std::move(patch)}, "frame"});
  return page;
}

}  // namespace hobos::mission
