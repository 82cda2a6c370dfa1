#include "hobos/agent/fleet_link.h"

#include "hobos/core/error.h"
#include "hobos/manifold/patch_update.h"

namespace hobos::agent {

void FleetLink::publish(const AgentMessage& message, net::HobosNetNode& node) {
  switch (message.kind) {
    case MessageKind::kPatch: {
      const PatchKey key = manifold::decodePatchUpdateKey(message.payload, "own patch update");
      if (key.robot != self_)
        throw InputError("fleet link of robot " + std::to_string(self_) +
                         ": a patch update of robot " + std::to_string(key.robot));
      if (key.patch >= kGridItem)
        throw InputError("fleet link: patch id " + std::to_string(key.patch) +
                         " is beyond the patch item ids");
      // Every update of a patch is a new version: the blocks changed since the last one.
      const std::uint32_t version = ++patch_versions_[key.patch];
      ++stats_.patch_versions_published;
      stats_.patch_bytes_published += message.payload.size();
      node.publishFleetItem(key.patch, version, message.payload);
      break;
    }
    case MessageKind::kGrid:
      ++stats_.grids_published;
      stats_.grid_bytes_published += message.payload.size();
      node.publishFleetItem(grid_item_, ++grid_version_, message.payload);
      break;
    case MessageKind::kPosition:
      ++stats_.positions_published;
      node.setPosition(message.payload);  // latest wins, never queued
      break;
  }
}

void FleetLink::receive(const net::NetAction& action, double now_s) {
  if (const auto* position = std::get_if<net::DeliverPosition>(&action)) {
    ++stats_.positions_received;
    inbox_.push_back({MessageKind::kPosition, position->robot, now_s, position->payload});
    return;
  }
  const auto* item = std::get_if<net::DeliverFleetItem>(&action);
  if (item == nullptr || item->key.origin == self_ || item->key.item >= kDeploymentItem) return;
  const RobotId origin = item->key.origin;
  if (item->key.item >= kGridItem) {
    ++stats_.grids_received;
    stats_.grid_bytes_received += item->payload.size();
    inbox_.push_back({MessageKind::kGrid, origin, now_s, item->payload});
    return;
  }
  // A patch version: its payload must be an update of the patch its key names.
  const PatchKey key{origin, item->key.item};
  try {
    if (manifold::decodePatchUpdateKey(item->payload, "patch item") != key) {
      ++stats_.rejected;
      return;
    }
  } catch (const InputError&) {
    ++stats_.rejected;
    return;
  }
  PatchStream& stream = received_[key];
  if (item->key.version < stream.next_version || stream.early.contains(item->key.version)) {
    ++stats_.duplicates;
    return;
  }
  ++stats_.patch_versions_received;
  stats_.patch_bytes_received += item->payload.size();
  stream.early.emplace(item->key.version, item->payload);
  // Hand on the versions that now follow each other.
  for (auto next = stream.early.find(stream.next_version); next != stream.early.end();
       next = stream.early.find(stream.next_version)) {
    inbox_.push_back({MessageKind::kPatch, origin, now_s, std::move(next->second)});
    stream.early.erase(next);
    ++stream.next_version;
  }
}

std::vector<AgentMessage> FleetLink::takeReceived() {
  std::vector<AgentMessage> out;
  out.swap(inbox_);
  return out;
}

std::size_t FleetLink::versionsWaiting() const {
  std::size_t waiting = 0;
  for (const auto& [key, stream] : received_) waiting += stream.early.size();
  return waiting;
}

}  // namespace hobos::agent
