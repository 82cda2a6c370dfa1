#include "hobos/mission/explore_live_view.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "hobos/core/error.h"
#include "hobos/mission/explore_report.h"

namespace hobos::mission {

std::string liveUpdateMessage(const std::string& data, double time_s, bool final) {
  return "{\"type\":\"report\",\"final\":" + std::string(final ? "true" : "false") +
         ",\"time_s\":" + nlohmann::json(time_s).dump() + ",\"data\":" + data + "}";
}

ExploreLiveView::ExploreLiveView(ReportServerConfig server, ReportPageConfig page)
    : folder_(server.folder), page_config_(page) {
  ReportPage waiting;
  waiting.title = "hobos explore: waiting for the mission";
  waiting.metrics = nlohmann::json::object();
  waiting.live = true;
  server.page_html = reportPageHtml(waiting, page_config_);
  server_ = std::make_unique<ReportServer>(std::move(server));
}

void ExploreLiveView::publish(ReportPage page, double time_s, bool final) {
  server_->publish([page = std::make_shared<const ReportPage>(std::move(page)), time_s, final,
                    config = page_config_] {
    return liveUpdateMessage(reportPageData(*page, config), time_s, final);
  });
}

void ExploreLiveView::update(const ExploreMissionResult& so_far) {
  // Only what the page draws is copied (the result's map is empty until the end).
  ReportPage page = exploreReportPage(so_far, nlohmann::json::object());
  page.live = true;
  publish(std::move(page), so_far.coverage.empty() ? 0.0 : so_far.coverage.back().time_s, false);
}

void ExploreLiveView::finish(const ExploreMissionResult& result) {
  const std::filesystem::path file = folder_ / "metrics.json";
  std::ifstream in(file);
  const nlohmann::json metrics = nlohmann::json::parse(in, nullptr, false);
  if (!in.is_open() || metrics.is_discarded() || !metrics.is_object())
    throw InputError("live report: cannot read " + file.string());
  server_->setPage(std::nullopt);  // the folder's report.html, as the mission wrote it
  publish(exploreReportPage(result, metrics), result.sim_time_s, true);
}

}  // namespace hobos::mission
