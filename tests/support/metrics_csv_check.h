#pragma once
// Checks that a metrics.csv holds every leaf of its metrics.json (io/metrics_csv.h's table:
// metric, then the fleet's column and one per robot, or metric,value), read by the tests' own
// RFC 4180 reader.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "support/export_readers.h"

namespace hobos::test {

using JsonLeaves = std::vector<std::pair<std::string, nlohmann::json>>;

// Every leaf of `j` named as the CSV names it (a.b, a[0]); an empty array or object is a leaf.
inline void jsonLeaves(const nlohmann::json& j, const std::string& path, JsonLeaves& out) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items()) jsonLeaves(v, path.empty() ? k : path + "." + k, out);
  } else if (j.is_array() && !j.empty()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      jsonLeaves(j[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(path, j);
  }
}

// Whether a cell holds a leaf's value: numbers as numbers, text as is, true and false, and
// null (or an empty array or object) as an empty cell.
inline void expectCell(const std::string& cell, const nlohmann::json& value,
                       const std::string& where) {
  if (value.is_null() || value.is_structured()) {
    EXPECT_EQ(cell, "") << where;
  } else if (value.is_string()) {
    EXPECT_EQ(cell, value.get<std::string>()) << where;
  } else if (value.is_boolean()) {
    EXPECT_EQ(cell, value.get<bool>() ? "true" : "false") << where;
  } else {
    ASSERT_FALSE(cell.empty()) << where;
    EXPECT_EQ(std::stod(cell), value.get<double>()) << where;
  }
}

// The CSV's rows by metric name (the header under ""); returns the number of robot cells
// checked.
inline std::size_t expectMetricsCsvHoldsJson(const std::filesystem::path& json_path,
                                             const std::filesystem::path& csv_path) {
  const nlohmann::json json = nlohmann::json::parse(fileText(json_path));
  const auto rows = parseCsv(fileText(csv_path));
  EXPECT_GE(rows.size(), 2u);
  if (rows.size() < 2) return 0;
  const bool by_robot =
      json.contains("robots") && json["robots"].is_array() && !json["robots"].empty();
  std::vector<std::string> header = {"metric", by_robot ? "fleet" : "value"};
  if (by_robot)
    for (std::size_t r = 0; r < json["robots"].size(); ++r)
      header.push_back(json["robots"][r].value("name", "robot " + std::to_string(r)));
  EXPECT_EQ(rows[0], header);
  std::map<std::string, std::vector<std::string>> by_metric;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), header.size()) << rows[r][0];
    EXPECT_TRUE(by_metric.emplace(rows[r][0], rows[r]).second) << "twice: " << rows[r][0];
  }
  nlohmann::json fleet = json;
  if (by_robot) fleet.erase("robots");
  JsonLeaves fleet_leaves;
  jsonLeaves(fleet, "", fleet_leaves);
  for (const auto& [path, value] : fleet_leaves) {
    EXPECT_TRUE(by_metric.count(path)) << csv_path << " lacks " << path;
    if (by_metric.count(path) && by_metric[path].size() > 1)
      expectCell(by_metric[path][1], value, path);
  }
  std::size_t robot_cells = 0;
  if (!by_robot) return 0;
  for (std::size_t r = 0; r < json["robots"].size(); ++r) {
    JsonLeaves own;
    jsonLeaves(json["robots"][r], "", own);
    for (const auto& [path, value] : own) {
      if (path == "name") continue;  // the column's header
      EXPECT_TRUE(by_metric.count(path)) << csv_path << " lacks robots[" << r << "]." << path;
      if (!by_metric.count(path) || by_metric[path].size() <= 2 + r) continue;
      expectCell(by_metric[path][2 + r], value, "robots[" + std::to_string(r) + "]." + path);
      ++robot_cells;
    }
  }
  return robot_cells;
}

}  // namespace hobos::test
