#include "hobos/mission/patch_traffic.h"

#include "hobos/manifold/patch_update.h"

namespace hobos::mission {

PatchTraffic& PatchTraffic::operator+=(const PatchTraffic& o) {
  patches += o.patches;
  updates += o.updates;
  update_bytes += o.update_bytes;
  raw_bytes += o.raw_bytes;
  whole_bytes += o.whole_bytes;
  later_updates += o.later_updates;
  later_update_bytes += o.later_update_bytes;
  later_raw_bytes += o.later_raw_bytes;
  later_whole_bytes += o.later_whole_bytes;
  return *this;
}

void PatchTrafficMeter::record(const agent::ExplorerAgent& sender,
                               const agent::AgentMessage& message) {
  if (message.kind != agent::MessageKind::kPatch) return;
  ++traffic_.updates;
  traffic_.update_bytes += message.payload.size();
  const PatchKey key = manifold::decodePatchUpdateKey(message.payload, "own patch update");
  const bool later = !sent_.insert(key).second;
  if (!later) ++traffic_.patches;
  const manifold::Patch* patch = sender.map().privateMap().find(key);
  if (patch == nullptr) return;
  // A block: its index (3 x i32) and its voxels (f32 distance, f32 weight), as the codec
  // writes them before compression (tsdf/delta_codec.h).
  const std::size_t raw_bytes =
      patch->tsdf.numBlocks() *
      (3 * sizeof(std::int32_t) + tsdf::kVoxelsPerBlock * 2 * sizeof(float));
  const std::size_t whole_bytes =
      measure_whole_ ? manifold::encodePatchUpdate(manifold::makePatchUpdate(*patch, 0)).size() : 0;
  traffic_.raw_bytes += raw_bytes;
  traffic_.whole_bytes += whole_bytes;
  if (later) {
    ++traffic_.later_updates;
    traffic_.later_update_bytes += message.payload.size();
    traffic_.later_raw_bytes += raw_bytes;
    traffic_.later_whole_bytes += whole_bytes;
  }
}

}  // namespace hobos::mission
