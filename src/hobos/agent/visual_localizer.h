#pragma once
// Vision Markov localization for a scavenger robot (HOBOS paper, "Localization"): its camera
// images against the view map of a first run (vision/view_map.h), the location by the HMM of
// Eqs. (1)-(4), then "structure from motion methods to estimate the offset from the matched
// view" by the planar essential matrix (Eqs. 5-6). The offset is what corrects the robot's
// odometry.
//
// The essential matrix gives the turn from a view and the direction, not the length, of the
// displacement. So the position comes from several views of the HMM's location at once: each
// view's recorded pose and the direction give a ray the robot stands on, and the fix is the
// point nearest the rays, weighted by bearing noise at the range, with the odometry's position
// as a weak prior (one ray alone fixes only the position across it). A view from which no
// translation shows (no parallax) puts the robot at the view. The heading is the views'
// headings plus their turns, averaged. (The paper gives none of this; Kosecka et al. 2005,
// which it follows, use the best view alone.)
//
// The estimate is the odometry times a correction; an accepted fix moves the estimate `gain`
// of the way to it. A fix far from the estimate (a wrong location the HMM has not left yet)
// is refused.

#include <memory>
#include <string>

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
  double bearing_sigma_rad = 0.05;
  double prior_sigma_m = 0.5;      // the estimate's position as the fix's prior
  double near_view_sigma_m = 0.3;  // no parallax: the robot is at the view
  double max_jump_m = 1.5;         // a fix farther from the estimate is refused
  double max_turn_rad = 0.5;
  double gain = 0.5;  // share of a fix's offset from the estimate applied

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct LocalizationStep {
  vision::LocationEstimate location;  // the HMM's
  int naive_location = -1;            // the best matched view's location (-1: none matched)
  bool fixed = false;                 // a fix was accepted
  sim::Pose2d fix{};                  // the fix, when there was one (accepted or not)
  int rays = 0;                       // views that gave the fix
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
  [[nodiscard]] std::size_t fixes() const { return fixes_; }
  [[nodiscard]] std::size_t refused() const { return refused_; }

 private:
  std::shared_ptr<const vision::ViewMap> map_;
  Transform T_robot_camera_;
  PinholeIntrinsics intrinsics_;
  VisualLocalizerConfig config_;
  vision::ViewMapIndex index_;
  vision::MarkovLocalizer hmm_;
  Mat3d R_level_current_;
  sim::Pose2d correction_{};  // pose = correction (+) odometry
  std::size_t fixes_ = 0, refused_ = 0;
};

}  // namespace hobos::agent
