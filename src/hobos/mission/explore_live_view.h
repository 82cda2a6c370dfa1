#pragma once
// `hobos explore --serve`: the exploration's report page, live. A ReportServer serves a live
// page (ReportPage::live) as the output folder's report.html; at each coverage sample (the
// mission's ExploreObserver) the data so far goes to every page connected: simulated time,
// the fleet's coverage and each robot's, each robot's HOBOSnet traffic and bandwidth, the true
// and estimated trajectories. The map, planned views and metrics come with the final update,
// once the mission has written its outputs; from then on the server serves the folder's
// report.html.
//
// The mission's thread only copies the data so far into a page (exploreReportPage without the
// map); the server's thread makes it into JSON and sends it, skipping updates for a client
// that reads slowly (report_server.h).
//
// Each update is one WebSocket text message:
//   {"type": "report", "final": false, "time_s": T, "data": {...as report.html embeds...}}

#include <filesystem>
#include <memory>

#include "hobos/mission/explore_mission.h"
#include "hobos/mission/report_page.h"
#include "hobos/mission/report_server.h"

namespace hobos::mission {

class ExploreLiveView {
 public:
  // Serves on `server.host`, `server.port` (0: a free one); server.folder is the mission's
  // output folder, server.page_html is set here. Throws InputError as ReportServer does.
  explicit ExploreLiveView(ReportServerConfig server, ReportPageConfig page = {});

  [[nodiscard]] ReportServer& server() { return *server_; }

  // The observer for runExploreMission.
  void update(const ExploreMissionResult& so_far);
  [[nodiscard]] ExploreObserver observer() {
    return [this](const ExploreMissionResult& so_far) { update(so_far); };
  }

  // After writeExploreOutputs(folder, result, ...): the final report (with the metrics.json
  // written beside it) to every page, and the folder's report.html served from now on.
  // Throws InputError when metrics.json cannot be read.
  void finish(const ExploreMissionResult& result);

 private:
  void publish(ReportPage page, double time_s, bool final);

  std::filesystem::path folder_;
  ReportPageConfig page_config_;
  std::unique_ptr<ReportServer> server_;
};

// The text of one update (above); `data` is reportPageData's.
[[nodiscard]] std::string liveUpdateMessage(const std::string& data, double time_s, bool final);

}  // namespace hobos::mission
