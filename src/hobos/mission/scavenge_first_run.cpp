#include "hobos/mission/scavenge_first_run.h"

#include "hobos/core/error.h"
#include "hobos/sim/proximity_sensors.h"
#include "hobos/sim/sim_clock.h"
#include "hobos/vision/grey_image.h"

namespace hobos::mission {

bool FirstRunConfig::isValid(std::string* error) const {
  if (!(image_hz > 0.0) || !(control_hz >= image_hz) || !(max_time_s > 0.0)) {
    if (error != nullptr) *error = "first run: 0 < image_hz <= control_hz, max_time_s > 0";
    return false;
  }
  return view_map.isValid(error) && sift.isValid(error);
}

FirstRun driveFirstRun(const sim::RayCaster& building, const plan::GridMap& nav,
                       const std::vector<Eigen::Vector2d>& tour_world, const sim::Pose2d& start,
                       const sim::DiffDriveConfig& robot,
                       const agent::StopNavigatorConfig& navigation, const sim::ColorCamera& camera,
                       const Transform& T_robot_camera, const FirstRunConfig& config,
                       std::uint64_t seed) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  sim::DiffDriveRobot body(robot, start);
  agent::StopNavigator navigator(nav, tour_world, navigation);
  std::vector<sim::ProximitySensor> infrared;
  for (sim::ProximitySensorConfig c : sim::hobosInfraredPair()) {
    c.seed = seed * 2 + infrared.size();
    infrared.emplace_back(c);
  }
  sim::SimClock clock(sim::SimClockConfig{std::int64_t(std::llround(1e9 / config.control_hz))});
  const sim::Rate image_rate = clock.rate(config.image_hz);
  FirstRun run;
  std::vector<vision::MapView> views;
  while (!navigator.done() && clock.now_s() < config.max_time_s) {
    std::vector<agent::RangeReading> readings;
    for (std::size_t k = 0; k < infrared.size(); ++k)
      readings.push_back(
          {infrared[k].config().T_robot_sensor,
           infrared[k].read(building, body.T_world_base(), std::uint64_t(clock.tick()) * 2 + k)});
    if (image_rate.due(clock.tick())) {
      const Transform T_world_camera = body.T_world_base() * T_robot_camera;
      const sim::ColorImage image = camera.render(building, sim::SurfaceImages{}, T_world_camera,
                                                  seed * 1'000'003 + std::uint64_t(clock.tick()));
      vision::ImageFeatures keys = vision::extractSiftFeatures(
          vision::greyFromRgb(image.width_px, image.height_px, image.rgb), config.sift);
      ++run.images;
      if (keys.empty())
        ++run.blank_images;
      else
        views.push_back({std::move(keys), T_world_camera});
    }
    const sim::StepResult step =
        body.step(clock.step_s(), navigator.step(clock.now_s(), body.pose(), readings), building);
    run.distance_m += step.distance_m;
    if (step.collided) {  // the bumper, as in the hunt: back off and go round
      ++run.bumps;
      navigator.onBump(clock.now_s(), body.pose(),
                       body.T_world_base().inverse() * step.contact_point_world);
    }
    clock.advance();
  }
  run.tour_done = navigator.done();
  run.time_s = clock.now_s();
  if (views.empty()) throw InputError("first run: no camera image showed any SIFT key");
  run.map = std::make_shared<const vision::ViewMap>(
      vision::ViewMap::build(std::move(views), config.view_map));
  return run;
}

}  // namespace hobos::mission
