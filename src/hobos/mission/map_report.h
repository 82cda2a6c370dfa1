#pragma once
// The report page (report_page.h) of `hobos map`: the map's mesh, the camera's path by the
// dataset's recorded poses, plots over the frames of the integration time per frame and of
// the patch each frame went into (a step at each new patch), and stats.json.

#include <nlohmann/json.hpp>

#include "hobos/core/mesh.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/map_job.h"
#include "hobos/mission/report_page.h"

namespace hobos::mission {

// `mesh`: every patch's, world frame; `stats` as the job wrote stats.json.
[[nodiscard]] ReportPage mapReportPage(const manifold::ManifoldMap& map, const TriangleMesh& mesh,
                                       const MapJobResult& result, const nlohmann::json& stats);

}  // namespace hobos::mission
