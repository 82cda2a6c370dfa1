#include "hobos/io/metrics_csv.h"

#include <map>
#include <utility>
#include <vector>

#include "hobos/io/atomic_file.h"
#include "hobos/io/csv.h"

namespace hobos::io {
namespace {

using Leaves = std::vector<std::pair<std::string, std::string>>;  // (path, cell text)

std::string cellText(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  return value.dump();  // numbers and booleans as the JSON has them
}

// Every leaf under `value`: objects as a.b, arrays as a[0]; an empty array or object is a
// leaf with an empty cell.
void flatten(const nlohmann::json& value, const std::string& path, Leaves& out) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [key, child] : value.items())
      flatten(child, path.empty() ? key : path + "." + key, out);
  } else if (value.is_array() && !value.empty()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      flatten(value[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(path, value.is_structured() ? "" : cellText(value));
  }
}

bool hasRobotColumns(const nlohmann::json& metrics) {
  if (!metrics.is_object() || !metrics.contains("robots")) return false;
  const nlohmann::json& robots = metrics["robots"];
  if (!robots.is_array() || robots.empty()) return false;
  for (const nlohmann::json& robot : robots)
    if (!robot.is_object()) return false;
  return true;
}

}  // namespace

std::string metricsCsv(const nlohmann::json& metrics) {
  if (!metrics.is_object())
    return csvLine({"metric", "value"}) + csvLine({"value", cellText(metrics)});
  const bool by_robot = hasRobotColumns(metrics);
  nlohmann::json fleet = metrics;
  if (by_robot) fleet.erase("robots");
  Leaves fleet_leaves;
  if (!fleet.empty()) flatten(fleet, "", fleet_leaves);
  if (!by_robot) {
    std::string csv = csvLine({"metric", "value"});
    for (const auto& [path, text] : fleet_leaves) csv += csvLine({path, text});
    return csv;
  }

  const nlohmann::json& robots = metrics["robots"];
  const std::size_t columns = 1 + robots.size();  // the fleet's, then one per robot
  std::vector<std::string> header = {"metric", "fleet"};
  std::vector<std::string> order;                        // row names
  std::map<std::string, std::vector<std::string>> rows;  // name -> cells
  auto cell = [&](const std::string& path) -> std::vector<std::string>& {
    auto [it, inserted] = rows.try_emplace(path, std::vector<std::string>(columns));
    if (inserted) order.push_back(path);
    return it->second;
  };
  for (const auto& [path, text] : fleet_leaves) cell(path)[0] = text;
  for (std::size_t r = 0; r < robots.size(); ++r) {
    nlohmann::json robot = robots[r];
    const auto name = robot.find("name");
    if (name != robot.end() && name->is_string()) {
      header.push_back(name->get<std::string>());
      robot.erase("name");
    } else {
      header.push_back("robot " + std::to_string(r));
    }
    Leaves leaves;
    if (!robot.empty()) flatten(robot, "", leaves);
    for (const auto& [path, text] : leaves) cell(path)[1 + r] = text;
  }
  std::string csv = csvLine(header);
  for (const std::string& path : order) {
    std::vector<std::string> fields = {path};
    const std::vector<std::string>& cells = rows[path];
    fields.insert(fields.end(), cells.begin(), cells.end());
    csv += csvLine(fields);
  }
  return csv;
}

void writeMetricsFiles(const std::filesystem::path& json_path, const nlohmann::json& metrics) {
  const std::string json = metrics.dump(2) + "\n";
  const std::string csv = metricsCsv(metrics);
  writeFileAtomically(json_path, [&](std::ostream& out) { out << json; });
  std::filesystem::path csv_path = json_path;
  csv_path.replace_extension(".csv");
  writeFileAtomically(csv_path, [&](std::ostream& out) { out << csv; });
}

}  // namespace hobos::io
