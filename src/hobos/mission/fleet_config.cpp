#include "hobos/mission/fleet_config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "hobos/core/error.h"

namespace hobos::mission {

namespace {

using Setter = std::function<void(FleetConfig&, const YAML::Node&)>;

template <typename T>
T as(const YAML::Node& node, const char* what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(std::string("not ") + what);
  }
}

double positive(const YAML::Node& node) {
  const double v = as<double>(node, "a number");
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError("must be a positive number");
  return v;
}

std::uint16_t port(const YAML::Node& node) {
  const int v = as<int>(node, "an integer");
  if (v < 1 || v > 65535) throw InputError("a port in 1..65535");
  return std::uint16_t(v);
}

std::string choice(const YAML::Node& node, std::initializer_list<const char*> options) {
  const std::string v = as<std::string>(node, "a string");
  std::string listed;
  for (const char* o : options) {
    if (v == o) return v;
    listed += std::string(listed.empty() ? "" : " or ") + o;
  }
  throw InputError("'" + v + "' is not " + listed);
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"world",
       [](FleetConfig& c, const YAML::Node& n) { c.world = as<std::string>(n, "a string"); }},
      {"world_seed",
       [](FleetConfig& c, const YAML::Node& n) { c.world_seed = as<std::uint64_t>(n, "a seed"); }},
      {"robots",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.robots = as<int>(n, "an integer");
         if (c.mission.robots < 1 || c.mission.robots > 64) throw InputError("1..64 robots");
       }},
      {"seed", [](FleetConfig& c,
                  const YAML::Node& n) { c.mission.seed = as<std::uint64_t>(n, "a seed"); }},
      {"strategy",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.agent.nbv.strategy = choice(n, {"nbv", "nearest"}) == "nbv"
                                            ? explore::ExploreStrategy::kNextBestView
                                            : explore::ExploreStrategy::kNearestFrontier;
       }},
      {"marking",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.agent.marking = choice(n, {"frustum", "visibility"}) == "frustum"
                                       ? explore::ViewMode::kFrustum
                                       : explore::ViewMode::kVisibility;
       }},
      {"align",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.agent.align_patches = as<bool>(n, "true or false");
       }},
      {"random_starts",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.random_starts = as<bool>(n, "true or false");
       }},
      {"stop_coverage",
       [](FleetConfig& c, const YAML::Node& n) { c.mission.stop_coverage = positive(n); }},
      {"max_time_s",
       [](FleetConfig& c, const YAML::Node& n) { c.mission.max_time_s = positive(n); }},
      {"drift_percent",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.odometry.drift_percent = as<double>(n, "a number");
       }},
      {"yaw_walk_deg_per_sqrt_m",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.odometry.yaw_walk_deg_per_sqrt_m = as<double>(n, "a number");
       }},
      {"camera_width_px",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.camera.width_px = as<int>(n, "an integer");
       }},
      {"camera_height_px",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.camera.height_px = as<int>(n, "an integer");
       }},
      {"voxel_size_m",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.agent.map.voxel_size_m = float(positive(n));
       }},
      {"truncation_m",
       [](FleetConfig& c, const YAML::Node& n) {
         c.mission.agent.map.integrator.truncation_m = float(positive(n));
       }},
      {"server_host",
       [](FleetConfig& c, const YAML::Node& n) { c.server_host = as<std::string>(n, "a string"); }},
      {"server_port", [](FleetConfig& c, const YAML::Node& n) { c.server_port = port(n); }},
      {"net_host",
       [](FleetConfig& c, const YAML::Node& n) { c.net_host = as<std::string>(n, "a string"); }},
      {"udp_port", [](FleetConfig& c, const YAML::Node& n) { c.udp_port = port(n); }},
      {"tcp_port", [](FleetConfig& c, const YAML::Node& n) { c.tcp_port = port(n); }},
      {"discovery",
       [](FleetConfig& c, const YAML::Node& n) {
         c.broadcast_discovery = choice(n, {"unicast", "broadcast"}) == "broadcast";
       }},
      {"fleet_key",
       [](FleetConfig& c, const YAML::Node& n) {
         c.fleet_key = net::FleetAuthKey::fromHex(as<std::string>(n, "a string"), "fleet_key");
       }},
      {"connect_timeout_s",
       [](FleetConfig& c, const YAML::Node& n) { c.connect_timeout_s = positive(n); }},
      {"step_timeout_s",
       [](FleetConfig& c, const YAML::Node& n) { c.step_timeout_s = positive(n); }},
  };
  return table;
}

}  // namespace

FleetConfig parseFleetConfig(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(source + ": a map of keys expected");
  FleetConfig config;
  // A robot process of a simulated fleet applies each alignment a fixed number of frames
  // after its patch ended, as the in-process mission does (explore --align).
  config.mission.agent.align_apply_after_frames = 2;
  bool has_key = false;
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const std::string where = source + ":" + std::to_string(entry.first.Mark().line + 1);
    const auto setter = setters().find(key);
    if (setter == setters().end()) throw InputError(where + ": unknown key '" + key + "'");
    try {
      setter->second(config, entry.second);
    } catch (const InputError& e) {
      throw InputError(where + ": " + key + ": " + e.what());
    }
    has_key = has_key || key == "fleet_key";
  }
  if (!has_key)
    throw InputError(source +
                     ": fleet_key missing (64 hexadecimal digits, the secret that "
                     "authenticates every HOBOSnet frame of the fleet)");
  std::string error;
  if (!config.mission.isValid(&error)) throw InputError(source + ": " + error);
  const int last = config.mission.robots - 1;
  if (config.udp_port + last > 65535 || config.tcp_port + last > 65535)
    throw InputError(source + ": the robots' ports would pass 65535");
  return config;
}

FleetConfig loadFleetConfig(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read fleet config " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return parseFleetConfig(text.str(), path.string());
}

}  // namespace hobos::mission
