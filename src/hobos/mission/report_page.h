#pragma once
// report.html: what a person looks at after a mission, one page that opens in a browser
// without network access. It embeds three.js (report_assets.h) for a 3-D view of the merged
// map coloured by robot, the trajectories (true, estimated, corrected) and, as layers to
// switch on and off, the planned views (intentions) and found objects; it draws plots
// (coverage over time, traffic per robot, ...) as SVG and the metrics as a table. The data
// goes into the page as JSON, made compact as ReportPageConfig says.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hobos/core/mesh.h"
#include "hobos/core/types.h"

namespace hobos::mission {

// The page's format. The page carries it twice: in its head, as
// <meta name="hobos-report-version" content="N"> (what `hobos view` checks before it serves
// a folder), and in its data, which report.js refuses when it is another version. Version 2
// added the meta and live pages; pages of version 1 carry no meta.
inline constexpr int kReportFormatVersion = 2;

struct ReportRobot {
  std::string name;
  Rgb8 color;  // its patches' colour in the mesh (manifold::robotColor)
};

// kEstimated: by odometry; kCorrected: odometry moved by patch alignment; kLocalized: odometry
// corrected by vision localization (the scavenger hunt); kRecorded: the poses a dataset came
// with (`hobos map`).
enum class TrajectoryKind { kTrue, kEstimated, kCorrected, kLocalized, kRecorded };

struct ReportTrajectory {
  std::size_t robot = 0;  // index into ReportPage::robots
  TrajectoryKind kind = TrajectoryKind::kTrue;
  std::vector<Vec3d> positions_world;
};

// A planned view (an intention) or a found object.
struct ReportMarker {
  std::size_t robot = 0;
  Vec3d position_world = Vec3d::Zero();
  double yaw_rad = 0.0;
  double time_s = 0.0;
  std::string label;
};

struct ReportSeries {
  std::string key;                   // stable name, for the page's elements (data-series)
  std::string name;                  // in the legend
  std::optional<std::size_t> robot;  // drawn in that robot's colour; none: the fleet's
  bool dashed = false;
  std::vector<double> time_s, values;
};

struct ReportPlot {
  std::string key;  // stable name (data-plot)
  std::string title;
  std::string y_label;
  std::vector<ReportSeries> series;
  std::string x_label = "simulated time (s)";  // what the series' time_s hold
};

// Cells of a grid as an optional layer (the exploration frontier): their centres.
struct ReportCells {
  std::string name;  // in the layer's switch and note
  double cell_m = 0.0;
  std::vector<Vec3d> centers_world;
};

struct ReportPage {
  std::string title;
  std::vector<ReportRobot> robots;
  TriangleMesh mesh;  // world frame, coloured by robot
  std::vector<ReportTrajectory> trajectories;
  std::vector<ReportMarker> intentions;
  std::vector<ReportMarker> objects;
  std::vector<ReportCells> cells;
  std::vector<ReportPlot> plots;
  nlohmann::json metrics;  // as the mission wrote metrics.json (an object)
  // A live page (`hobos explore --serve`): served by a ReportServer, it connects back to it by
  // WebSocket (/live) and redraws itself with each update (report_server.h).
  bool live = false;

  // Says what is wrong (an index out of range, a series whose times and values differ in
  // length or are not finite, ...).
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// How the data is made compact for the page.
struct ReportPageConfig {
  // The mesh is simplified by vertex clustering (report_decimation.h) on cells of
  // mesh_cell_m, grown by a quarter until it has at most max_mesh_triangles.
  std::size_t max_mesh_triangles = 60000;
  double mesh_cell_m = 0.05;
  // Trajectories keep the fewest points within this distance of every dropped one.
  double trajectory_tolerance_m = 0.02;
  // Positions in the page are rounded to this step. Positions and triangles' vertex indices
  // go into the JSON as differences from the one before, which are short numbers.
  double position_step_m = 0.01;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// The page as text. Throws InputError when the page or the config is not valid.
[[nodiscard]] std::string reportPageHtml(const ReportPage& page,
                                         const ReportPageConfig& config = {});

// The page's data alone, as JSON text (what the page embeds, and what a live page receives
// in each update). Throws InputError when the page or the config is not valid.
[[nodiscard]] std::string reportPageData(const ReportPage& page,
                                         const ReportPageConfig& config = {});

// The format version a page carries in its head (kReportFormatVersion when this HOBOS wrote
// it), or nullopt when it carries none (an older HOBOS, or not a report page). Reads only
// what comes before </head>.
[[nodiscard]] std::optional<int> reportFormatVersion(std::string_view html);

// Writes reportPageHtml(page, config) to `file` (whole or not at all). Throws InputError
// naming what is wrong, or the file when it cannot be written.
void writeReportPage(const std::filesystem::path& file, const ReportPage& page,
                     const ReportPageConfig& config = {});

}  // namespace hobos::mission
