#include "hobos/mission/scavenge_report.h"

#include <algorithm>
#include <map>

#include "hobos/manifold/manifold_map.h"

namespace hobos::mission {

namespace {

constexpr Rgb8 kBlockedGrey{150, 150, 150};
constexpr double kBlockedHeight_m = 0.5;

// An axis-aligned box [min, max] as 12 triangles of one colour (a flat quad when min.z == max.z:
// its top only).
void addBox(TriangleMesh& mesh, const Vec3d& min, const Vec3d& max, Rgb8 color) {
  const bool flat = min.z() == max.z();
  const auto base = std::uint32_t(mesh.vertices.size());
  for (int k = 0; k < (flat ? 4 : 8); ++k) {
    const Vec3d corner((k & 1) ? max.x() : min.x(), (k & 2) ? max.y() : min.y(),
                       (k & 4) || flat ? max.z() : min.z());
    mesh.vertices.push_back(corner.cast<float>());
    mesh.colors.push_back(color);
  }
  auto quad = [&](int a, int b, int c, int d) {
    mesh.triangles.push_back({base + a, base + b, base + c});
    mesh.triangles.push_back({base + a, base + c, base + d});
  };
  if (flat) {
    quad(0, 1, 3, 2);
    return;
  }
  quad(4, 5, 7, 6);  // top
  quad(0, 2, 3, 1);  // bottom
  quad(0, 1, 5, 4);  // south
  quad(2, 6, 7, 3);  // north
  quad(0, 4, 6, 2);  // west
  quad(1, 3, 7, 5);  // east
}

// The floor plan: runs of squares along x of one region (or blocked) as one quad (or box).
TriangleMesh floorPlanMesh(const ScavengeMissionResult& result, double square_m) {
  const deploy::FloorPlan& plan = result.floor_plan;
  std::map<int, Rgb8> region_color;  // region -> the colour of the robot that took it
  for (std::size_t i = 0; i < result.robots.size(); ++i)
    region_color[result.robots[i].region] = manifold::robotColor(RobotId(i));
  auto kind = [&](int x, int y) {  // -2 blocked, -1 free but unclaimed, else the region
    const int s = plan.index(x, y);
    if (!plan.isFree(s)) return -2;
    return std::size_t(s) < result.regions.label.size() ? result.regions.label[std::size_t(s)] : -1;
  };
  TriangleMesh mesh;
  const double x0 = result.plan_origin_x_m, y0 = result.plan_origin_y_m;
  for (int y = 0; y < plan.height(); ++y)
    for (int x = 0; x < plan.width();) {
      const int k = kind(x, y);
      int end = x + 1;
      while (end < plan.width() && kind(end, y) == k) ++end;
      const Vec3d min(x0 + x * square_m, y0 + y * square_m, 0.0);
      const Vec3d max(x0 + end * square_m, y0 + (y + 1) * square_m, 0.0);
      if (k == -2) {
        addBox(mesh, min, Vec3d(max.x(), max.y(), kBlockedHeight_m), kBlockedGrey);
      } else {
        const auto color = region_color.find(k);
        addBox(mesh, min, max, color == region_color.end() ? Rgb8{255, 255, 255} : color->second);
      }
      x = end;
    }
  return mesh;
}

}  // namespace

ReportSeries positionErrorSeries(const std::vector<StampedPose>& truth,
                                 const std::vector<StampedPose>& other, double period_s) {
  ReportSeries s;
  std::size_t j = 0;
  double next_s = truth.empty() ? 0.0 : truth.front().time_s;
  for (const StampedPose& t : truth) {
    if (t.time_s < next_s) continue;
    next_s = t.time_s + period_s;
    while (j + 1 < other.size() && other[j + 1].time_s <= t.time_s) ++j;
    if (j >= other.size() || other[j].time_s > t.time_s) continue;
    s.time_s.push_back(t.time_s);
    s.values.push_back(
        (t.T_world_robot.translation() - other[j].T_world_robot.translation()).head<2>().norm());
  }
  return s;
}

ReportPage scavengeReportPage(const ScavengeMissionResult& result,
                              const ScavengeMissionConfig& config, const nlohmann::json& metrics) {
  const bool by_vision = config.localization == ScavengeLocalization::kVision;
  ReportPage page;
  page.title = "hobos scavenge: " + result.world + ", " + std::to_string(result.robots.size()) +
               (result.robots.size() == 1 ? " robot" : " robots") + ", " +
               (by_vision ? "vision localization" : "odometry");
  page.metrics = metrics;
  page.mesh = floorPlanMesh(result, config.plan_square_m);
  ReportPlot found{"objects-found", "Objects found", "objects found by the fleet", {}};
  ReportPlot error{"position-error", "Position error", "m from the truth (odometry dashed)", {}};
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const ScavengerRun& run = result.robots[i];
    page.robots.push_back({run.name, manifold::robotColor(RobotId(i))});
    page.trajectories.push_back({i, TrajectoryKind::kTrue, positionsOf(run.true_trajectory)});
    page.trajectories.push_back(
        {i, TrajectoryKind::kEstimated, positionsOf(run.odometry_trajectory)});
    if (by_vision)
      page.trajectories.push_back(
          {i, TrajectoryKind::kLocalized, positionsOf(run.estimated_trajectory)});
    const std::string key = "robot-" + std::to_string(i);
    if (by_vision) {
      ReportSeries localized =
          positionErrorSeries(run.true_trajectory, run.estimated_trajectory, 1.0);
      localized.key = key + "-localized";
      localized.name = run.name + ", localized";
      localized.robot = i;
      error.series.push_back(std::move(localized));
    }
    ReportSeries odometry = positionErrorSeries(run.true_trajectory, run.odometry_trajectory, 1.0);
    odometry.key = key + "-odometry";
    odometry.name = run.name + ", odometry alone";
    odometry.robot = i;
    odometry.dashed = true;
    error.series.push_back(std::move(odometry));
  }
  // The fleet's count of objects found, a step at each first report.
  std::vector<const ObjectReport*> reports;
  for (const ObjectReport& o : result.objects) {
    if (!o.found) continue;
    reports.push_back(&o);
    page.objects.push_back({std::size_t(o.robot), o.estimated_world, 0.0, o.time_s,
                            o.name + ": " + result.robots[std::size_t(o.robot)].name + " at " +
                                std::to_string(int(o.time_s)) + " s"});
  }
  std::sort(reports.begin(), reports.end(),
            [](const ObjectReport* a, const ObjectReport* b) { return a->time_s < b->time_s; });
  ReportSeries count{"fleet", "objects found", std::nullopt, false, {0.0}, {0.0}};
  for (std::size_t k = 0; k < reports.size(); ++k) {
    count.time_s.insert(count.time_s.end(), {reports[k]->time_s, reports[k]->time_s});
    count.values.insert(count.values.end(), {double(k), double(k + 1)});
  }
  count.time_s.push_back(std::max(result.sim_time_s, count.time_s.back()));
  count.values.push_back(double(reports.size()));
  found.series.push_back(std::move(count));
  page.plots.push_back(std::move(found));
  page.plots.push_back(std::move(error));
  return page;
}

}  // namespace hobos::mission
