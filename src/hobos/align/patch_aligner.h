#pragma once
// Algorithm 1 of paper 000 (Section IV-C), the patch alignment procedure:
//
//   T_corr is initialized to the identity;
//   foreach new candidate patch P_i:
//     correct P_i by T_corr;
//     find the best reference patch P_j with AABB;           (reference_search.h)
//     extract the surfaces of both in the overlapping area;  (surface_samples.h)
//     compute the correction T_W<-W' by ICP;                 (icp.h)
//     if ICP converges:
//       correct P_i by T_W<-W';  T_corr <- T_W<-W' T_corr;
//       if P_i and P_j overlap enough: fuse P_i into P_j and delete P_i  (patch_fusion.h)
//
// This only corrects the map afterwards ("posterior" corrections); localization is not
// changed. Algorithm 1 never moves a patch again once it is aligned; with `pose_graph` (the
// default) every alignment also enters a pose graph over this robot's patches
// (patch_pose_graph.h), whose solution moves the earlier patches too, and T_corr is the
// newest patch's correction. A patch is fused only into this robot's own patches: the other robots' patches
// belong to them (they change them and send them), so a public reference only corrects the
// candidate's pose.
//
// One alignment is split in three so that the expensive middle can run beside mapping
// (align_worker.h): prepare() and apply() touch the map and must run where the map is
// written; compute() works on copies and may run on any thread. align() runs all three.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/align/icp.h"
#include "hobos/align/patch_fusion.h"
#include "hobos/align/patch_pose_graph.h"
#include "hobos/align/reference_search.h"
#include "hobos/align/surface_samples.h"
#include "hobos/align/trajectory_correction.h"
#include "hobos/manifold/manifold_map.h"

namespace hobos::align {

struct PatchAlignerConfig {
  ReferenceSearchConfig reference;
  SurfaceSamplingConfig sampling{.min_weight = 1e-6f, .downsample_cell_m = 0.05};
  // ICP as icp.h, but with at least 40% of the candidate's samples in the overlap on the
  // reference's surface: a revisit along the same way sees the same surfaces (70-99% in the
  // storage double loop, docs/benchmarks.md), while the other side of a rack of shelves or a
  // row of repeated bays matches a little of everything.
  IcpConfig icp{.min_fitness = 0.4};
  // The ICP target: the reference's surfaces only (the paper), or those of every patch that
  // overlaps the candidate enough, each in its overlap with it (the map around the candidate,
  // not one patch of it; the candidate is still fused into the reference only).
  bool target_all_overlapping = false;
  // The reference is sampled in the overlap grown by this margin, so that points of a
  // drifted candidate still find their surface (ICP's largest correspondence distance).
  double target_margin_m = 0.5;
  // A converged ICP is not trusted when its inliers lie farther than this from the reference
  // surface (RMS: two views of different surfaces that happen to converge), or when its
  // correction turns the patch by more than max_correction_rad: the heading of odometry drifts
  // by a few degrees between revisits, and larger turns are repetitive structure (a row of
  // racks, of pillars) matched to the wrong copy.
  double max_inlier_rmse_m = 0.03;
  double max_correction_rad = 0.087;  // 5 degrees
  bool fuse = true;
  // Fusion needs this share of the corrected candidate's blocks inside the reference's box.
  double fuse_min_overlap_fraction = 0.5;
  FusionConfig fusion;
  // Correct the past too (HOBOS; false: Algorithm 1 as the paper has it).
  bool pose_graph = true;
  PatchPoseGraphConfig graph;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

enum class AlignmentOutcome : std::uint8_t {
  kNoReference,  // no patch overlaps enough: the patch keeps its pre-corrected pose
  kIcpFailed,    // ICP failed: the patch keeps its pre-corrected pose
  kRejected,     // ICP converged but was not trusted (see max_inlier_rmse_m): idem
  kCorrected,    // the patch was moved by the ICP correction
  kFused,        // corrected, then fused into its (own) reference and deleted
};
[[nodiscard]] const char* toString(AlignmentOutcome outcome);

// What happened to one candidate.
struct AlignmentRecord {
  PatchKey candidate;
  std::optional<ReferenceMatch> reference;
  AlignmentOutcome outcome = AlignmentOutcome::kNoReference;
  IcpResult icp;                                           // meaningful when there is a reference
  std::size_t source_points = 0, target_points = 0;        // surface samples given to ICP
  Transform T_world_patch_before = Transform::Identity();  // odometry pose at termination
  Transform T_world_patch_after = Transform::Identity();   // pose of its data after alignment
  Transform T_correction = Transform::Identity();          // T_W<-W' of ICP (identity if none)
  Transform T_corr = Transform::Identity();                // the accumulated correction after it
  FusionStats fusion;
  // With pose_graph: the solve this alignment triggered, and the other own patches it moved.
  PoseGraphSolve graph_solve;
  std::vector<PatchKey> moved_patches;
  // Wall clock, for benchmarks: on the worker (sampling, ICP and fusion), and on the map's
  // thread (prepare: pre-correction, reference search and the copies; apply).
  double compute_time_s = 0.0;
  double map_thread_time_s = 0.0;
};

// The copies one alignment works on (made by prepare()).
struct AlignmentJob {
  PatchKey candidate_key;
  Transform T_world_patch_before = Transform::Identity();
  std::unique_ptr<manifold::Patch> candidate;  // pre-corrected by T_corr
  std::optional<ReferenceMatch> reference;
  std::unique_ptr<manifold::Patch> reference_patch;
  std::uint64_t reference_generation = 0;  // of the original, to detect a change meanwhile
  double prepare_time_s = 0.0;
  // With target_all_overlapping: the other overlapping patches, cropped to the candidate's box.
  std::vector<std::unique_ptr<manifold::Patch>> context;
  PatchPoseGraph graph;  // with pose_graph: a copy, which compute() extends and solves
};

struct AlignmentResult {
  AlignmentRecord record;
  std::unique_ptr<manifold::Patch> fused_reference;  // the reference with the candidate in it
  std::uint64_t reference_generation = 0;            // of the reference that was copied
  PatchPoseGraph graph;                              // with pose_graph: the solved graph
};

class PatchAligner {
 public:
  // Throws std::invalid_argument on an invalid config.
  explicit PatchAligner(PatchAlignerConfig config = {});

  [[nodiscard]] const PatchAlignerConfig& config() const { return config_; }
  // T_corr: every correction so far, combined.
  [[nodiscard]] const Transform& T_corr() const { return T_corr_; }
  // The correction of every patch aligned so far (trajectory_correction.h).
  [[nodiscard]] const PatchCorrections& corrections() const { return corrections_; }
  [[nodiscard]] const PatchPoseGraph& graph() const { return graph_; }

  // Pre-corrects the candidate (a terminated patch of the private map) by T_corr, finds its
  // reference and copies both. `T_applied` is the correction its pose carries already (a robot
  // that maps with its corrected pose, T_corr when the patch was made): its odometry pose is
  // T_applied^-1 T_world_patch. Throws std::invalid_argument if the candidate is not a
  // terminated private patch.
  [[nodiscard]] AlignmentJob prepare(manifold::ManifoldMap& map, const PatchKey& candidate,
                                     const Transform& T_applied = Transform::Identity()) const;
  // Samples the surfaces, runs ICP and fuses, on the job's copies only.
  [[nodiscard]] AlignmentResult compute(AlignmentJob job) const;
  // Moves (or fuses and deletes) the candidate, moves the patches the pose graph moved and
  // updates T_corr. A candidate deleted
  // meanwhile is skipped; a reference changed meanwhile is not fused into (the candidate is
  // still corrected).
  AlignmentRecord apply(manifold::ManifoldMap& map, AlignmentResult result);

  // The map was re-expressed by T_new_old (co-localization): T_corr, a correction in the old
  // frame, becomes T_new_old T_corr T_new_old^-1; so do the corrections, and the graph moves.
  void changeFrame(const Transform& T_new_old);

  // prepare, compute and apply at once.
  AlignmentRecord align(manifold::ManifoldMap& map, const PatchKey& candidate,
                        const Transform& T_applied = Transform::Identity());

 private:
  PatchAlignerConfig config_;
  Transform T_corr_ = Transform::Identity();
  PatchCorrections corrections_;
  PatchPoseGraph graph_;
};

}  // namespace hobos::align
