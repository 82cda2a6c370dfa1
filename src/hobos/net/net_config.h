#pragma once
// Every constant of HOBOSnet, with the HOBOS paper's values as defaults (section
// "Communication Over Sparse Mobile Ad Hoc Peer-to-Peer Networks").

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hobos/core/ids.h"

namespace hobos::net {

struct NetConfig {
  // "Entries in the connected nodes table expire with a time to live (TTL) of 10 seconds."
  double connected_ttl_s = 10.0;
  // "Each message is kept in node queues for a 30 second limit."
  double message_ttl_s = 30.0;
  // "If an original sender does not receive a reply within 40 seconds it resends."
  double resend_after_s = 40.0;
  // The pseudocode's `sleep(interval)` between two turns of the discovery loop (the paper
  // gives no value).
  double discovery_interval_s = 1.0;
  // "Two-hop multicopy": a copy travels source -> relay -> destination, never further. Fleet
  // items obey the same limit; 0 lets them spread hop by hop to every robot (epidemic).
  std::uint32_t fleet_max_hops = 2;
  // A connected peer whose summary of fleet data has not arrived (a frame lost when a
  // connection broke) is asked again after this long; nothing is sent it until then.
  double summary_retry_s = 5.0;
  // A fleet item asked of a peer that sent nothing for this long (the frame was lost with
  // the connection, or the peer went out of reach) is asked again, of another peer if any.
  double fleet_request_timeout_s = 5.0;
  // Bytes a node may send per tick for fleet items, after positions and control messages; a
  // larger item still goes out alone and its excess is taken from the next ticks.
  std::size_t tick_budget_bytes = 256 * 1024;
  // Frames longer than this are refused (a length field that lies, or a hostile peer).
  std::size_t max_frame_bytes = 8 * 1024 * 1024;
  // How long a delivered message id is remembered to drop its duplicates.
  double seen_id_memory_s = 600.0;
  // Messages a node stores for others at most (relays included); the oldest go first.
  std::size_t max_stored_messages = 4096;
  // Which run of this robot's software this is (e.g. its start time in seconds): message ids
  // and position sequences start above those of earlier runs, and peers learn from a new
  // incarnation that the robot lost its fleet data and must be sent it again.
  std::uint32_t incarnation = 0;
  // The paper queries a peer only when it knows more found objects ("if the receiver ...
  // determines that the sender knows of more objects"); true also queries when both know
  // as many but different ones (an order-free digest of the object ids differs).
  bool query_on_object_digest_mismatch = false;
  // The robots of the fleet, when known in advance: state updates go to each of them, those
  // never contacted included (the paper's on-demand discovery "if unknown(destination)").
  // Empty: state updates go to the robots contacted so far.
  std::vector<RobotId> fleet_robots;
  // Ports of the real transports (UDP discovery broadcast, TCP directed messages); 0 binds
  // any free port (tests on one host, with explicit discovery targets).
  std::uint16_t udp_port = 47470;
  std::uint16_t tcp_port = 47471;

  // False, with what is wrong in `error` (if given), for any value the protocol cannot run with.
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

}  // namespace hobos::net
