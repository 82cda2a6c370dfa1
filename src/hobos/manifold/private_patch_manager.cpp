#include "hobos/manifold/private_patch_manager.h"

#include <algorithm>
#include <cassert>

namespace hobos::manifold {

bool PrivateMapConfig::isValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(voxel_size_m > 0.0f)) return fail("voxel size must be positive");
  std::string integrator_error;
  if (!integrator.isValid(&integrator_error)) return fail(integrator_error);
  if (!(lifetime.max_translation_m > 0.0) || !(lifetime.max_rotation_rad > 0.0))
    return fail("patch lifetime thresholds must be positive");
  if (!(filter_min_weight >= 0.0f)) return fail("filter weight must not be negative");
  return true;
}

PrivatePatchManager::PrivatePatchManager(RobotId robot, PrivateMapConfig config)
    : robot_(robot), config_(config), integrator_(config.integrator) {
  assert(config_.isValid(nullptr));
}

const Patch* PrivatePatchManager::activePatch() const { return active_ ? find(*active_) : nullptr; }

bool PrivatePatchManager::lifetimeEnded(const Patch& patch, const Transform& T_patch_sensor) const {
  const PatchLifetimeConfig& limits = config_.lifetime;
  if (limits.max_frames > 0 && patch.lifetime.frames >= limits.max_frames) return true;
  if (T_patch_sensor.translation().norm() > limits.max_translation_m) return true;
  return Eigen::AngleAxisd(T_patch_sensor.linear()).angle() > limits.max_rotation_rad;
}

std::optional<TerminatedPatch> PrivatePatchManager::terminateActive() {
  if (!active_) return std::nullopt;
  Patch& patch = *find(*active_);
  active_.reset();
  patch.active = false;
  TerminatedPatch event{patch.key, tsdf::filterByWeight(patch.tsdf, config_.filter_min_weight)};
  patch.bounds_patch = patch.tsdf.bounds();
  return event;
}

FrameResult PrivatePatchManager::integrate(const DepthFrame& frame) {
  FrameResult result;
  if (const Patch* active = activePatch()) {
    const Transform T_patch_sensor = active->T_world_patch.inverse() * frame.T_world_sensor;
    if (lifetimeEnded(*active, T_patch_sensor)) result.terminated = terminateActive();
  }
  if (!active_) {
    // A new patch i starts at the pose of the frame: T_W<-i = T_W<-DM.
    auto patch = std::make_unique<Patch>(PatchKey{robot_, next_patch_++}, frame.T_world_sensor,
                                         config_.voxel_size_m);
    patch->lifetime.first_time_s = frame.time_s;
    active_ = patch->key;
    insert(std::move(patch));
  }
  Patch& patch = *find(*active_);
  // Eq. (2): T_i<-DM = (T_W<-i)^-1 * T_W<-DM.
  const Transform T_patch_sensor = patch.T_world_patch.inverse() * frame.T_world_sensor;
  result.patch = patch.key;
  result.integration =
      integrator_.integrateDepth(patch.tsdf, frame.depth, frame.intrinsics, T_patch_sensor);
  patch.bounds_patch = patch.tsdf.bounds();
  PatchLifetime& life = patch.lifetime;
  ++life.frames;
  life.last_time_s = frame.time_s;
  life.max_translation_m = std::max(life.max_translation_m, T_patch_sensor.translation().norm());
  life.max_rotation_rad =
      std::max(life.max_rotation_rad, Eigen::AngleAxisd(T_patch_sensor.linear()).angle());
  return result;
}

void PrivatePatchManager::changeFrame(const Transform& T_new_old) {
  for (auto& [key, patch] : patches_) patch->T_world_patch = T_new_old * patch->T_world_patch;
}

}  // namespace hobos::manifold
