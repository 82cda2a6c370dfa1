// HOBOSnet on real sockets across a real partition: four robots, each in its own Linux
// network namespace with its own network stack (UDP broadcast discovery on eth0, TCP at the
// paper's ports), two cells of two robots on bridges joined by one link. The link is cut,
// every robot produces fleet items (patch versions, a grid delta) and finds an object while
// cut off, the link is healed, and every item and every object reaches every robot exactly
// once (HOBOS paper: "our communication system [must] be tolerant of sizeable periods of net
// partitioning"). Skipped, with the reason, where namespaces cannot be made (not root, no
// `ip`, no netns support).
//
// Each node runs in a thread that first enters its robot's namespace, so that every socket
// of its transport, the TCP connections it opens later included, belongs to that namespace.
// Real time runs here, every wait has a deadline; nothing asserts a duration.

#include <gtest/gtest.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "hobos/net/transport/asio_transport.h"
#include "net/netns_lab.h"
#include "net/test_network.h"

namespace hobos::net {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;
using testing::Inbox;
using testing::NetnsLab;

// What the robots' nodes delivered, written by their threads, read by the test.
class Deliveries {
 public:
  explicit Deliveries(std::size_t robots) : inboxes_(robots) {}

  void record(RobotId robot, const NetAction& action) {
    {
      std::lock_guard lock(mutex_);
      Inbox& inbox = inboxes_.at(robot - 1);
      if (const auto* o = std::get_if<DeliverFoundObject>(&action)) inbox.objects.push_back(*o);
      if (const auto* f = std::get_if<DeliverFleetItem>(&action)) inbox.items.push_back(*f);
      ++changes_;
    }
    changed_.notify_all();
  }
  [[nodiscard]] Inbox inbox(RobotId robot) const {
    std::lock_guard lock(mutex_);
    return inboxes_.at(robot - 1);
  }
  // Waits until `done` holds, checking at every delivery and every 0.1 s; false at the
  // deadline.
  bool waitUntil(const std::function<bool()>& done, std::chrono::steady_clock::duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::uint64_t seen = 0;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::unique_lock lock(mutex_);
      changed_.wait_for(lock, 100ms, [&] { return changes_ != seen; });
      seen = changes_;
    }
    return true;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Inbox> inboxes_;
  std::uint64_t changes_ = 0;
};

// One robot's node on its own thread, inside the robot's network namespace. Every
// `app_period_s` the thread runs the robot's application on the node (as a robot's control
// loop would); the test talks to the node only through post() and query().
class NamespacedNode {
 public:
  using Request = std::function<std::vector<NetAction>(HobosNetNode&, double now_s)>;

  NamespacedNode(std::string netns, NetConfig config, RobotId self, AsioTransportConfig transport,
                 AsioTransport::Deliver deliver, Request application, double app_period_s) {
    std::promise<void> ready;
    auto started = ready.get_future();
    thread_ = std::thread([this, netns, config, self, transport, deliver, application, app_period_s,
                           ready = std::move(ready)]() mutable {
      asio::io_context io;
      auto work = asio::make_work_guard(io);
      std::unique_ptr<AsioTransport> node;
      try {
        testing::enterNetworkNamespace(netns);
        node = std::make_unique<AsioTransport>(io, config, self, testing::testKey(), transport,
                                               deliver);
        node->start();
      } catch (...) {
        ready.set_exception(std::current_exception());
        return;
      }
      asio::steady_timer app_timer(io);
      const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(app_period_s));
      std::function<void()> runApplication = [&] {
        node->post([&application](HobosNetNode& n, double now_s) { return application(n, now_s); });
        app_timer.expires_after(period);
        app_timer.async_wait([&](const boost::system::error_code& error) {
          if (!error) runApplication();
        });
      };
      runApplication();
      io_ = &io;
      node_ = node.get();
      ready.set_value();
      io.run();
    });
    try {
      started.get();
    } catch (...) {
      thread_.join();
      throw;
    }
  }

  ~NamespacedNode() {
    asio::post(*io_, [this] {
      node_->stop();
      io_->stop();
    });
    thread_.join();
  }
  NamespacedNode(const NamespacedNode&) = delete;
  NamespacedNode& operator=(const NamespacedNode&) = delete;

  void post(Request request) { node_->post(std::move(request)); }

  // Runs `read` on the node in its thread and returns its result (throws after 5 s).
  template <class T>
  T query(std::function<T(const HobosNetNode&, double now_s)> read) {
    auto promise = std::make_shared<std::promise<T>>();
    auto result = promise->get_future();
    node_->post([promise, read](HobosNetNode& node, double now_s) {
      promise->set_value(read(node, now_s));
      return std::vector<NetAction>{};
    });
    if (result.wait_for(5s) != std::future_status::ready)
      throw std::runtime_error("a node's thread did not answer within 5 s");
    return result.get();
  }

 private:
  std::thread thread_;
  asio::io_context* io_ = nullptr;
  AsioTransport* node_ = nullptr;
};

// The bytes of one version of one item: who made it, which, and a size of its own.
std::vector<std::uint8_t> itemPayload(RobotId origin, std::uint32_t item, std::uint32_t version) {
  const std::size_t bytes = item == 1 ? 20'000 * version : 3'000;  // patch versions, grid delta
  std::vector<std::uint8_t> payload(bytes, std::uint8_t(origin * 16 + item * 4 + version));
  return payload;
}

TEST(NetnsPartitionTest, RobotsCutOffAndHealedGetEveryItemAndObjectExactlyOnce) {
  std::string why_not;
  const auto lab = NetnsLab::create({2, 2}, &why_not);  // cells {1, 2} and {3, 4}
  if (!lab) GTEST_SKIP() << "no network namespaces here: " << why_not;

  NetConfig config;  // the paper's constants and ports, except to see the cut within seconds:
  config.connected_ttl_s = 2.0;
  config.discovery_interval_s = 0.2;
  config.summary_retry_s = 1.0;
  config.fleet_request_timeout_s = 1.0;
  config.fleet_robots = {1, 2, 3, 4};
  // Each cell knows two objects: the digest rule sees that the other cell's differ.
  config.query_on_object_digest_mismatch = true;

  const std::size_t robots = lab->robots();
  const auto cellOf = [](RobotId r) { return (r - 1) / 2; };
  Deliveries deliveries(robots);
  std::vector<std::unique_ptr<NamespacedNode>> nodes;
  for (RobotId r = 1; r <= robots; ++r) {
    AsioTransportConfig transport;
    transport.advertised_host = NetnsLab::robotHost(r);
    transport.discovery_targets = {
        {asio::ip::make_address(NetnsLab::broadcastHost()), config.udp_port}};
    // The robot's control loop: its position at 5 Hz, its general info at 1 Hz.
    auto application = [r, next_state_s = 0.0](HobosNetNode& node, double now_s) mutable {
      node.setPosition({std::uint8_t(r), std::uint8_t(int(now_s * 10) & 0xFF)});
      if (now_s < next_state_s) return std::vector<NetAction>{};
      next_state_s = now_s + 1.0;
      return node.broadcastState({Vec3d(double(r), 0.0, 0.0), now_s}, now_s);
    };
    nodes.push_back(std::make_unique<NamespacedNode>(
        lab->robotNamespace(r), config, r, transport,
        [&deliveries, r](const NetAction& action) { deliveries.record(r, action); }, application,
        0.2));
  }
  const auto node = [&](RobotId r) -> NamespacedNode& { return *nodes.at(r - 1); };
  const auto connectedTo = [&](RobotId r) {
    return node(r).query<std::vector<RobotId>>(
        [](const HobosNetNode& n, double now_s) { return n.peers().connected(now_s); });
  };
  const auto everyRobot = [&](const std::function<bool(RobotId)>& holds) {
    for (RobotId r = 1; r <= robots; ++r)
      if (!holds(r)) return false;
    return true;
  };
  const auto publish = [&](RobotId r, std::uint32_t item, std::uint32_t version) {
    node(r).post([=](HobosNetNode& n, double) {
      n.publishFleetItem(item, version, itemPayload(r, item, version));
      return std::vector<NetAction>{};
    });
  };

  // Joined: everybody finds everybody by broadcast, and a first patch version goes round.
  ASSERT_TRUE(deliveries.waitUntil(
      [&] { return everyRobot([&](RobotId r) { return connectedTo(r).size() == 3; }); }, 20s))
      << "the robots did not discover each other over the bridges";
  for (RobotId r = 1; r <= robots; ++r) publish(r, 1, 1);
  ASSERT_TRUE(deliveries.waitUntil(
      [&] { return everyRobot([&](RobotId r) { return deliveries.inbox(r).items.size() == 3; }); },
      20s));

  // Cut: each robot sees only its cell partner once the others' TTLs expire.
  lab->setCellsJoined(false);
  const auto onlyPartner = [&](RobotId r) {
    const auto peers = connectedTo(r);
    return peers.size() == 1 && cellOf(peers[0]) == cellOf(r);
  };
  ASSERT_TRUE(deliveries.waitUntil([&] { return everyRobot(onlyPartner); }, 20s));

  // Cut off, every robot makes two more patch versions and a grid delta and finds an object;
  // its cell partner gets them, the other cell cannot.
  for (RobotId r = 1; r <= robots; ++r) {
    publish(r, 1, 2);
    publish(r, 1, 3);
    publish(r, 2, 1);
    node(r).post([r](HobosNetNode& n, double) {
      n.reportObjectFound(ObjectId(100 + r), Vec3d(double(r), 2.0, 0.5));
      return std::vector<NetAction>{};
    });
  }
  ASSERT_TRUE(deliveries.waitUntil(
      [&] {
        return everyRobot([&](RobotId r) {
          const Inbox inbox = deliveries.inbox(r);
          return inbox.items.size() == 3 + 3 && inbox.objects.size() == 1;
        });
      },
      20s))
      << "the cell partners did not exchange what they made while cut off";
  for (RobotId r = 1; r <= robots; ++r) {
    const Inbox inbox = deliveries.inbox(r);
    for (const auto& item : inbox.items) {
      if (item.key.version > 1 || item.key.item == 2) {
        EXPECT_EQ(cellOf(item.key.origin), cellOf(r)) << "robot " << r << " got an item made "
                                                      << "in the other cell through the cut";
      }
    }
    ASSERT_EQ(inbox.objects.size(), 1u);
    EXPECT_EQ(cellOf(inbox.objects[0].object.finder), cellOf(r));
    EXPECT_TRUE(onlyPartner(r)) << "robot " << r << " reached the other cell through the cut";
  }

  // Healed: everything reaches everybody.
  lab->setCellsJoined(true);
  const auto complete = [&](RobotId r) {
    const Inbox inbox = deliveries.inbox(r);
    return inbox.items.size() >= 4 * 3 && inbox.objects.size() >= 3;
  };
  ASSERT_TRUE(deliveries.waitUntil([&] { return everyRobot(complete); }, 30s))
      << "not everything crossed the healed link";
  // A while longer, with the cut's resends and retries due: nothing arrives twice.
  const auto until = std::chrono::steady_clock::now() + 2s;
  deliveries.waitUntil([&] { return std::chrono::steady_clock::now() > until; }, 3s);

  for (RobotId r = 1; r <= robots; ++r) {
    const Inbox inbox = deliveries.inbox(r);
    std::map<FleetItemKey, int> times;
    for (const auto& item : inbox.items) {
      ++times[item.key];
      EXPECT_EQ(item.payload, itemPayload(item.key.origin, item.key.item, item.key.version));
    }
    std::set<FleetItemKey> expected;
    for (RobotId origin = 1; origin <= robots; ++origin) {
      if (origin == r) continue;
      for (std::uint32_t v = 1; v <= 3; ++v) expected.insert({origin, 1, v});
      expected.insert({origin, 2, 1});
    }
    std::set<FleetItemKey> received;
    for (const auto& [key, n] : times) {
      received.insert(key);
      EXPECT_EQ(n, 1) << "robot " << r << " got item " << key.item << " v" << key.version
                      << " of robot " << key.origin << " " << n << " times";
    }
    EXPECT_EQ(received, expected) << "robot " << r;

    std::map<ObjectId, int> objects;
    for (const auto& delivered : inbox.objects) {
      const FoundObject& o = delivered.object;
      ++objects[o.id];
      EXPECT_EQ(o.id, ObjectId(100 + o.finder));
      EXPECT_EQ(o.location_world, Vec3d(double(o.finder), 2.0, 0.5));
    }
    std::map<ObjectId, int> once;
    for (RobotId finder = 1; finder <= robots; ++finder)
      if (finder != r) once[ObjectId(100 + finder)] = 1;
    EXPECT_EQ(objects, once) << "robot " << r;
    EXPECT_EQ(node(r).query<std::size_t>(
                  [](const HobosNetNode& n, double) { return n.objects().size(); }),
              robots);
    // No frame was refused but the robot's own broadcasts coming back.
    EXPECT_EQ(node(r).query<std::uint64_t>([](const HobosNetNode& n, double) {
      return n.stats().droppedTotal() - n.stats().dropped(FrameDrop::kOwnFrame);
    }),
              0u)
        << "robot " << r;
  }
}

}  // namespace
}  // namespace hobos::net
