#pragma once
// Report pages (mission/report_page.h) as a browser shows them: headless Chromium (Debian's
// `chromium`, background networking off, no network needed) opens a page and dumps its DOM;
// the helpers read back what the page built: its plots' points in the plots' own units, its
// metrics table's cells.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace hobos::test::report_browser {

namespace fs = std::filesystem;

inline constexpr const char* kChromium = "/usr/bin/chromium";

inline std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Browser {
  int exit_code = -1;
  std::string dom;  // --dump-dom
  std::string log;  // its stderr, console messages among them
};

// Opens `page` in headless Chromium and dumps the DOM once the page's scripts are done.
inline Browser openInChromium(const fs::path& page, const fs::path& work) {
  const fs::path profile = work / "chromium-profile";
  const fs::path dom = work / "dom.html", log = work / "chromium.log";
  // The timeout only ends a hung browser: rendering the page's 3-D view by SwiftShader took
  // over 45 s of wall time on two cores busy with other work.
  const std::string command =
      std::string("timeout 300 ") + kChromium +
      " --headless=new --no-sandbox --user-data-dir=" + profile.string() +
      // No network: nothing in the background, and the page needs none.
      " --disable-background-networking --disable-component-update --disable-sync"
      " --disable-default-apps --disable-extensions --no-first-run --no-default-browser-check"
      // WebGL without a GPU: SwiftShader through ANGLE.
      " --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader"
      " --window-size=1200,1800 --virtual-time-budget=10000"
      " --enable-logging=stderr --v=0 --dump-dom file://" +
      fs::absolute(page).string() + " > " + dom.string() + " 2> " + log.string();
  Browser b;
  b.exit_code = std::system(command.c_str());
  b.dom = readText(dom);
  b.log = readText(log);
  return b;
}

// The console messages in Chromium's log, but for the GPU driver's performance notes (which
// SwiftShader sometimes gives, about the GPU and not the page).
inline std::vector<std::string> consoleMessages(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);)
    if (line.find(":CONSOLE") != std::string::npos &&
        line.find("GL Driver Message (OpenGL, Performance") == std::string::npos)
      out.push_back(line);
  return out;
}

// The attributes of the tag that starts at `at` (`<name a="b" ...>`).
inline std::map<std::string, std::string> attributesAt(const std::string& html, std::size_t at) {
  const std::size_t end = html.find('>', at);
  const std::string tag = html.substr(at, end - at);
  std::map<std::string, std::string> out;
  static const std::regex attribute(R"(([A-Za-z_:][-A-Za-z0-9_:.]*)="([^"]*)\")");
  for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attribute);
       it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = (*it)[2];
  return out;
}

inline std::string unescapeHtml(std::string s) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"&lt;", "<"},
                                 {"&gt;", ">"},
                                 {"&quot;", "\""},
                                 {"&nbsp;", " "},
                                 {"&amp;", "&"}}) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + 1))
      s.replace(at, from.size(), to);
  }
  return s;
}

// A plot as the page drew it: each series' points back in the plot's units.
struct DrawnPlot {
  std::map<std::string, std::vector<std::pair<double, double>>> series;  // (time_s, value)
  double y_span = 1.0;
};

inline DrawnPlot drawnPlot(const std::string& html, const std::string& key) {
  DrawnPlot plot;
  const std::size_t named = html.find("data-plot=\"" + key + "\"");
  if (named == std::string::npos) return plot;
  const std::size_t svg = html.rfind("<svg", named);
  const std::size_t end = html.find("</svg>", svg);
  auto a = attributesAt(html, svg);
  const double x0 = std::stod(a["data-x-min"]), x1 = std::stod(a["data-x-max"]);
  const double y0 = std::stod(a["data-y-min"]), y1 = std::stod(a["data-y-max"]);
  const double left = std::stod(a["data-left"]), top = std::stod(a["data-top"]);
  const double width = std::stod(a["data-width"]), height = std::stod(a["data-height"]);
  plot.y_span = y1 - y0;
  for (std::size_t at = html.find("<polyline", svg); at < end;
       at = html.find("<polyline", at + 1)) {
    auto p = attributesAt(html, at);
    std::istringstream points(p["points"]);
    std::string xy;
    auto& out = plot.series[p["data-series"]];
    while (points >> xy) {
      const std::size_t comma = xy.find(',');
      const double px = std::stod(xy.substr(0, comma)), py = std::stod(xy.substr(comma + 1));
      out.emplace_back(x0 + (px - left) / width * (x1 - x0),
                       y0 + (top + height - py) / height * (y1 - y0));
    }
  }
  return plot;
}

// The text of the table cell for metric `key`, or nullopt.
inline std::optional<std::string> tableCell(const std::string& html, const std::string& key) {
  const std::size_t at = html.find("data-key=\"" + key + "\"");
  if (at == std::string::npos) return std::nullopt;
  const std::size_t open = html.find('>', at) + 1;
  return unescapeHtml(html.substr(open, html.find("</td>", open) - open));
}

// Every leaf of metrics.json, named as the page names them (a.b, a[0]).
inline void flatten(const nlohmann::json& j, const std::string& path,
             std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, path.empty() ? k : path + "." + k, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      flatten(j[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(path, j);
  }
}

}  // namespace hobos::test::report_browser
