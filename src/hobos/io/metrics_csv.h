#pragma once
// metrics.json as a table for spreadsheets: metrics.csv beside it.
//
//   metric,fleet,r1,r2,...       (or metric,value when the metrics have no robots)
//   ended_because,stop coverage reached,,
//   distance_m,,12.5,14.25
//   pose_error.odometry.rmse_m,,0.031,0.044
//   start[0],,1.2,1.2
//
// One row per leaf of the JSON, named as report.html's metrics table names it: objects by
// dots (a.b), arrays by index (a[0]). The fleet's figures (every key but "robots") fill the
// second column; each element of the "robots" array (an object) fills a column of its own,
// headed by its "name", its leaves named from the robot (distance_m, not robots[0].distance_m).
// A key that the fleet and the robots share (e.g. nbv_time_median_s) is one row. The fleet's
// rows come first, in the JSON's order, then the rows only robots have. Numbers are written as
// in the JSON (shortest text that reads back the same), true and false as such, strings as
// they are, and null, an empty array or object, and a metric a robot does not have as an
// empty cell. Fields are quoted as RFC 4180 says (io/csv.h).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace hobos::io {

// The CSV text of `metrics` (a JSON object; anything else is one value in a metric,value row
// named "value").
[[nodiscard]] std::string metricsCsv(const nlohmann::json& metrics);

// Writes `metrics` to `json_path` (indented by 2) and its CSV beside it (the same name with
// .csv), each atomically. Throws InputError naming a file that cannot be written.
void writeMetricsFiles(const std::filesystem::path& json_path, const nlohmann::json& metrics);

}  // namespace hobos::io
