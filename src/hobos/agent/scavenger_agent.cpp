#include "hobos/agent/scavenger_agent.h"

#include <algorithm>
#include <chrono>

#include "hobos/core/error.h"

namespace hobos::agent {

bool ScavengerAgentConfig::isValid(std::string* error) const {
  if (!verification.isValid(error)) return false;
  if (min_object_matches < 1) {
    if (error != nullptr) *error = "min_object_matches must be >= 1";
    return false;
  }
  return navigation.isValid(error) && sift.isValid(error) && recognition.isValid(error);
}

ScavengerAgent::ScavengerAgent(RobotId id, const plan::GridMap& floor_plan,
                               std::vector<Eigen::Vector2d> tour_world,
                               std::shared_ptr<const ObjectCatalog> catalog,
                               const Transform& T_robot_camera, const ScavengerAgentConfig& config,
                               std::unique_ptr<VisualLocalizer> localizer)
    : id_(id),
      config_(config),
      catalog_(std::move(catalog)),
      T_robot_camera_(T_robot_camera),
      navigator_(floor_plan, std::move(tour_world), config.navigation),
      localizer_(std::move(localizer)) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("scavenger config: " + error);
  if (!catalog_ || catalog_->database.empty())
    throw InputError("scavenger: the object catalog has no views");
  if (catalog_->view_distance_m.size() != catalog_->database.views().size())
    throw InputError("scavenger: the catalog needs one distance per view");
  known_found_.assign(catalog_->database.objects().size(), 0);
}

void ScavengerAgent::onOdometry(double, const sim::Pose2d& pose, double floor_z_m) {
  odometry_ = pose;
  floor_z_m_ = floor_z_m;
}

sim::Pose2d ScavengerAgent::pose() const {
  return localizer_ ? localizer_->pose(odometry_) : odometry_;
}

std::optional<Vec3d> ScavengerAgent::locate(const vision::ImageFeatures& scene, int view_index,
                                            const std::vector<vision::FeatureMatch>& matches,
                                            const PinholeIntrinsics& intrinsics) const {
  const vision::ObjectView& view = catalog_->database.views()[std::size_t(view_index)];
  if (matches.empty()) return std::nullopt;
  // Bearing: the median pixel of the matched scene keys (robust to a few wrong matches);
  // range: the view's distance times the median ratio of the keys' scales.
  std::vector<double> us, vs, ratios;
  for (const vision::FeatureMatch& m : matches) {
    const vision::SiftKeypoint& s = scene.keypoints[std::size_t(m.train_index)];
    const vision::SiftKeypoint& v = view.features.keypoints[std::size_t(m.query_index)];
    us.push_back(s.u_px);
    vs.push_back(s.v_px);
    if (s.size_px > 0.0f) ratios.push_back(double(v.size_px) / double(s.size_px));
  }
  const auto median = [](std::vector<double>& x) {
    std::nth_element(x.begin(), x.begin() + std::ptrdiff_t(x.size() / 2), x.end());
    return x[x.size() / 2];
  };
  if (ratios.empty()) return std::nullopt;
  const double range_m = catalog_->view_distance_m[std::size_t(view_index)] * median(ratios);
  const double u = median(us), v = median(vs);
  const Vec3d ray_camera = Vec3d((u - intrinsics.cx_px) / intrinsics.fx_px,
                                 (v - intrinsics.cy_px) / intrinsics.fy_px, 1.0)
                               .normalized();
  const Transform T_world_camera = sim::toTransform(pose(), floor_z_m_) * T_robot_camera_;
  return T_world_camera * (range_m * ray_camera);
}

void ScavengerAgent::onImage(double time_s, const vision::GreyImage& image,
                             const PinholeIntrinsics& intrinsics) {
  if (done()) return;
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
  };
  const auto start = Clock::now();
  const vision::ImageFeatures scene = vision::extractSiftFeatures(image, config_.sift);
  const auto extracted = Clock::now();
  if (localizer_) last_localization_ = localizer_->onImage(scene, odometry_);
  const auto localized = Clock::now();
  if (!scene.empty()) {
    const std::vector<vision::ObjectRecognition> results =
        vision::recognizeObjects(catalog_->database, scene, config_.recognition);
    for (std::size_t k = 0; k < results.size(); ++k) {
      const vision::ObjectRecognition& r = results[k];
      if (!r.present || known_found_[k]) continue;
      const vision::ObjectView& view = catalog_->database.views()[std::size_t(r.best_view)];
      std::vector<vision::FeatureMatch> matches = r.best_view_match_list;
      if (config_.verify_geometry)
        matches = vision::consistentMatches(view.features, scene, matches, config_.verification);
      const double fraction = double(matches.size()) / double(view.features.size());
      if (int(matches.size()) < config_.min_object_matches ||
          fraction <= config_.recognition.min_matched_fraction)
        continue;
      const std::optional<Vec3d> position = locate(scene, r.best_view, matches, intrinsics);
      if (!position) continue;
      known_found_[k] = 1;
      const ObjectSighting s{int(k), r.object, time_s, *position, fraction, int(matches.size())};
      sightings_.push_back(s);
      outbox_.push_back(s);
    }
  }
  ++images_;
  const auto end = Clock::now();
  times_.total_s += seconds(start, end);
  times_.sift_s += seconds(start, extracted);
  times_.localization_s += seconds(extracted, localized);
  times_.recognition_s += seconds(localized, end);
}

void ScavengerAgent::onFoundByFleet(int object) {
  if (object >= 0 && std::size_t(object) < known_found_.size())
    known_found_[std::size_t(object)] = 1;
}

bool ScavengerAgent::done() const {
  return navigator_.done() ||
         std::all_of(known_found_.begin(), known_found_.end(), [](char f) { return f != 0; });
}

sim::Velocity ScavengerAgent::step(double time_s) {
  if (done()) {
    if (done_reason_.empty())
      done_reason_ = navigator_.done() ? "its tour is done" : "every object is found";
    return {};
  }
  return navigator_.step(time_s, pose(), readings_);
}

std::vector<ObjectSighting> ScavengerAgent::takeSightings() {
  std::vector<ObjectSighting> out;
  out.swap(outbox_);
  return out;
}

}  // namespace hobos::agent
