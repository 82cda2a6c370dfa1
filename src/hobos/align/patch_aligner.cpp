#include "hobos/align/patch_aligner.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace hobos::align {

namespace {

bool fail(std::string* error, const std::string& reason) {
  if (error) *error = reason;
  return false;
}

Aabb grown(const Aabb& box, double margin_m) {
  Aabb out = box;
  if (out.empty()) return out;
  out.min.array() -= margin_m;
  out.max.array() += margin_m;
  return out;
}

// The share of the source's blocks whose centres lie in the target's box (in the target's
// frame: the box of its blocks, not the larger world box of that box turned).
double blocksInside(const manifold::Patch& source, const manifold::Patch& target) {
  if (source.tsdf.numBlocks() == 0) return 0.0;
  const Transform T_target_source = target.T_world_patch.inverse() * source.T_world_patch;
  const Vec3d half_block = Vec3d::Constant(0.5 * source.tsdf.blockSize());
  std::size_t inside = 0;
  for (const auto& [index, block] : source.tsdf.blocks())
    inside += target.bounds_patch.contains(T_target_source *
                                           (source.tsdf.blockOrigin(index) + half_block));
  return double(inside) / double(source.tsdf.numBlocks());
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The nearest rigid transform: products of many corrections drift away from orthonormal
// (each product roughly triples the error of its factors) unless they are projected back.
Transform rigidified(const Transform& T) {
  Transform out = Transform::Identity();
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  out.translation() = T.translation();
  return out;
}

// A copy of the patch with only the blocks that overlap a world box.
std::unique_ptr<manifold::Patch> croppedCopy(const manifold::Patch& patch, const Aabb& box_world) {
  auto out =
      std::make_unique<manifold::Patch>(patch.key, patch.T_world_patch, patch.tsdf.voxelSize());
  out->active = patch.active;
  out->lifetime = patch.lifetime;
  const Aabb box_patch = box_world.transformed(patch.T_world_patch.inverse());
  for (const auto& [index, block] : patch.tsdf.blocks()) {
    Aabb block_box;
    block_box.min = patch.tsdf.blockOrigin(index);
    block_box.max = block_box.min + Vec3d::Constant(patch.tsdf.blockSize());
    if (!block_box.intersection(box_patch).empty())
      out->tsdf.insertBlock(index, std::make_unique<tsdf::Block>(*block));
  }
  out->bounds_patch = out->tsdf.bounds();
  return out;
}

}  // namespace

bool PatchAlignerConfig::isValid(std::string* error) const {
  if (!sampling.isValid(error) || !icp.isValid(error) || !graph.isValid(error)) return false;
  if (!(target_margin_m >= 0.0) || !std::isfinite(target_margin_m))
    return fail(error, "target_margin_m must be finite and >= 0");
  if (!(max_inlier_rmse_m > 0.0)) return fail(error, "max_inlier_rmse_m must be > 0");
  if (!(max_correction_rad > 0.0)) return fail(error, "max_correction_rad must be > 0");
  if (!(fuse_min_overlap_fraction >= 0.0 && fuse_min_overlap_fraction <= 1.0))
    return fail(error, "fuse_min_overlap_fraction must be in [0, 1]");
  if (reference.min_own_patch_gap < 1)
    return fail(error, "reference.min_own_patch_gap must be >= 1");
  if (!(reference.min_overlap_m3 >= 0.0) || !(reference.min_overlap_fraction >= 0.0))
    return fail(error, "reference overlaps must be >= 0");
  return true;
}

const char* toString(AlignmentOutcome outcome) {
  switch (outcome) {
    case AlignmentOutcome::kNoReference:
      return "no reference";
    case AlignmentOutcome::kIcpFailed:
      return "ICP failed";
    case AlignmentOutcome::kRejected:
      return "rejected";
    case AlignmentOutcome::kCorrected:
      return "corrected";
    case AlignmentOutcome::kFused:
      return "fused";
  }
  return "unknown";
}

PatchAligner::PatchAligner(PatchAlignerConfig config)
    : config_(std::move(config)), graph_(config_.graph) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument("patch aligner config: " + error);
}

AlignmentJob PatchAligner::prepare(manifold::ManifoldMap& map, const PatchKey& key,
                                   const Transform& T_applied) const {
  manifold::Patch* candidate = map.privateMap().find(key);
  if (candidate == nullptr || candidate->active)
    throw std::invalid_argument("patch alignment: the candidate is not a terminated own patch");
  const auto start = std::chrono::steady_clock::now();
  AlignmentJob job;
  job.candidate_key = key;
  job.T_world_patch_before = rigidified(T_applied.inverse() * candidate->T_world_patch);
  // Algorithm 1: "Correct P_i by T_corr".
  candidate->T_world_patch = rigidified(T_corr_ * job.T_world_patch_before);
  const std::vector<ReferenceMatch> overlapping =
      findOverlappingPatches(map, *candidate, config_.reference);
  if (!overlapping.empty()) job.reference = overlapping.front();
  job.candidate = std::make_unique<manifold::Patch>(*candidate);
  if (config_.target_all_overlapping) {
    const Aabb box = grown(candidate->worldBounds(), config_.target_margin_m);
    for (std::size_t i = 1; i < overlapping.size(); ++i) {
      const ReferenceMatch& m = overlapping[i];
      const manifold::Patch* p = m.own ? map.privateMap().find(m.key) : map.publicMap().find(m.key);
      job.context.push_back(croppedCopy(*p, box));
    }
  }
  if (job.reference) {
    const manifold::Patch* reference = job.reference->own
                                           ? map.privateMap().find(job.reference->key)
                                           : map.publicMap().find(job.reference->key);
    job.reference_patch = std::make_unique<manifold::Patch>(*reference);
    job.reference_generation = reference->tsdf.generation();
  }
  if (config_.pose_graph) job.graph = graph_;
  job.prepare_time_s = secondsSince(start);
  return job;
}

AlignmentResult PatchAligner::compute(AlignmentJob job) const {
  const auto start = std::chrono::steady_clock::now();
  AlignmentResult result;
  AlignmentRecord& record = result.record;
  record.candidate = job.candidate_key;
  record.reference = job.reference;
  result.reference_generation = job.reference_generation;
  record.T_world_patch_before = job.T_world_patch_before;
  const manifold::Patch& candidate = *job.candidate;
  record.T_world_patch_after = candidate.T_world_patch;
  if (job.reference) {
    const manifold::Patch& reference = *job.reference_patch;
    // "Extract the surfaces of each part in the overlapping area using marching cubes".
    const Aabb overlap = job.reference->overlap_world;
    const PointCloud source_patch = surfaceSamplesInWorldBox(candidate, overlap, config_.sampling);
    PointCloud target_world =
        transformed(surfaceSamplesInWorldBox(reference, grown(overlap, config_.target_margin_m),
                                             config_.sampling),
                    reference.T_world_patch);
    for (const std::unique_ptr<manifold::Patch>& other : job.context) {
      const Aabb other_overlap = candidate.worldBounds().intersection(other->worldBounds());
      const PointCloud more =
          transformed(surfaceSamplesInWorldBox(
                          *other, grown(other_overlap, config_.target_margin_m), config_.sampling),
                      other->T_world_patch);
      target_world.points.insert(target_world.points.end(), more.points.begin(), more.points.end());
      target_world.normals.insert(target_world.normals.end(), more.normals.begin(),
                                  more.normals.end());
    }
    record.source_points = source_patch.size();
    record.target_points = target_world.size();
    // "Compute the correction transform T_W<-W' by ICP" (source in the candidate's frame,
    // target in the world frame, from the pre-corrected pose).
    record.icp = alignPointToPlane(source_patch, IcpTarget(target_world), candidate.T_world_patch,
                                   config_.icp);
    const Transform T_correction =
        rigidified(record.icp.T_target_source * candidate.T_world_patch.inverse());
    const bool trusted =
        record.icp.inlier_rmse_m <= config_.max_inlier_rmse_m &&
        Eigen::AngleAxisd(T_correction.linear()).angle() <= config_.max_correction_rad;
    record.outcome = !record.icp.ok() ? AlignmentOutcome::kIcpFailed
                     : trusted        ? AlignmentOutcome::kCorrected
                                      : AlignmentOutcome::kRejected;
    if (record.outcome == AlignmentOutcome::kCorrected) {
      record.T_correction = T_correction;
      record.T_world_patch_after = rigidified(record.icp.T_target_source);
      job.candidate->T_world_patch = record.T_world_patch_after;
      // "If P_i and P_j have enough overlap then fuse P_i into P_j".
      if (config_.fuse && job.reference->own &&
          blocksInside(*job.candidate, reference) >= config_.fuse_min_overlap_fraction) {
        record.fusion = fusePatch(*job.candidate, *job.reference_patch, config_.fusion);
        result.fused_reference = std::move(job.reference_patch);
        record.outcome = AlignmentOutcome::kFused;
      }
    }
  }
  if (config_.pose_graph) {
    PatchPoseGraph& graph = job.graph;
    graph.addPatch(record.candidate, record.T_world_patch_before, record.T_world_patch_after);
    if (record.outcome == AlignmentOutcome::kCorrected ||
        record.outcome == AlignmentOutcome::kFused) {
      const ReferenceMatch& reference = *job.reference;
      const Transform& T_world_reference =
          result.fused_reference ? result.fused_reference->T_world_patch
                                 : job.reference_patch->T_world_patch;
      if (reference.own && graph.contains(reference.key))
        graph.addRevisit(reference.key, record.candidate,
                         T_world_reference.inverse() * record.T_world_patch_after);
      else
        graph.addAnchor(record.candidate, record.T_world_patch_after);
      record.graph_solve = graph.optimize();
      record.T_world_patch_after = graph.node(record.candidate).T_world_patch;
    }
    result.graph = std::move(graph);
  }
  record.compute_time_s = secondsSince(start);
  record.map_thread_time_s = job.prepare_time_s;
  return result;
}

AlignmentRecord PatchAligner::apply(manifold::ManifoldMap& map, AlignmentResult result) {
  const auto start = std::chrono::steady_clock::now();
  AlignmentRecord& record = result.record;
  if (config_.pose_graph) graph_ = std::move(result.graph);
  manifold::Patch* candidate = map.privateMap().find(record.candidate);
  if (candidate == nullptr) return record;  // deleted meanwhile
  if (record.outcome == AlignmentOutcome::kCorrected ||
      record.outcome == AlignmentOutcome::kFused) {
    candidate->T_world_patch = record.T_world_patch_after;
    T_corr_ = rigidified(record.T_correction * T_corr_);  // T_corr <- T_W<-W' T_corr
  }
  if (record.outcome == AlignmentOutcome::kFused) {
    const manifold::Patch* reference = map.privateMap().find(record.reference->key);
    const bool unchanged =
        reference != nullptr && !reference->active &&
        reference->tsdf.generation() == result.reference_generation &&
        reference->T_world_patch.matrix() == result.fused_reference->T_world_patch.matrix();
    if (unchanged) {
      map.privateMap().insert(std::move(result.fused_reference));
      map.privateMap().erase(record.candidate);
    } else {
      record.outcome = AlignmentOutcome::kCorrected;
      record.fusion = {};
    }
  }
  if (config_.pose_graph) {
    // Every own patch where the graph puts it; T_corr is the newest patch's correction.
    for (const PatchPoseGraph::Node& node : graph_.nodes()) {
      corrections_.set(node.key, node.T_world_patch * node.T_world_patch_raw.inverse());
      manifold::Patch* patch = map.privateMap().find(node.key);
      if (patch == nullptr || patch->active ||
          patch->T_world_patch.matrix() == node.T_world_patch.matrix())
        continue;
      patch->T_world_patch = node.T_world_patch;
      if (node.key != record.candidate) record.moved_patches.push_back(node.key);
    }
    if (record.graph_solve.solved) T_corr_ = graph_.correctionOf(record.candidate);
  } else {
    corrections_.set(record.candidate,
                     record.T_world_patch_after * record.T_world_patch_before.inverse());
  }
  record.T_corr = T_corr_;
  record.map_thread_time_s += secondsSince(start);
  return record;
}

void PatchAligner::changeFrame(const Transform& T_new_old) {
  T_corr_ = rigidified(T_new_old * T_corr_ * T_new_old.inverse());
  corrections_.changeFrame(T_new_old);
  graph_.changeFrame(T_new_old);
}

AlignmentRecord PatchAligner::align(manifold::ManifoldMap& map, const PatchKey& candidate,
                                    const Transform& T_applied) {
  return apply(map, compute(prepare(map, candidate, T_applied)));
}

}  // namespace hobos::align
