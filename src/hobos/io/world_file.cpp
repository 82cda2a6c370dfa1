#include "hobos/io/world_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/world_loader.h"
#include "hobos/sim/world_generators.h"

namespace hobos::io {
namespace fs = std::filesystem;
namespace {

constexpr double kDefaultRobotRadius_m = 0.25;
// Heights above a robot's position at which its footprint is checked.
constexpr std::array<double, 4> kCheckHeights_m = {0.1, 0.3, 0.6, 1.0};
constexpr int kFootprintRays = 64;

std::string format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

// Reads YAML nodes of one file, naming file:line:column in every error.
class Reader {
 public:
  explicit Reader(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    failAt(node.Mark(), what);
  }
  [[noreturn]] void failAt(const YAML::Mark& mark, const std::string& what) const {
    std::string where = file_.string();
    if (mark.line >= 0)
      where.append(":")
          .append(std::to_string(mark.line + 1))
          .append(":")
          .append(std::to_string(mark.column + 1));
    throw InputError(where + ": " + what);
  }

  // The keys of a map, refusing any not in `allowed` and any repeated.
  void checkKeys(const YAML::Node& map, const std::string& what,
                 const std::vector<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, what + " must be a map");
    std::set<std::string> seen;
    for (const auto& entry : map) {
      const std::string key = entry.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string valid;
        for (const std::string& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
        fail(entry.first, "unknown key '" + key + "' in " + what + " (valid: " + valid + ")");
      }
      if (!seen.insert(key).second) fail(entry.first, "key '" + key + "' repeated in " + what);
    }
  }

  template <typename T>
  T scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a single value");
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, what + ": cannot read '" + node.Scalar() + "'");
    }
  }
  double number(const YAML::Node& node, const std::string& what) const {
    const double value = scalar<double>(node, what);
    if (!std::isfinite(value)) fail(node, what + " must be finite");
    return value;
  }
  std::string text(const YAML::Node& node, const std::string& what) const {
    const std::string value = scalar<std::string>(node, what);
    if (value.empty()) fail(node, what + " must not be empty");
    return value;
  }
  std::uint64_t seed(const YAML::Node& node) const {
    const std::string value = text(node, "seed");
    if (value.find_first_not_of("0123456789") != std::string::npos)
      fail(node, "seed must be a non-negative integer, got '" + value + "'");
    return scalar<std::uint64_t>(node, "seed");
  }
  // A sequence of `min_count` to 3 numbers as a point (missing coordinates are 0).
  Vec3d point(const YAML::Node& node, const std::string& what, std::size_t min_count) const {
    if (!node.IsSequence() || node.size() < min_count || node.size() > 3)
      fail(node, what + " must be a list of " +
                     (min_count == 3 ? std::string("3") : std::to_string(min_count) + " or 3") +
                     " numbers");
    Vec3d p = Vec3d::Zero();
    for (std::size_t i = 0; i < node.size(); ++i) p[int(i)] = number(node[i], what);
    return p;
  }
  fs::path path(const YAML::Node& node, const std::string& what) const {
    const fs::path p = text(node, what);
    return p.is_absolute() ? p : (file_.parent_path() / p).lexically_normal();
  }
  // yaw_deg or yaw_rad (at most one), 0 without either.
  double yaw(const YAML::Node& map, const std::string& what) const {
    if (map["yaw_deg"] && map["yaw_rad"]) fail(map, what + ": give yaw_deg or yaw_rad, not both");
    if (map["yaw_deg"]) return number(map["yaw_deg"], what + " yaw_deg") * M_PI / 180.0;
    if (map["yaw_rad"]) return number(map["yaw_rad"], what + " yaw_rad");
    return 0.0;
  }
  const fs::path& file() const { return file_; }

 private:
  fs::path file_;
};

std::vector<sim::RobotStart> readRobots(const Reader& in, const YAML::Node& list) {
  if (!list.IsSequence() || list.size() == 0) in.fail(list, "robots must be a non-empty list");
  std::vector<sim::RobotStart> robots;
  std::set<std::string> names;
  for (const YAML::Node& entry : list) {
    in.checkKeys(entry, "a robot", {"name", "position", "yaw_deg", "yaw_rad"});
    if (!entry["name"]) in.fail(entry, "a robot lacks its name");
    if (!entry["position"]) in.fail(entry, "a robot lacks its position");
    sim::RobotStart robot;
    robot.name = in.text(entry["name"], "robot name");
    if (!names.insert(robot.name).second)
      in.fail(entry["name"], "robot name '" + robot.name + "' used twice");
    robot.position_world = in.point(entry["position"], "robot '" + robot.name + "' position", 2);
    robot.yaw_rad = in.yaw(entry, "robot '" + robot.name + "'");
    robots.push_back(robot);
  }
  return robots;
}

// routes: [{name: loop, waypoints: [[x, y], ...], closed: true}]
std::vector<sim::Route> readRoutes(const Reader& in, const YAML::Node& list) {
  if (!list.IsSequence()) in.fail(list, "routes must be a list");
  std::vector<sim::Route> routes;
  std::set<std::string> names;
  for (const YAML::Node& entry : list) {
    in.checkKeys(entry, "a route", {"name", "waypoints", "closed"});
    if (!entry["name"]) in.fail(entry, "a route lacks its name");
    sim::Route route;
    route.name = in.text(entry["name"], "route name");
    if (!names.insert(route.name).second)
      in.fail(entry["name"], "route name '" + route.name + "' used twice");
    const std::string what = "route '" + route.name + "'";
    const YAML::Node waypoints = entry["waypoints"];
    if (!waypoints || !waypoints.IsSequence() || waypoints.size() < 2)
      in.fail(waypoints ? waypoints : entry, what + " needs a list of at least 2 waypoints");
    for (const YAML::Node& w : waypoints) {
      const Vec3d p = in.point(w, what + " waypoint", 2);
      route.waypoints_world.emplace_back(p.x(), p.y());
    }
    if (entry["closed"]) {
      try {
        route.closed = entry["closed"].as<bool>();
      } catch (const YAML::Exception&) {
        in.fail(entry["closed"], what + " closed must be true or false");
      }
    }
    routes.push_back(route);
  }
  return routes;
}

std::vector<sim::ObjectToFind> readObjects(const Reader& in, const YAML::Node& list) {
  if (!list.IsSequence()) in.fail(list, "objects must be a list");
  std::vector<sim::ObjectToFind> objects;
  std::set<std::string> names;
  for (const YAML::Node& entry : list) {
    in.checkKeys(entry, "an object", {"name", "position", "size", "yaw_deg", "yaw_rad"});
    if (!entry["name"]) in.fail(entry, "an object lacks its name");
    if (!entry["position"]) in.fail(entry, "an object lacks its position");
    sim::ObjectToFind object;
    object.name = in.text(entry["name"], "object name");
    if (!names.insert(object.name).second)
      in.fail(entry["name"], "object name '" + object.name + "' used twice");
    const std::string what = "object '" + object.name + "'";
    object.position_world = in.point(entry["position"], what + " position", 3);
    if (entry["size"]) {
      object.size_m = in.point(entry["size"], what + " size", 3);
      if (!(object.size_m.array() > 0.0).all())
        in.fail(entry["size"], what + " size must be positive");
    }
    object.yaw_rad = in.yaw(entry, what);
    objects.push_back(object);
  }
  return objects;
}

Aabb readBox(const Reader& in, const YAML::Node& node) {
  in.checkKeys(node, "explore_box", {"min", "max"});
  if (!node["min"] || !node["max"]) in.fail(node, "explore_box needs min and max");
  Aabb box;
  box.min = in.point(node["min"], "explore_box min", 3);
  box.max = in.point(node["max"], "explore_box max", 3);
  if (!(box.min.array() < box.max.array()).all())
    in.fail(node, "explore_box min must be below max on every axis");
  return box;
}

// Runs `load` and turns its InputError into one at the node of the world file.
template <typename Load>
auto loadAt(const Reader& in, const YAML::Node& node, const std::string& key, Load load) {
  try {
    return load();
  } catch (const InputError& error) {
    in.fail(node, key + ": " + error.what());
  }
}

}  // namespace

std::string robotStartProblem(const sim::RayCaster& caster, const sim::WorldMesh& mesh,
                              const sim::RobotStart& start, double radius_m) {
  auto surfaceOf = [&](std::uint32_t triangle) -> std::string {
    if (triangle < mesh.surface_ids.size() &&
        mesh.surface_ids[triangle] < mesh.surface_names.size())
      return mesh.surface_names[mesh.surface_ids[triangle]];
    std::string fallback = "triangle ";
    return fallback += std::to_string(triangle);
  };
  // Geometry within the footprint.
  for (const double height : kCheckHeights_m) {
    const Vec3d center = start.position_world + Vec3d(0, 0, height);
    for (int i = 0; i < kFootprintRays; ++i) {
      const double angle = 2.0 * M_PI * i / kFootprintRays;
      const Vec3d direction(std::cos(angle), std::sin(angle), 0.0);
      if (const auto hit = caster.castRay(center, direction, radius_m)) {
        return "its footprint (radius " + format(radius_m) + " m) meets '" +
               surfaceOf(hit->triangle) + "' " + format(hit->distance_m) + " m from its centre, " +
               format(height) + " m above its position";
      }
    }
  }
  // Inside a closed solid: every horizontal ray leaves through a back face. Not up or down: a
  // solid standing on the floor (or reaching the ceiling) has its bottom (top) face in the
  // floor's (ceiling's) plane, and which of two coplanar faces a ray meets first is up to the
  // ray caster's tree.
  const Vec3d center = start.position_world + Vec3d(0, 0, kCheckHeights_m[1]);
  std::vector<Vec3d> directions;
  for (int i = 0; i < 16; ++i)
    directions.emplace_back(std::cos(2.0 * M_PI * i / 16), std::sin(2.0 * M_PI * i / 16), 0.0);
  std::string solid;
  for (const Vec3d& direction : directions) {
    const auto hit = caster.castRay(center, direction);
    if (!hit) return "";
    const auto& t = mesh.triangles[hit->triangle];
    const Vec3d a = mesh.vertices[t[0]].cast<double>();
    const Vec3d normal =
        (mesh.vertices[t[1]].cast<double>() - a).cross(mesh.vertices[t[2]].cast<double>() - a);
    if (normal.dot(direction) <= 0.0) return "";  // a front face: outside any solid
    if (solid.empty()) solid = surfaceOf(hit->triangle);
  }
  return "it starts inside the closed solid '" + solid + "'";
}

sim::World loadWorldFile(const fs::path& path) {
  const Reader in(path);
  if (!fs::is_regular_file(path)) throw InputError(path.string() + ": world file not found");
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(path.string());
  } catch (const YAML::ParserException& error) {
    in.failAt(error.mark, "malformed YAML: " + error.msg);
  } catch (const YAML::Exception& error) {
    throw InputError(path.string() + ": cannot read: " + error.what());
  }
  if (!loaded.IsMap()) throw InputError(path.string() + ": a world file is a YAML map");
  const YAML::Node root = loaded;  // const: looking up a missing key must not add it
  in.checkKeys(root, "the world file",
               {"name", "world", "seed", "mesh", "scale", "y_up", "gazebo_model", "gazebo_world",
                "gazebo_geometry", "model_paths", "apply_collada_up_axis", "explore_box",
                "robot_radius", "robots", "objects", "routes"});

  const std::vector<std::string> sources = {"world", "mesh", "gazebo_model", "gazebo_world"};
  std::string source;
  for (const std::string& key : sources) {
    if (!root[key]) continue;
    if (!source.empty())
      in.fail(root[key], "give only one of world, mesh, gazebo_model, gazebo_world");
    source = key;
  }
  if (source.empty())
    throw InputError(path.string() +
                     ": names no geometry (world, mesh, gazebo_model or gazebo_world)");
  auto onlyWith = [&](const std::string& key, const std::vector<std::string>& owners) {
    if (!root[key]) return;
    if (std::find(owners.begin(), owners.end(), source) == owners.end())
      in.fail(root[key], "'" + key + "' applies to " + owners[0] +
                             (owners.size() > 1 ? " and " + owners[1] : "") + " only");
  };
  onlyWith("seed", {"world"});
  onlyWith("scale", {"mesh"});
  onlyWith("y_up", {"mesh"});
  onlyWith("gazebo_geometry", {"gazebo_model", "gazebo_world"});
  onlyWith("model_paths", {"gazebo_model", "gazebo_world"});
  onlyWith("apply_collada_up_axis", {"gazebo_model", "gazebo_world"});

  sim::World world;
  const YAML::Node& source_node = root[source];
  if (source == "world") {
    const std::string name = in.text(source_node, "world");
    const std::uint64_t seed = root["seed"] ? in.seed(root["seed"]) : 0;
    world = loadAt(in, source_node, "world", [&] { return sim::generateWorld(name, seed); });
  } else if (source == "mesh") {
    const fs::path mesh_path = in.path(source_node, "mesh");
    const double scale = root["scale"] ? in.number(root["scale"], "scale") : 1.0;
    if (!(scale > 0.0)) in.fail(root["scale"], "scale must be positive");
    const bool y_up = root["y_up"] ? in.scalar<bool>(root["y_up"], "y_up") : false;
    world.name = mesh_path.stem().string();
    world.mesh =
        loadAt(in, source_node, "mesh", [&] { return loadMeshFile(mesh_path, scale, y_up); });
    world.explore_box = world.mesh.bounds();
  } else {
    GazeboOptions options;
    if (root["gazebo_geometry"]) {
      const std::string which = in.text(root["gazebo_geometry"], "gazebo_geometry");
      if (which == "collision")
        options.geometry = GazeboGeometry::kCollision;
      else if (which != "visual")
        in.fail(root["gazebo_geometry"],
                "gazebo_geometry is visual or collision, not '" + which + "'");
    }
    if (root["apply_collada_up_axis"])
      options.apply_collada_up_axis =
          in.scalar<bool>(root["apply_collada_up_axis"], "apply_collada_up_axis");
    if (root["model_paths"]) {
      const YAML::Node& list = root["model_paths"];
      if (!list.IsSequence()) in.fail(list, "model_paths must be a list of folders");
      for (const YAML::Node& entry : list)
        options.model_paths.push_back(in.path(entry, "model path"));
    }
    const fs::path source_path = in.path(source_node, source);
    if (source == "gazebo_model") {
      world.name = source_path.filename().string();
      world.mesh =
          loadAt(in, source_node, source, [&] { return loadGazeboModel(source_path, options); });
      world.explore_box = world.mesh.bounds();
    } else {
      world =
          loadAt(in, source_node, source, [&] { return loadGazeboWorld(source_path, options); });
    }
  }
  if (root["name"]) world.name = in.text(root["name"], "name");
  if (root["explore_box"]) world.explore_box = readBox(in, root["explore_box"]);
  if (root["objects"]) world.objects = readObjects(in, root["objects"]);
  if (root["routes"])  // a route of the file replaces the generator's of the same name
    for (sim::Route& route : readRoutes(in, root["routes"])) {
      const auto same = std::find_if(world.routes.begin(), world.routes.end(),
                                     [&](const sim::Route& r) { return r.name == route.name; });
      if (same != world.routes.end())
        *same = std::move(route);
      else
        world.routes.push_back(std::move(route));
    }
  if (root["robots"])
    world.robot_starts = readRobots(in, root["robots"]);
  else if (world.robot_starts.empty())
    throw InputError(path.string() + ": 'robots' is required (a " + source +
                     " has no robot starts of its own)");

  const double radius = root["robot_radius"] ? in.number(root["robot_radius"], "robot_radius")
                                             : kDefaultRobotRadius_m;
  if (!(radius > 0.0)) in.fail(root["robot_radius"], "robot_radius must be positive");
  const sim::RayCaster caster(world.mesh);
  const YAML::Node robots = root["robots"];
  for (std::size_t i = 0; i < world.robot_starts.size(); ++i) {
    const sim::RobotStart& start = world.robot_starts[i];
    const std::string problem = robotStartProblem(caster, world.mesh, start, radius);
    if (problem.empty()) continue;
    const std::string what = "robot '" + start.name + "' at (" + format(start.position_world.x()) +
                             ", " + format(start.position_world.y()) + "): " + problem;
    if (robots) in.fail(robots[i], what);
    throw InputError(path.string() + ": " + what);
  }
  return world;
}

}  // namespace hobos::io
