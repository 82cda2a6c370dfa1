#include "hobos/align/patch_pose_graph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace hobos::align {

namespace {

bool fail(std::string* error, const std::string& reason) {
  if (error) *error = reason;
  return false;
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool nonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// r = W [t; 2 v] of E = Z^-1 T_a^-1 T_b, for T_a and T_b as (translation, quaternion) blocks.
struct RelativePoseResidual {
  RelativePoseResidual(const Transform& Z, double sigma_m, double sigma_rad)
      : q_z(Z.linear()), t_z(Z.translation()), w_t(1.0 / sigma_m), w_r(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* t_a, const T* q_a, const T* t_b, const T* q_b, T* r) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(t_a), tb(t_b);
    const Eigen::Map<const Eigen::Quaternion<T>> qa(q_a), qb(q_b);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    return error(qa_inv * (tb - ta), qa_inv * qb, r);
  }

  // The error of an estimated relative pose (t_ab, q_ab) against Z.
  template <typename T>
  bool error(const Eigen::Matrix<T, 3, 1>& t_ab, const Eigen::Quaternion<T>& q_ab, T* r) const {
    const Eigen::Quaternion<T> qz_inv = q_z.conjugate().cast<T>();
    const Eigen::Matrix<T, 3, 1> t_err = qz_inv * (t_ab - t_z.cast<T>());
    const Eigen::Quaternion<T> q_err = qz_inv * q_ab;
    for (int k = 0; k < 3; ++k) {
      r[k] = T(w_t) * t_err[k];
      r[3 + k] = T(2.0 * w_r) * q_err.vec()[k];
    }
    return true;
  }

  Eigen::Quaterniond q_z;
  Vec3d t_z;
  double w_t, w_r;
};

// The same with T_a = I (an anchor: a pose measured in the world frame).
struct AbsolutePoseResidual {
  template <typename T>
  bool operator()(const T* t_b, const T* q_b, T* r) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> tb(t_b);
    const Eigen::Map<const Eigen::Quaternion<T>> qb(q_b);
    return relative.error(Eigen::Matrix<T, 3, 1>(tb), Eigen::Quaternion<T>(qb), r);
  }
  RelativePoseResidual relative;
};

Transform rigid(const Vec3d& t, const Eigen::Quaterniond& q) {
  Transform out = Transform::Identity();
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = t;
  return out;
}

}  // namespace

bool PatchPoseGraphConfig::isValid(std::string* error) const {
  if (!positive(odometry_sigma_m) || !nonNegative(odometry_sigma_per_m))
    return fail(error, "pose graph: odometry_sigma_m must be > 0, odometry_sigma_per_m >= 0");
  if (!positive(odometry_sigma_rad) || !nonNegative(odometry_sigma_rad_per_sqrt_m))
    return fail(error,
                "pose graph: odometry_sigma_rad must be > 0, odometry_sigma_rad_per_sqrt_m >= 0");
  if (!positive(match_sigma_m) || !positive(match_sigma_rad))
    return fail(error, "pose graph: match sigmas must be > 0");
  if (!nonNegative(anchor_extra_sigma_m) || !nonNegative(anchor_extra_sigma_rad))
    return fail(error, "pose graph: anchor_extra sigmas must be >= 0");
  if (!nonNegative(match_robust_scale))
    return fail(error, "pose graph: match_robust_scale must be >= 0");
  if (max_iterations < 1) return fail(error, "pose graph: max_iterations must be >= 1");
  return true;
}

PatchPoseGraph::PatchPoseGraph(PatchPoseGraphConfig config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
}

std::size_t PatchPoseGraph::indexOf(const PatchKey& key) const {
  const auto it = index_.find(key);
  if (it == index_.end())
    throw std::invalid_argument("pose graph: patch " + std::to_string(key.robot) + "/" +
                                std::to_string(key.patch) + " is not a node");
  return it->second;
}

const PatchPoseGraph::Node& PatchPoseGraph::node(const PatchKey& key) const {
  return nodes_[indexOf(key)];
}

Transform PatchPoseGraph::correctionOf(const PatchKey& key) const {
  const Node& n = node(key);
  return n.T_world_patch * n.T_world_patch_raw.inverse();
}

void PatchPoseGraph::addPatch(const PatchKey& key, const Transform& T_world_patch_raw,
                              const Transform& T_world_patch_initial) {
  if (index_.contains(key)) throw std::invalid_argument("pose graph: patch added twice");
  if (!nodes_.empty()) {
    const Node& previous = nodes_.back();
    Edge edge;
    edge.kind = EdgeKind::kOdometry;
    edge.from = nodes_.size() - 1;
    edge.to = nodes_.size();
    edge.T_from_to = previous.T_world_patch_raw.inverse() * T_world_patch_raw;
    const double d = edge.T_from_to.translation().norm();
    edge.sigma_m = config_.odometry_sigma_m + config_.odometry_sigma_per_m * d;
    edge.sigma_rad =
        config_.odometry_sigma_rad + config_.odometry_sigma_rad_per_sqrt_m * std::sqrt(d);
    edges_.push_back(edge);
  }
  index_[key] = nodes_.size();
  nodes_.push_back({key, T_world_patch_raw, T_world_patch_initial});
}

void PatchPoseGraph::addRevisit(const PatchKey& reference, const PatchKey& patch,
                                const Transform& T_reference_patch) {
  edges_.push_back({EdgeKind::kRevisit, indexOf(reference), indexOf(patch), T_reference_patch,
                    config_.match_sigma_m, config_.match_sigma_rad});
}

void PatchPoseGraph::addAnchor(const PatchKey& patch, const Transform& T_world_patch) {
  edges_.push_back({EdgeKind::kAnchor, 0, indexOf(patch), T_world_patch,
                    std::hypot(config_.match_sigma_m, config_.anchor_extra_sigma_m),
                    std::hypot(config_.match_sigma_rad, config_.anchor_extra_sigma_rad)});
}

PoseGraphSolve PatchPoseGraph::optimize() {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphSolve out;
  if (nodes_.size() < 2) return out;
  // Parameter blocks: translation (3) and quaternion (x, y, z, w: Eigen's order) per node.
  std::vector<double> t(3 * nodes_.size()), q(4 * nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Eigen::Map<Vec3d> translation(&t[3 * i]);
    Eigen::Map<Eigen::Quaterniond> rotation(&q[4 * i]);
    translation = nodes_[i].T_world_patch.translation();
    rotation = Eigen::Quaterniond(nodes_[i].T_world_patch.linear()).normalized();
  }
  ceres::Problem problem;
  for (const Edge& e : edges_) {
    const RelativePoseResidual relative(e.T_from_to, e.sigma_m, e.sigma_rad);
    ceres::LossFunction* loss = e.kind != EdgeKind::kOdometry && config_.match_robust_scale > 0
                                    ? new ceres::CauchyLoss(config_.match_robust_scale)
                                    : nullptr;
    if (e.kind == EdgeKind::kAnchor) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AbsolutePoseResidual, 6, 3, 4>(
                                   new AbsolutePoseResidual{relative}),
                               loss, &t[3 * e.to], &q[4 * e.to]);
    } else {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseResidual, 6, 3, 4, 3, 4>(
                                   new RelativePoseResidual(relative)),
                               loss, &t[3 * e.from], &q[4 * e.from], &t[3 * e.to], &q[4 * e.to]);
    }
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!problem.HasParameterBlock(&q[4 * i])) continue;
    problem.SetManifold(&q[4 * i], new ceres::EigenQuaternionManifold);
  }
  problem.SetParameterBlockConstant(&t[0]);
  problem.SetParameterBlockConstant(&q[0]);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = config_.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.iterations = int(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.solved = summary.IsSolutionUsable() && std::isfinite(summary.final_cost) &&
               std::all_of(t.begin(), t.end(), [](double x) { return std::isfinite(x); }) &&
               std::all_of(q.begin(), q.end(), [](double x) { return std::isfinite(x); });
  if (out.solved) {
    for (std::size_t i = 1; i < nodes_.size(); ++i)
      nodes_[i].T_world_patch = rigid(Eigen::Map<const Vec3d>(&t[3 * i]),
                                      Eigen::Map<const Eigen::Quaterniond>(&q[4 * i]));
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void PatchPoseGraph::changeFrame(const Transform& T_new_old) {
  for (Node& n : nodes_) {
    n.T_world_patch = T_new_old * n.T_world_patch;
    n.T_world_patch_raw = T_new_old * n.T_world_patch_raw;
  }
  for (Edge& e : edges_)
    if (e.kind == EdgeKind::kAnchor) e.T_from_to = T_new_old * e.T_from_to;
}

}  // namespace hobos::align
