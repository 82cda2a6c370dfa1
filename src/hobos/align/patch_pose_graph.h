#pragma once
// A pose graph over one robot's patches, so that a revisit corrects the past too.
//
// Algorithm 1 (paper 000, Section IV-C) corrects a patch and everything mapped after it, but
// never the patches before it: when the second lap of a loop closes on the first, the first
// lap keeps its drift, and the second inherits it where it closes. HOBOS can instead keep
// every patch as a node and every measurement as an edge:
//   - odometry: consecutive patches, T_a^-1 T_b as odometry measured it (raw poses), with
//     errors that grow with the distance between them;
//   - revisit: ICP put the candidate b at T_ab in the frame of an own reference patch a;
//   - anchor: ICP put the candidate at T_world_b against another robot's patch, whose pose
//     this robot does not estimate;
// and solve for the patch poses that disagree least with all of them (nonlinear least
// squares on SE(3), Ceres), the first patch held fixed. Revisit and anchor edges get a robust
// (Cauchy) loss, so one wrong match bends the graph less than it would alone.
//
// Each edge's residual is the 6-vector r = W [t; 2 v] of the error E = Z^-1 T_a^-1 T_b
// (translation t, unit quaternion (w, v)), W = diag(1/sigma_t, 1/sigma_r), where Z is the
// measurement and T_a, T_b the estimated poses (T_a = I for an anchor).
//
// The correction of a patch, C = T_world_patch T_world_patch_raw^-1, maps what was estimated
// in it (its robot poses) to where the graph puts it (trajectory_correction.h).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/core/types.h"

namespace hobos::align {

struct PatchPoseGraphConfig {
  // Odometry between two patches d metres apart: sigma_t = t0 + t1 d, sigma_r = r1 sqrt(d) + r0
  // (a wheel-odometry error model: scale errors grow with the distance, heading as a random
  // walk). The defaults are deliberately loose (2%, 1 degree per sqrt(m)).
  double odometry_sigma_m = 0.01;
  double odometry_sigma_per_m = 0.02;
  double odometry_sigma_rad = 0.002;
  double odometry_sigma_rad_per_sqrt_m = 0.0175;
  // A converged ICP between surfaces sampled at 5 cm (inlier RMSE <= 3 cm).
  double match_sigma_m = 0.02;
  double match_sigma_rad = 0.0035;  // 0.2 degree
  // An anchor also carries the other robot's error on its own patch (its drift since it last
  // knew where it was), which this robot cannot know: added to the match's, in quadrature.
  // The defaults are odometry's error over a few tens of metres. With 0 (a public patch is
  // as certain as ICP), a robot takes over the other's drift whole (docs/benchmarks.md).
  double anchor_extra_sigma_m = 0.5;
  double anchor_extra_sigma_rad = 0.087;  // 5 degrees
  // Cauchy loss on revisit and anchor edges, at this many sigmas (0: plain least squares).
  double match_robust_scale = 3.0;
  int max_iterations = 50;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// What one solve did.
struct PoseGraphSolve {
  bool solved = false;  // Ceres reported a usable solution
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  double time_s = 0.0;
};

class PatchPoseGraph {
 public:
  enum class EdgeKind : std::uint8_t { kOdometry, kRevisit, kAnchor };
  struct Node {
    PatchKey key;
    Transform T_world_patch_raw = Transform::Identity();  // as odometry put it
    Transform T_world_patch = Transform::Identity();      // the estimate
  };
  struct Edge {
    EdgeKind kind = EdgeKind::kOdometry;
    std::size_t from = 0, to = 0;                 // node indices (from unused for an anchor)
    Transform T_from_to = Transform::Identity();  // the measurement Z
    double sigma_m = 1.0, sigma_rad = 1.0;
  };

  explicit PatchPoseGraph(PatchPoseGraphConfig config = {});

  // A new patch, after the previous one (with an odometry edge from it), starting at
  // T_world_patch_initial. Throws std::invalid_argument if the key is already a node.
  void addPatch(const PatchKey& key, const Transform& T_world_patch_raw,
                const Transform& T_world_patch_initial);
  // ICP put `patch` at T_reference_patch in the frame of the own patch `reference`.
  // Throws std::invalid_argument if either is not a node.
  void addRevisit(const PatchKey& reference, const PatchKey& patch,
                  const Transform& T_reference_patch);
  // ICP put `patch` at T_world_patch against a patch this robot does not estimate.
  void addAnchor(const PatchKey& patch, const Transform& T_world_patch);

  // Moves every node but the first to the least-squares poses. Unchanged if Ceres fails.
  PoseGraphSolve optimize();

  // Re-expresses the graph in another frame (co-localization): T <- T_new_old T.
  void changeFrame(const Transform& T_new_old);

  [[nodiscard]] bool contains(const PatchKey& key) const { return index_.contains(key); }
  [[nodiscard]] const Node& node(const PatchKey& key) const;
  [[nodiscard]] const std::vector<Node>& nodes() const { return nodes_; }
  [[nodiscard]] const std::vector<Edge>& edges() const { return edges_; }
  // C = T_world_patch T_world_patch_raw^-1 of a node.
  [[nodiscard]] Transform correctionOf(const PatchKey& key) const;
  [[nodiscard]] const PatchPoseGraphConfig& config() const { return config_; }

 private:
  std::size_t indexOf(const PatchKey& key) const;

  PatchPoseGraphConfig config_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::map<PatchKey, std::size_t> index_;
};

}  // namespace hobos::align
