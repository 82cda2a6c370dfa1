#pragma once
// The private map: the patches of this robot (paper 000, Section IV-A). Each depth frame is
// integrated into the active patch through Eq. (2); a new patch starts when the active one
// reaches the end of its lifetime, and the terminated patch is filtered.

#include <optional>
#include <string>

#include "hobos/core/camera.h"
#include "hobos/manifold/patch_manager.h"
#include "hobos/tsdf/integrator.h"
#include "hobos/tsdf/weight_filter.h"

namespace hobos::manifold {

struct PatchLifetimeConfig {
  double max_translation_m = 3.0;                          // paper: 3 m
  double max_rotation_rad = 0.5 * 3.14159265358979323846;  // paper: 90 degrees
  std::size_t max_frames = 0;  // 0: no frame limit (the paper used none)
};

struct PrivateMapConfig {
  float voxel_size_m = 0.05f;         // paper: 5 cm
  tsdf::IntegratorConfig integrator;  // paper: d_max 50 cm, range 0.5-5 m
  PatchLifetimeConfig lifetime;
  // Weight filter on termination: a voxel seen once from 4.5 m or farther (w < 0.05) goes.
  float filter_min_weight = 0.05f;

  [[nodiscard]] bool isValid(std::string* error) const;
};

struct DepthFrame {
  const DepthImage& depth;
  const PinholeIntrinsics& intrinsics;
  Transform T_world_sensor;
  double time_s = 0.0;
};

struct TerminatedPatch {
  PatchKey key;
  tsdf::WeightFilterStats filtered;
};

struct FrameResult {
  PatchKey patch;                             // the patch the frame went into
  std::optional<TerminatedPatch> terminated;  // a patch that ended before this frame
  tsdf::IntegrationStats integration;
};

class PrivatePatchManager : public PatchManager {
 public:
  PrivatePatchManager(RobotId robot, PrivateMapConfig config);

  [[nodiscard]] RobotId robot() const { return robot_; }
  [[nodiscard]] const PrivateMapConfig& config() const { return config_; }

  FrameResult integrate(const DepthFrame& frame);
  // Ends the active patch (e.g. at the end of a sequence); nothing if there is none.
  std::optional<TerminatedPatch> terminateActive();
  [[nodiscard]] const Patch* activePatch() const;

  // Re-expresses the whole private map in another frame (co-localization, paper 000 Section
  // V-A: robots that mapped in their own frames "reconfigure [themselves] in a global frame"):
  // every patch, the active one too, gets T_new_patch = T_new_old T_old_patch. The frames
  // given to integrate() must then be in the new frame as well.
  void changeFrame(const Transform& T_new_old);

  // Continues numbering after loading a map.
  void restoreNextPatchId(PatchId next) { next_patch_ = next; }
  [[nodiscard]] PatchId nextPatchId() const { return next_patch_; }

 private:
  [[nodiscard]] bool lifetimeEnded(const Patch& patch, const Transform& T_patch_sensor) const;

  RobotId robot_;
  PrivateMapConfig config_;
  tsdf::TsdfIntegrator integrator_;
  PatchId next_patch_ = 0;
  std::optional<PatchKey> active_;
};

}  // namespace hobos::manifold
