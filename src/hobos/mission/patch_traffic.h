#pragma once
// The patch updates robots send (paper 000, Section IV-B: only the changed voxels), against
// sending whole patches.

#include <cstddef>
#include <set>

#include "hobos/agent/explorer_agent.h"

namespace hobos::mission {

struct PatchTraffic {
  std::size_t patches = 0;       // distinct patches sent
  std::size_t updates = 0;       // updates sent (a patch fused or aligned later: again)
  std::size_t update_bytes = 0;  // their payloads: the blocks changed since the last update
  std::size_t raw_bytes = 0;     // the whole patches' voxels at each update, uncompressed
  std::size_t whole_bytes = 0;   // the whole patches at each update, encoded (measure only)
  // The same for the updates of patches sent before (fused or aligned again): only there do
  // the delta updates differ from whole patches.
  std::size_t later_updates = 0, later_update_bytes = 0, later_raw_bytes = 0, later_whole_bytes = 0;

  PatchTraffic& operator+=(const PatchTraffic& o);
};

class PatchTrafficMeter {
 public:
  // measure_whole: also encodes the whole patch at each update (costly).
  explicit PatchTrafficMeter(bool measure_whole) : measure_whole_(measure_whole) {}
  // One of `sender`'s outgoing messages (only patch updates count).
  void record(const agent::ExplorerAgent& sender, const agent::AgentMessage& message);
  [[nodiscard]] const PatchTraffic& traffic() const { return traffic_; }

 private:
  bool measure_whole_;
  PatchTraffic traffic_;
  std::set<PatchKey> sent_;
};

}  // namespace hobos::mission
