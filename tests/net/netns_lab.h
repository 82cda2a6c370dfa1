#pragma once
// A small Linux network for tests, made of network namespaces (`ip netns`): one namespace per
// robot, each with an interface eth0 at 10.77.0.<robot>/24, and a hub namespace in which the
// robots' veth ends hang on bridges. Robots are split into cells, one bridge each; the cells'
// bridges are joined by one veth pair, the link a test cuts and heals. Everything lives inside
// namespaces named after this process, so parallel test runs never collide and the host's
// own network is never touched; deleting the namespaces removes every interface.
//
// Needs root (CAP_NET_ADMIN and CAP_SYS_ADMIN) and iproute2's `ip`; NetnsLab::create says
// why it cannot make the lab otherwise, for the test to skip.

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hobos::net::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a shell command line made by the test itself (no outside input in it).
inline CommandResult runCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    result.output = "popen failed: " + std::string(std::strerror(errno));
    return result;
  }
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), int(buffer.size()), pipe) != nullptr)
    result.output += buffer.data();
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

class NetnsLab {
 public:
  static constexpr const char* kPrefix = "hobosnet-";

  // cells[c] = how many robots hang on cell c's bridge; robots are numbered 1, 2, ... across
  // the cells in order. Returns the lab, or in `why_not` what is missing.
  static std::unique_ptr<NetnsLab> create(const std::vector<std::size_t>& cells,
                                          std::string* why_not) {
    if (::geteuid() != 0) {
      *why_not = "needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN) to make network namespaces";
      return nullptr;
    }
    if (runCommand("ip -V").exit_code != 0) {
      *why_not = "no `ip` command (Debian package iproute2; scripts/setup installs it)";
      return nullptr;
    }
    sweepStale();
    std::unique_ptr<NetnsLab> lab(new NetnsLab());
    if (const auto error = lab->build(cells)) {
      *why_not = *error;
      return nullptr;  // the destructor removed what was made
    }
    return lab;
  }

  ~NetnsLab() {
    for (auto it = created_.rbegin(); it != created_.rend(); ++it)
      (void)runCommand("ip netns delete " + *it);
  }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  [[nodiscard]] std::size_t robots() const { return robot_namespaces_.size(); }
  // The namespace of robot r (1-based) and its address.
  [[nodiscard]] const std::string& robotNamespace(std::size_t r) const {
    return robot_namespaces_.at(r - 1);
  }
  [[nodiscard]] static std::string robotHost(std::size_t r) {
    return "10.77.0." + std::to_string(r);
  }
  [[nodiscard]] static std::string broadcastHost() { return "10.77.0.255"; }

  // Cuts (or heals) the link between the cells' bridges. Throws with ip's message on failure.
  void setCellsJoined(bool joined) {
    must("ip -n " + hub_ + " link set cells0 " + (joined ? "up" : "down"));
  }

 private:
  NetnsLab() {
    std::random_device random;
    std::ostringstream name;
    name << kPrefix << ::getpid() << "-" << std::hex << (random() & 0xFFFFFF) << "-";
    base_ = name.str();
  }

  // Deletes the namespaces of earlier runs whose process is gone (killed by a timeout or a
  // crash before its destructor ran).
  static void sweepStale() {
    std::istringstream list(runCommand("ip netns list").output);
    for (std::string line; std::getline(list, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind(kPrefix, 0) != 0) continue;
      const std::string rest = name.substr(std::strlen(kPrefix));
      const pid_t pid = pid_t(std::atol(rest.substr(0, rest.find('-')).c_str()));
      if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH)
        (void)runCommand("ip netns delete " + name);
    }
  }

  std::optional<std::string> addNamespace(const std::string& name) {
    const auto result = runCommand("ip netns add " + name);
    if (result.exit_code != 0)
      return "cannot make network namespace " + name + " (`ip netns add`): " + result.output;
    created_.push_back(name);
    return std::nullopt;
  }

  std::optional<std::string> build(const std::vector<std::size_t>& cells) {
    hub_ = base_ + "hub";
    if (auto error = addNamespace(hub_)) return error;
    std::vector<std::string> commands;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string bridge = "br" + std::to_string(c);
      commands.push_back("ip -n " + hub_ + " link add " + bridge + " type bridge");
      commands.push_back("ip -n " + hub_ + " link set " + bridge + " up");
    }
    // The link between the cells: a veth pair from bridge 0 to bridge 1 (two cells at most).
    if (cells.size() == 2) {
      commands.push_back("ip -n " + hub_ + " link add cells0 type veth peer name cells1");
      for (int end = 0; end < 2; ++end) {
        const std::string veth = "cells" + std::to_string(end);
        commands.push_back("ip -n " + hub_ + " link set " + veth + " master br" +
                           std::to_string(end));
        commands.push_back("ip -n " + hub_ + " link set " + veth + " up");
      }
    } else if (cells.size() != 1) {
      return std::string("NetnsLab: one or two cells only");
    }
    std::size_t robot = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      for (std::size_t k = 0; k < cells[c]; ++k) {
        ++robot;
        const std::string ns = base_ + "r" + std::to_string(robot);
        if (auto error = addNamespace(ns)) return error;
        robot_namespaces_.push_back(ns);
        const std::string port = "r" + std::to_string(robot);
        commands.push_back("ip -n " + hub_ + " link add " + port +
                           " type veth peer name eth0 netns " + ns);
        commands.push_back("ip -n " + hub_ + " link set " + port + " master br" +
                           std::to_string(c));
        commands.push_back("ip -n " + hub_ + " link set " + port + " up");
        commands.push_back("ip -n " + ns + " addr add " + robotHost(robot) + "/24 broadcast " +
                           broadcastHost() + " dev eth0");
        commands.push_back("ip -n " + ns + " link set eth0 up");
        commands.push_back("ip -n " + ns + " link set lo up");
      }
    }
    for (const auto& command : commands) {
      const auto result = runCommand(command);
      if (result.exit_code != 0) return "`" + command + "` failed: " + result.output;
    }
    return std::nullopt;
  }

  void must(const std::string& command) {
    const auto result = runCommand(command);
    if (result.exit_code != 0)
      throw std::runtime_error("`" + command + "` failed: " + result.output);
  }

  std::string base_;
  std::string hub_;
  std::vector<std::string> created_;
  std::vector<std::string> robot_namespaces_;
};

// Moves the calling thread into network namespace `name` (made by `ip netns add`): every
// socket it opens from then on belongs to that namespace. Throws on failure.
inline void enterNetworkNamespace(const std::string& name) {
  const std::string path = "/run/netns/" + name;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  const int result = ::setns(fd, CLONE_NEWNET);
  const int error = errno;
  ::close(fd);
  if (result != 0)
    throw std::runtime_error("setns(" + path + "): " + std::string(std::strerror(error)));
}

}  // namespace hobos::net::testing
