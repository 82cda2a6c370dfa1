#pragma once
// Vision Markov localization for a scavenger robot (HOBOS paper, "Localization"): its camera
// images against the view map of a first run (vision/view_map.h), the location by the HMM of
// Eqs. (1)-(4), then "structure from motion methods to estimate the offset from the matched
// view" by the planar essential matrix (Eqs. 5-6). The offset is what corrects the robot's
// odometry.
//
// The essential matrix gives the turn from a view and the direction, not the length, of the
// displacement. So the position comes from several views of the HMM's location at once: each
// view's recorded pose and the direction give a ray the robot stands on (a view from which no
// translation shows gives the heading alone: the robot may stand at it, or see only far
// points), and the heading is the view's heading plus the turn. (The paper gives none of this;
// Kosecka et al. 2005, which it follows, use the best view alone.) These are measurements of a
// small Kalman filter whose prediction is the odometry: its uncertainty grows with the distance
// driven since the last fix, each ray's with its range and the inverse of the image motion it
// rests on (a short baseline gives a poor direction). A ray or heading more than gate_sigma
// standard deviations from the prediction is an outlier (the HMM in a wrong location, a view of a
// place that looks alike) and is dropped.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/sim/pose2d.h"
#include "hobos/vision/feature_matching.h"
#include "hobos/vision/markov_localizer.h"
#include "hobos/vision/planar_essential.h"
#include "hobos/vision/view_map.h"
#include "hobos/vision/view_map_index.h"

namespace hobos::agent {

struct VisualLocalizerConfig {
  vision::ViewMapIndexConfig index;
  vision::MarkovLocalizerConfig hmm;
  vision::MatchConfig match;  // the image against the views chosen for the fix
  vision::PlanarRansacConfig ransac;
  int query_keys = 800;       // the image's strongest keys used (0: all)
  int fix_views = 3;          // the best matched views of the HMM's location
  int min_view_matches = 16;  // a view with fewer matched keys gives no ray
  // The prediction's uncertainty: at the start, and its growth per metre driven and per radian
  // turned since the last fix (standard deviations, in proportion: odometry drifts by a scale
  // bias; generous against the simulator's 1%).
  double start_sigma_m = 0.1, start_sigma_rad = 0.05;
  double sigma_m_per_m = 0.05, sigma_rad_per_m = 0.02, sigma_rad_per_rad = 0.02;
  // A ray's direction: image_noise / (median image motion), at least min_bearing_sigma_rad.
  double image_noise = 0.003;  // normalized image units (~2 px at 640 px and 60 deg)
  double min_bearing_sigma_rad = 0.02;
  double heading_sigma_rad = 0.03;  // per view
  double gate_sigma = 3.0;
  // A fix only when the best matched view is of the HMM's location: nearly every fix that set
  // the pose wrong in the office came when the two disagreed (benchmarks.md, "Which fixes are
  // wrong"). Off: closed loop in the office it kept one robot right and lost another
  // (benchmarks.md, "--fix-needs-agreement in the office, closed loop").
  bool fix_needs_naive_agreement = false;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct LocalizationStep {
  vision::LocationEstimate location;  // the HMM's
  std::vector<int> location_matches;  // its observation: C(i) of Eq. (2), per location
  int naive_location = -1;            // the best matched view's location (-1: none matched)
  bool fixed = false;                 // a fix was accepted
  sim::Pose2d fix{};                  // the fix, when there was one (accepted or not)
  int rays = 0;                       // views that gave the fix
  int outliers = 0;                   // views whose offset the gate dropped
  std::string why_not;                // no fix: why
};

class VisualLocalizer {
 public:
  // `map`: views with recorded camera poses (world frame, x right, y down, z forward);
  // `T_robot_camera`: the camera on the robot. Throws InputError for an invalid config, a view
  // without a pose or invalid intrinsics.
  VisualLocalizer(std::shared_ptr<const vision::ViewMap> map, const Transform& T_robot_camera,
                  const PinholeIntrinsics& intrinsics, const VisualLocalizerConfig& config = {});

  // The robot's pose: the correction applied to the odometry.
  [[nodiscard]] sim::Pose2d pose(const sim::Pose2d& odometry) const;
  // One image's keys, taken at the odometry pose `odometry`.
  LocalizationStep onImage(const vision::ImageFeatures& image, const sim::Pose2d& odometry);

  [[nodiscard]] const vision::ViewMap& map() const { return *map_; }
  [[nodiscard]] std::size_t refused() const { return refused_; }  // every view an outlier
  // The estimate's covariance (x, y, yaw).
  [[nodiscard]] const Mat3d& covariance() const { return P_; }

 private:
  std::shared_ptr<const vision::ViewMap> map_;
  Transform T_robot_camera_;
  PinholeIntrinsics intrinsics_;
  VisualLocalizerConfig config_;
  vision::ViewMapIndex index_;
  vision::MarkovLocalizer hmm_;
  Mat3d R_level_current_;
  sim::Pose2d correction_{};  // pose = correction (+) odometry
  std::optional<sim::Pose2d> last_odometry_;
  Mat3d P_ = Mat3d::Zero();         // now: P_at_fix_ plus the growth since
  Mat3d P_at_fix_ = Mat3d::Zero();  // after the last fix (at first, the start's)
  double driven_since_fix_m_ = 0.0, turned_since_fix_rad_ = 0.0;
  std::size_t refused_ = 0;
};

}  // namespace hobos::agent
