#include "hobos/mission/report_page.h"

#include <cmath>
#include <map>
#include <sstream>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"
#include "hobos/mission/report_assets.h"
#include "hobos/mission/report_decimation.h"

namespace hobos::mission {

namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

bool finite(const Vec3d& p) { return p.allFinite(); }

const char* kindName(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::kTrue:
      return "true";
    case TrajectoryKind::kEstimated:
      return "estimated";
    case TrajectoryKind::kCorrected:
      return "corrected";
    case TrajectoryKind::kLocalized:
      return "localized";
    case TrajectoryKind::kRecorded:
      return "recorded";
  }
  return "true";
}

// A value rounded to `digits` significant digits, so that the JSON stays short.
double significant(double value, int digits) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  const double scale = std::pow(10.0, digits - 1 - int(std::floor(std::log10(std::abs(value)))));
  return std::round(value * scale) / scale;
}

// Long arrays of neighbouring values (positions along a path or a mesh, indices of nearby
// vertices) as differences from the value `stride` places before: short numbers in the JSON.
// report.js adds them up again.
nlohmann::json deltas(const std::vector<std::int64_t>& values, std::size_t stride) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < values.size(); ++k)
    out.push_back(k < stride ? values[k] : values[k] - values[k - stride]);
  return out;
}

std::vector<std::int64_t> steps(const std::vector<Vec3d>& points, double step_m) {
  std::vector<std::int64_t> out;
  out.reserve(3 * points.size());
  for (const Vec3d& p : points)
    for (int k = 0; k < 3; ++k) out.push_back(std::llround(p[k] / step_m));
  return out;
}

// The mesh: vertex clustering with growing cells until it fits max_mesh_triangles.
nlohmann::json meshJson(const TriangleMesh& mesh, const ReportPageConfig& config) {
  if (mesh.empty()) return nullptr;
  double cell_m = config.mesh_cell_m;
  TriangleMesh small = clusterVertices(mesh, cell_m);
  while (small.triangles.size() > config.max_mesh_triangles) {
    cell_m *= 1.25;
    small = clusterVertices(mesh, cell_m);
  }
  // Colours as indices into a palette (one entry per robot, in practice).
  std::map<std::tuple<int, int, int>, int> palette_index;
  nlohmann::json palette = nlohmann::json::array(), colors = nlohmann::json::array();
  for (const Rgb8& c : small.colors) {
    const auto key = std::make_tuple(int(c.r), int(c.g), int(c.b));
    const auto [it, added] = palette_index.try_emplace(key, int(palette.size()));
    if (added) palette.push_back({c.r, c.g, c.b});
    colors.push_back(it->second);
  }
  std::vector<Vec3d> vertices;
  vertices.reserve(small.vertices.size());
  for (const Vec3f& v : small.vertices) vertices.push_back(v.cast<double>());
  std::vector<std::int64_t> indices;
  indices.reserve(3 * small.triangles.size());
  for (const auto& t : small.triangles)
    for (std::uint32_t i : t) indices.push_back(i);
  return {{"cell_m", significant(cell_m, 4)},
          {"source_triangles", mesh.triangles.size()},
          {"position_deltas", deltas(steps(vertices, config.position_step_m), 3)},
          {"palette", std::move(palette)},
          {"colors", std::move(colors)},
          {"triangle_deltas", deltas(indices, 1)}};
}

nlohmann::json markersJson(const std::vector<ReportMarker>& markers, double step_m) {
  nlohmann::json out = nlohmann::json::array();
  for (const ReportMarker& m : markers) {
    out.push_back({{"robot", m.robot},
                   {"position", steps({m.position_world}, step_m)},
                   {"yaw", significant(m.yaw_rad, 4)},
                   {"time_s", significant(m.time_s, 6)},
                   {"label", m.label}});
  }
  return out;
}

nlohmann::json plotsJson(const std::vector<ReportPlot>& plots) {
  nlohmann::json out = nlohmann::json::array();
  for (const ReportPlot& plot : plots) {
    nlohmann::json series = nlohmann::json::array();
    for (const ReportSeries& s : plot.series) {
      nlohmann::json t = nlohmann::json::array(), v = nlohmann::json::array();
      for (double x : s.time_s) t.push_back(significant(x, 7));
      for (double y : s.values) v.push_back(significant(y, 6));
      series.push_back({{"key", s.key},
                        {"name", s.name},
                        {"robot", s.robot ? nlohmann::json(*s.robot) : nlohmann::json(nullptr)},
                        {"dashed", s.dashed},
                        {"time_s", std::move(t)},
                        {"values", std::move(v)}});
    }
    out.push_back({{"key", plot.key},
                   {"title", plot.title},
                   {"x_label", plot.x_label},
                   {"y_label", plot.y_label},
                   {"series", std::move(series)}});
  }
  return out;
}

nlohmann::json pageData(const ReportPage& page, const ReportPageConfig& config) {
  nlohmann::json robots = nlohmann::json::array();
  for (const ReportRobot& r : page.robots)
    robots.push_back({{"name", r.name}, {"color", {r.color.r, r.color.g, r.color.b}}});
  // Trajectories: Douglas-Peucker within trajectory_tolerance_m, positions on the step grid.
  nlohmann::json trajectories = nlohmann::json::array();
  for (const ReportTrajectory& t : page.trajectories) {
    const std::vector<Vec3d> kept =
        simplifyPolyline(t.positions_world, config.trajectory_tolerance_m);
    trajectories.push_back({{"robot", t.robot},
                            {"kind", kindName(t.kind)},
                            {"source_points", t.positions_world.size()},
                            {"position_deltas", deltas(steps(kept, config.position_step_m), 3)}});
  }
  // Cell layers: centres on the step grid, as differences.
  nlohmann::json cells = nlohmann::json::array();
  for (const ReportCells& c : page.cells)
    cells.push_back({{"name", c.name},
                     {"cell_m", c.cell_m},
                     {"center_deltas", deltas(steps(c.centers_world, config.position_step_m), 3)}});
  return {{"version", kReportFormatVersion},
          {"live", page.live},
          {"title", page.title},
          {"three_version", report_assets::threeVersion()},
          {"position_step_m", config.position_step_m},
          {"trajectory_tolerance_m", config.trajectory_tolerance_m},
          {"robots", std::move(robots)},
          {"mesh", meshJson(page.mesh, config)},
          {"trajectories", std::move(trajectories)},
          {"intentions", markersJson(page.intentions, config.position_step_m)},
          {"objects", markersJson(page.objects, config.position_step_m)},
          {"cells", std::move(cells)},
          {"plots", plotsJson(page.plots)},
          {"metrics", page.metrics}};
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON inside a <script> element: '<' only occurs inside strings, where \u003c means the same
// and cannot end the element.
std::string scriptSafeJson(const nlohmann::json& data) {
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace

bool ReportPage::isValid(std::string* error) const {
  if (!metrics.is_object()) return fail(error, "report page: the metrics are not a JSON object");
  const std::size_t n = mesh.vertices.size();
  if (!mesh.colors.empty() && mesh.colors.size() != n)
    return fail(error, "report page: the mesh has " + std::to_string(mesh.colors.size()) +
                           " colours for " + std::to_string(n) + " vertices");
  for (std::size_t i = 0; i < n; ++i)
    if (!mesh.vertices[i].allFinite())
      return fail(error, "report page: mesh vertex " + std::to_string(i) + " is not finite");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= n)
        return fail(error, "report page: mesh triangle " + std::to_string(t) + " uses vertex " +
                               std::to_string(i) + " of " + std::to_string(n));
  const auto robotOk = [&](std::size_t robot) { return robot < robots.size(); };
  for (std::size_t k = 0; k < trajectories.size(); ++k) {
    const ReportTrajectory& t = trajectories[k];
    if (!robotOk(t.robot))
      return fail(error, "report page: trajectory " + std::to_string(k) + " is of robot " +
                             std::to_string(t.robot) + ", there are " +
                             std::to_string(robots.size()));
    for (const Vec3d& p : t.positions_world)
      if (!finite(p))
        return fail(error, "report page: trajectory " + std::to_string(k) + " of " +
                               robots[t.robot].name + " has a position that is not finite");
  }
  for (const auto* markers : {&intentions, &objects})
    for (const ReportMarker& m : *markers)
      if (!robotOk(m.robot) || !finite(m.position_world) || !std::isfinite(m.yaw_rad) ||
          !std::isfinite(m.time_s))
        return fail(error, "report page: marker \"" + m.label +
                               "\" has an unknown robot or a value that is not finite");
  for (const ReportCells& c : cells) {
    if (!(c.cell_m > 0.0) || !std::isfinite(c.cell_m))
      return fail(error, "report page: cell layer \"" + c.name + "\" has cells of " +
                             std::to_string(c.cell_m) + " m");
    for (const Vec3d& p : c.centers_world)
      if (!finite(p))
        return fail(error, "report page: cell layer \"" + c.name + "\" has a centre that is not finite");
  }
  for (const ReportPlot& plot : plots)
    for (const ReportSeries& s : plot.series) {
      const std::string where =
          "report page: plot \"" + plot.title + "\", series \"" + s.name + "\"";
      if (s.time_s.size() != s.values.size())
        return fail(error, where + " has " + std::to_string(s.time_s.size()) + " times and " +
                               std::to_string(s.values.size()) + " values");
      if (s.robot && !robotOk(*s.robot))
        return fail(error, where + " is of robot " + std::to_string(*s.robot) + ", there are " +
                               std::to_string(robots.size()));
      for (std::size_t k = 0; k < s.time_s.size(); ++k)
        if (!std::isfinite(s.time_s[k]) || !std::isfinite(s.values[k]))
          return fail(error,
                      where + " has a value that is not finite at sample " + std::to_string(k));
    }
  return true;
}

bool ReportPageConfig::isValid(std::string* error) const {
  if (max_mesh_triangles == 0) return fail(error, "report page: max_mesh_triangles must be > 0");
  if (!(mesh_cell_m > 0.0)) return fail(error, "report page: mesh_cell_m must be > 0");
  if (!(trajectory_tolerance_m >= 0.0))
    return fail(error, "report page: trajectory_tolerance_m must be >= 0");
  if (!(position_step_m > 0.0)) return fail(error, "report page: position_step_m must be > 0");
  return true;
}

std::string reportPageData(const ReportPage& page, const ReportPageConfig& config) {
  std::string error;
  if (!config.isValid(&error) || !page.isValid(&error)) throw InputError(error);
  return scriptSafeJson(pageData(page, config));
}

std::optional<int> reportFormatVersion(std::string_view html) {
  const std::string_view head = html.substr(0, html.find("</head>"));
  constexpr std::string_view kMeta = "<meta name=\"hobos-report-version\" content=\"";
  const std::size_t at = head.find(kMeta);
  if (at == std::string_view::npos) return std::nullopt;
  const std::size_t begin = at + kMeta.size();
  const std::size_t end = head.find('"', begin);
  if (end == std::string_view::npos || end == begin || end - begin > 6) return std::nullopt;
  int version = 0;
  for (char c : head.substr(begin, end - begin)) {
    if (c < '0' || c > '9') return std::nullopt;
    version = 10 * version + (c - '0');
  }
  return version;
}

std::string reportPageHtml(const ReportPage& page, const ReportPageConfig& config) {
  const std::string data = reportPageData(page, config);
  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"hobos-report-version\" content=\"" << kReportFormatVersion << "\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>" << escapeHtml(page.title) << "</title>\n"
       << "<style>\n"
       << report_assets::pageStyle() << "</style>\n"
       << "<script>\n"
       << report_assets::pageErrorCapture() << "</script>\n"
       << "</head>\n<body data-status=\"loading\">\n"
       << "<noscript>This report needs JavaScript.</noscript>\n"
       << "<script type=\"application/json\" id=\"report-data\">" << data
       << "</script>\n"
       // three.js as text: report.js makes modules of it (no network, no files beside it).
       << "<script type=\"text/plain\" id=\"three-core\">" << report_assets::threeCoreModule()
       << "</script>\n"
       << "<script type=\"text/plain\" id=\"three-module\">" << report_assets::threeModule()
       << "</script>\n"
       << "<script type=\"text/plain\" id=\"three-orbit-controls\">"
       << report_assets::orbitControlsModule() << "</script>\n"
       << "<script type=\"module\">\n"
       << report_assets::pageScript() << "</script>\n"
       << "</body>\n</html>\n";
  return html.str();
}

void writeReportPage(const std::filesystem::path& file, const ReportPage& page,
                     const ReportPageConfig& config) {
  const std::string html = reportPageHtml(page, config);
  io::writeFileAtomically(file, [&](std::ostream& out) { out << html; });
}

}  // namespace hobos::mission
