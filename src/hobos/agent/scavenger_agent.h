#pragma once
// One robot of the HOBOS scavenger hunt: it drives its region's coverage tour (stop_navigator.h)
// looking for the objects of the list in its camera images (SIFT object recognition, paper
// "Object Recognition"), and reports each object it recognizes with the position it estimates:
// its pose, the bearing of the matched keys' centre and the range from their scale against the
// database view's. Objects the fleet reports (over HOBOSnet) are known found too; the robot is
// done when its tour is or when every object of the list is known found.
//
// Its pose is the odometry's, or, given a view map of a first run, the odometry corrected by
// vision Markov localization (visual_localizer.h) on the same images.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/agent/object_catalog.h"
#include "hobos/agent/stop_navigator.h"
#include "hobos/agent/visual_localizer.h"
#include "hobos/core/camera.h"
#include "hobos/core/ids.h"
#include "hobos/vision/geometric_verification.h"
#include "hobos/vision/grey_image.h"

namespace hobos::agent {

struct ScavengerAgentConfig {
  StopNavigatorConfig navigation;
  vision::SiftConfig sift;
  vision::ObjectRecognitionConfig recognition;
  // Besides the paper's share of a view's keys: at least this many matched keys, and (with
  // verify_geometry) only the matches consistent with one pose of the view in the image count,
  // for the share too. Views of small objects hold a few dozen keys, of which 10% can match
  // by chance in a textured room; false gives the paper's rule with the minimum count alone.
  int min_object_matches = 8;
  bool verify_geometry = true;
  vision::VerificationConfig verification;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct ObjectSighting {
  int object = 0;  // index into the catalog's objects()
  std::string name;
  double time_s = 0.0;
  Vec3d position_world = Vec3d::Zero();
  double matched_fraction = 0.0;  // of the best view's keys
  int matches = 0;
};

class ScavengerAgent {
 public:
  // `floor_plan`: the known map (geometry set); `tour_world`: its region's stops, in order;
  // `T_robot_camera`: the camera on the robot (z forward, x right, y down); `localizer`: none
  // to go by odometry. Throws InputError for an invalid config, an empty plan or an empty
  // catalog.
  ScavengerAgent(RobotId id, const plan::GridMap& floor_plan,
                 std::vector<Eigen::Vector2d> tour_world,
                 std::shared_ptr<const ObjectCatalog> catalog, const Transform& T_robot_camera,
                 const ScavengerAgentConfig& config = {},
                 std::unique_ptr<VisualLocalizer> localizer = nullptr);

  void onOdometry(double time_s, const sim::Pose2d& pose, double floor_z_m = 0.0);
  void onRanges(std::vector<RangeReading> readings) { readings_ = std::move(readings); }
  // The bumper touched something at `contact_robot` (robot frame).
  void onBump(double time_s, const Vec3d& contact_robot) {
    navigator_.onBump(time_s, pose(), contact_robot);
  }
  // A camera image taken at the last odometry pose.
  void onImage(double time_s, const vision::GreyImage& image, const PinholeIntrinsics& intrinsics);
  // Another robot found this object (HOBOSnet's objects found).
  void onFoundByFleet(int object);
  [[nodiscard]] sim::Velocity step(double time_s);
  // Objects this robot recognized since the last call, to report to the fleet.
  [[nodiscard]] std::vector<ObjectSighting> takeSightings();

  [[nodiscard]] RobotId id() const { return id_; }
  // Where the robot believes it is: the odometry, corrected when it localizes by vision.
  [[nodiscard]] sim::Pose2d pose() const;
  [[nodiscard]] const VisualLocalizer* localizer() const { return localizer_.get(); }
  // The localization of the last image (when localizing by vision).
  [[nodiscard]] const std::optional<LocalizationStep>& lastLocalization() const {
    return last_localization_;
  }
  [[nodiscard]] bool done() const;
  [[nodiscard]] const std::string& doneReason() const { return done_reason_; }
  [[nodiscard]] const std::vector<ObjectSighting>& sightings() const { return sightings_; }
  [[nodiscard]] const StopNavigator& navigator() const { return navigator_; }
  [[nodiscard]] std::size_t imagesProcessed() const { return images_; }
  // Wall time spent on the images, in total and by stage.
  struct ImageTimes {
    double total_s = 0.0, sift_s = 0.0, localization_s = 0.0, recognition_s = 0.0;
  };
  [[nodiscard]] const ImageTimes& imageTimes() const { return times_; }

 private:
  // Where the object of view `view` is, from the keys matched in the scene.
  [[nodiscard]] std::optional<Vec3d> locate(const vision::ImageFeatures& scene, int view,
                                            const std::vector<vision::FeatureMatch>& matches,
                                            const PinholeIntrinsics& intrinsics) const;

  RobotId id_;
  ScavengerAgentConfig config_;
  std::shared_ptr<const ObjectCatalog> catalog_;
  Transform T_robot_camera_;
  StopNavigator navigator_;
  std::unique_ptr<VisualLocalizer> localizer_;
  std::optional<LocalizationStep> last_localization_;
  sim::Pose2d odometry_{};
  double floor_z_m_ = 0.0;
  std::vector<RangeReading> readings_;
  std::vector<char> known_found_;  // per object: by this robot or the fleet
  std::vector<ObjectSighting> sightings_, outbox_;
  std::string done_reason_;
  std::size_t images_ = 0;
  ImageTimes times_;
};

}  // namespace hobos::agent
