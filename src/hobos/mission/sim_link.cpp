#include "hobos/mission/sim_link.h"

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "hobos/core/error.h"

namespace hobos::net {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NetStats, frames_dropped, frames_accepted, frames_sent,
                                   bytes_sent, discoveries_proactive, discoveries_on_demand,
                                   messages_originated, messages_relayed, messages_delivered,
                                   duplicates_dropped, third_hop_refused, queue_expired, resends,
                                   fleet_items_sent, fleet_item_bytes_sent, fleet_items_requested,
                                   fleet_items_received, fleet_duplicates, positions_sent,
                                   position_bytes_sent, positions_stale)
}  // namespace hobos::net

namespace hobos::agent {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FleetLinkStats, patch_versions_published, patch_bytes_published,
                                   grids_published, grid_bytes_published, positions_published,
                                   patch_versions_received, patch_bytes_received, grids_received,
                                   grid_bytes_received, positions_received, rejected, duplicates)
}  // namespace hobos::agent

namespace hobos::mission {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PatchTraffic, patches, updates, update_bytes, raw_bytes,
                                   whole_bytes, later_updates, later_update_bytes, later_raw_bytes,
                                   later_whole_bytes)

namespace {

using nlohmann::json;

enum class Kind { kHello = 1, kWelcome, kStep, kCommand, kReport };

const char* nameOf(Kind kind) {
  switch (kind) {
    case Kind::kHello:
      return "hello";
    case Kind::kWelcome:
      return "welcome";
    case Kind::kStep:
      return "step";
    case Kind::kCommand:
      return "command";
    case Kind::kReport:
      return "report";
  }
  return "?";
}

std::vector<std::uint8_t> pack(Kind kind, json body) {
  body["version"] = kSimLinkVersion;
  body["kind"] = int(kind);
  return json::to_msgpack(body);
}

template <typename T>
json blob(const std::vector<T>& values) {
  std::vector<std::uint8_t> bytes(values.size() * sizeof(T));
  if (!bytes.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return json::binary(std::move(bytes));
}

template <typename T>
std::vector<T> unblob(const json& j, const char* field) {
  const auto& bytes = j.at(field).get_binary();
  if (bytes.size() % sizeof(T) != 0)
    throw InputError(std::string(field) + " holds " + std::to_string(bytes.size()) +
                     " bytes, not a whole number of values");
  std::vector<T> values(bytes.size() / sizeof(T));
  // Plain values (floats, Eigen vectors of them, index triples) copied byte for byte.
  if (!values.empty()) std::memcpy(static_cast<void*>(values.data()), bytes.data(), bytes.size());
  return values;
}

double finite(const json& j, const char* field) {
  const double v = j.at(field).get<double>();
  if (!std::isfinite(v)) throw InputError(std::string(field) + " is not finite");
  return v;
}

json pose2d(const sim::Pose2d& p) { return json::array({p.x_m, p.y_m, p.yaw_rad}); }
sim::Pose2d pose2d(const json& j, const char* field) {
  const auto v = j.at(field).get<std::array<double, 3>>();
  for (const double x : v)
    if (!std::isfinite(x)) throw InputError(std::string(field) + " is not finite");
  return {v[0], v[1], v[2]};
}

json meshJson(const TriangleMesh& mesh) {
  return {{"vertices", blob(mesh.vertices)},
          {"colors", blob(mesh.colors)},
          {"triangles", blob(mesh.triangles)}};
}
TriangleMesh meshOf(const json& j) {
  TriangleMesh mesh;
  mesh.vertices = unblob<Vec3f>(j, "vertices");
  mesh.colors = unblob<Rgb8>(j, "colors");
  mesh.triangles = unblob<std::array<std::uint32_t, 3>>(j, "triangles");
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.vertices.size())
    throw InputError("a mesh with " + std::to_string(mesh.colors.size()) + " colours for " +
                     std::to_string(mesh.vertices.size()) + " vertices");
  for (const auto& t : mesh.triangles)
    for (const std::uint32_t v : t)
      if (v >= mesh.vertices.size()) throw InputError("a mesh triangle names a missing vertex");
  for (const Vec3f& v : mesh.vertices)
    if (!v.allFinite()) throw InputError("a mesh vertex is not finite");
  return mesh;
}

json transformJson(const Transform& T) {
  std::vector<double> v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(T.matrix()(r, c));
  return v;
}
Transform transformOf(const json& j) {
  const auto v = j.get<std::array<double, 12>>();
  Transform T = Transform::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = v[std::size_t(4 * r + c)];
  if (!T.matrix().allFinite()) throw InputError("a pose that is not finite");
  return T;
}

json alignmentJson(const align::AlignmentRecord& r) {
  json moved = json::array();
  for (const PatchKey& k : r.moved_patches) moved.push_back({k.robot, k.patch});
  json j = {{"candidate", {r.candidate.robot, r.candidate.patch}},
            {"outcome", int(r.outcome)},
            {"icp_status", int(r.icp.status)},
            {"fitness", r.icp.fitness},
            {"inlier_rmse_m", r.icp.inlier_rmse_m},
            {"T_correction", transformJson(r.T_correction)},
            {"T_corr", transformJson(r.T_corr)},
            {"compute_time_s", r.compute_time_s},
            {"map_thread_time_s", r.map_thread_time_s},
            {"graph_solve_s", r.graph_solve.time_s},
            {"moved_patches", moved}};
  if (r.reference)
    j["reference"] = {{"key", {r.reference->key.robot, r.reference->key.patch}},
                      {"own", r.reference->own},
                      {"overlap_m3", r.reference->overlap_m3},
                      {"overlap_fraction", r.reference->overlap_fraction}};
  return j;
}

PatchKey patchKeyOf(const json& j) {
  const auto v = j.get<std::array<std::uint32_t, 2>>();
  return {RobotId(v[0]), v[1]};
}

align::AlignmentRecord alignmentOf(const json& j) {
  align::AlignmentRecord r;
  r.candidate = patchKeyOf(j.at("candidate"));
  const int outcome = j.at("outcome").get<int>(), status = j.at("icp_status").get<int>();
  if (outcome < 0 || outcome > int(align::AlignmentOutcome::kFused) || status < 0 ||
      status > int(align::IcpStatus::kLowFitness))
    throw InputError("an alignment with an unknown outcome or ICP status");
  r.outcome = align::AlignmentOutcome(outcome);
  r.icp.status = align::IcpStatus(status);
  r.icp.fitness = finite(j, "fitness");
  r.icp.inlier_rmse_m = finite(j, "inlier_rmse_m");
  r.T_correction = transformOf(j.at("T_correction"));
  r.T_corr = transformOf(j.at("T_corr"));
  r.compute_time_s = finite(j, "compute_time_s");
  r.map_thread_time_s = finite(j, "map_thread_time_s");
  r.graph_solve.time_s = finite(j, "graph_solve_s");
  for (const json& k : j.at("moved_patches")) r.moved_patches.push_back(patchKeyOf(k));
  if (j.contains("reference")) {
    const json& ref = j.at("reference");
    r.reference =
        align::ReferenceMatch{patchKeyOf(ref.at("key")), ref.at("own").get<bool>(), Aabb{},
                              finite(ref, "overlap_m3"), finite(ref, "overlap_fraction")};
  }
  return r;
}

// Opens a frame: MessagePack, the version, the kind expected; errors name the source.
template <typename Decode>
auto unpack(std::span<const std::uint8_t> bytes, Kind kind, const std::string& source,
            Decode decode) {
  const std::string what = std::string("sim link ") + nameOf(kind) + " from " + source;
  json j;
  try {
    j = json::from_msgpack(bytes.begin(), bytes.end());
  } catch (const json::exception& e) {
    throw InputError(what + ": not a MessagePack frame (" + e.what() + ")");
  }
  try {
    if (!j.is_object()) throw InputError("not a map");
    if (const int version = j.at("version").get<int>(); version != kSimLinkVersion)
      throw InputError("version " + std::to_string(version) + ", this build speaks " +
                       std::to_string(kSimLinkVersion));
    if (const int got = j.at("kind").get<int>(); got != int(kind))
      throw InputError("a frame of kind " + std::to_string(got));
    return decode(j);
  } catch (const json::exception& e) {
    throw InputError(what + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

}  // namespace

std::vector<std::uint8_t> encode(const RobotHello& m) {
  return pack(Kind::kHello, {{"robot", m.robot}});
}

std::vector<std::uint8_t> encode(const RobotWelcome& m) {
  const PinholeIntrinsics& k = m.intrinsics;
  return pack(Kind::kWelcome,
              {{"world", m.world},
               {"robots", m.robots},
               {"incarnation", m.incarnation},
               {"box_min", {m.box_world.min.x(), m.box_world.min.y(), m.box_world.min.z()}},
               {"box_max", {m.box_world.max.x(), m.box_world.max.y(), m.box_world.max.z()}},
               {"odometry", pose2d(m.odometry)},
               {"floor_z_m", m.floor_z_m},
               {"camera_height_m", m.camera_height_m},
               {"view_height_m", m.view_height_m},
               {"intrinsics", {k.width_px, k.height_px, k.fx_px, k.fy_px, k.cx_px, k.cy_px}},
               {"step_ns", m.step_ns}});
}

std::vector<std::uint8_t> encode(const SimStep& m) {
  json j = {{"tick", m.tick},
            {"time_s", m.time_s},
            {"odometry", pose2d(m.odometry)},
            {"want_grid", m.want_grid},
            {"end", m.end}};
  if (m.depth)
    j["depth"] = {{"width_px", m.depth->width_px},
                  {"height_px", m.depth->height_px},
                  {"depth_m", blob(m.depth->depth_m)}};
  return pack(Kind::kStep, std::move(j));
}

std::vector<std::uint8_t> encode(const RobotCommand& m) {
  return pack(Kind::kCommand, {{"tick", m.tick},
                               {"v_mps", m.command.v_mps},
                               {"w_rps", m.command.w_rps},
                               {"planning_pose", pose2d(m.planning_pose)},
                               {"done", m.done},
                               {"explored_bits", json::binary(m.explored_bits)}});
}

std::vector<std::uint8_t> encode(const RobotReport& m) {
  std::vector<double> trajectory;  // time, then the 3 x 4 pose, row-major
  for (const StampedPose& p : m.corrected_trajectory) {
    trajectory.push_back(p.time_s);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) trajectory.push_back(p.T_world_robot.matrix()(r, c));
  }
  json alignments = json::array();
  for (const align::AlignmentRecord& r : m.alignments) alignments.push_back(alignmentJson(r));
  std::vector<std::uint32_t> keys;
  for (const PatchKey& k : m.public_patches) keys.insert(keys.end(), {k.robot, k.patch});
  return pack(Kind::kReport, {{"map_mesh", meshJson(m.map_mesh)},
                              {"own_mesh", meshJson(m.own_mesh)},
                              {"corrected_trajectory", blob(trajectory)},
                              {"alignments", alignments},
                              {"nbv_times_s", m.nbv_times_s},
                              {"views_planned", m.views_planned},
                              {"views_failed", m.views_failed},
                              {"done_reason", m.done_reason},
                              {"dropped_messages", m.dropped_messages},
                              {"node", m.node},
                              {"link", m.link},
                              {"versions_waiting", m.versions_waiting},
                              {"messages", m.messages},
                              {"message_bytes", m.message_bytes},
                              {"patches", m.patches},
                              {"public_patches", blob(keys)}});
}

RobotHello decodeHello(std::span<const std::uint8_t> bytes, const std::string& source) {
  return unpack(bytes, Kind::kHello, source,
                [](const json& j) { return RobotHello{j.at("robot").get<RobotId>()}; });
}

RobotWelcome decodeWelcome(std::span<const std::uint8_t> bytes, const std::string& source) {
  return unpack(bytes, Kind::kWelcome, source, [](const json& j) {
    RobotWelcome m;
    m.world = j.at("world").get<std::string>();
    m.robots = j.at("robots").get<int>();
    m.incarnation = j.at("incarnation").get<std::uint32_t>();
    const auto lo = j.at("box_min").get<std::array<double, 3>>();
    const auto hi = j.at("box_max").get<std::array<double, 3>>();
    m.box_world.min = Vec3d(lo[0], lo[1], lo[2]);
    m.box_world.max = Vec3d(hi[0], hi[1], hi[2]);
    if (!m.box_world.min.allFinite() || !m.box_world.max.allFinite() || m.box_world.empty())
      throw InputError("the box to explore is empty or not finite");
    m.odometry = pose2d(j, "odometry");
    m.floor_z_m = finite(j, "floor_z_m");
    m.camera_height_m = finite(j, "camera_height_m");
    m.view_height_m = finite(j, "view_height_m");
    const json& k = j.at("intrinsics");
    if (!k.is_array() || k.size() != 6) throw InputError("intrinsics: 6 values expected");
    m.intrinsics = {k[0].get<int>(),    k[1].get<int>(),    k[2].get<double>(),
                    k[3].get<double>(), k[4].get<double>(), k[5].get<double>()};
    std::string error;
    if (!m.intrinsics.isValid(&error)) throw InputError("intrinsics: " + error);
    m.step_ns = j.at("step_ns").get<std::int64_t>();
    if (m.robots < 1 || m.step_ns <= 0) throw InputError("robots and step_ns must be positive");
    return m;
  });
}

SimStep decodeStep(std::span<const std::uint8_t> bytes, const std::string& source) {
  return unpack(bytes, Kind::kStep, source, [](const json& j) {
    SimStep m;
    m.tick = j.at("tick").get<std::int64_t>();
    m.time_s = finite(j, "time_s");
    m.odometry = pose2d(j, "odometry");
    m.want_grid = j.at("want_grid").get<bool>();
    m.end = j.at("end").get<bool>();
    if (j.contains("depth")) {
      const json& d = j.at("depth");
      DepthImage image;
      image.width_px = d.at("width_px").get<int>();
      image.height_px = d.at("height_px").get<int>();
      image.depth_m = unblob<float>(d, "depth_m");
      if (image.width_px <= 0 || image.height_px <= 0 ||
          image.depth_m.size() != std::size_t(image.width_px) * std::size_t(image.height_px))
        throw InputError("a depth image whose size does not match its pixels");
      m.depth = std::move(image);
    }
    return m;
  });
}

RobotCommand decodeCommand(std::span<const std::uint8_t> bytes, const std::string& source) {
  return unpack(bytes, Kind::kCommand, source, [](const json& j) {
    RobotCommand m;
    m.tick = j.at("tick").get<std::int64_t>();
    m.command = {finite(j, "v_mps"), finite(j, "w_rps")};
    m.planning_pose = pose2d(j, "planning_pose");
    m.done = j.at("done").get<bool>();
    m.explored_bits = j.at("explored_bits").get_binary();
    return m;
  });
}

RobotReport decodeReport(std::span<const std::uint8_t> bytes, const std::string& source) {
  return unpack(bytes, Kind::kReport, source, [](const json& j) {
    RobotReport m;
    m.map_mesh = meshOf(j.at("map_mesh"));
    m.own_mesh = meshOf(j.at("own_mesh"));
    const auto trajectory = unblob<double>(j, "corrected_trajectory");
    if (trajectory.size() % 13 != 0) throw InputError("corrected_trajectory: 13 values a pose");
    for (std::size_t i = 0; i < trajectory.size(); i += 13) {
      Transform T = Transform::Identity();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) T.matrix()(r, c) = trajectory[i + 1 + std::size_t(4 * r + c)];
      m.corrected_trajectory.push_back({trajectory[i], T});
    }
    for (const json& a : j.at("alignments")) m.alignments.push_back(alignmentOf(a));
    m.nbv_times_s = j.at("nbv_times_s").get<std::vector<double>>();
    m.views_planned = j.at("views_planned").get<int>();
    m.views_failed = j.at("views_failed").get<int>();
    m.done_reason = j.at("done_reason").get<std::string>();
    m.dropped_messages = j.at("dropped_messages").get<std::uint64_t>();
    m.node = j.at("node").get<net::NetStats>();
    m.link = j.at("link").get<agent::FleetLinkStats>();
    m.versions_waiting = j.at("versions_waiting").get<std::uint64_t>();
    m.messages = j.at("messages").get<std::array<std::uint64_t, 4>>();
    m.message_bytes = j.at("message_bytes").get<std::uint64_t>();
    m.patches = j.at("patches").get<PatchTraffic>();
    const auto keys = unblob<std::uint32_t>(j, "public_patches");
    if (keys.size() % 2 != 0) throw InputError("public_patches: pairs of robot and patch");
    for (std::size_t i = 0; i < keys.size(); i += 2)
      m.public_patches.push_back({RobotId(keys[i]), keys[i + 1]});
    return m;
  });
}

}  // namespace hobos::mission
