// `hobos scavenge` on bad input: a missing floor plan, malformed YAML, a broken image, a plan
// that does not cover the robots' starts and view links out of range each end the program
// with a non-zero status and a message naming the file or the flag, never a crash.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "hobos/io/map_server_file.h"
#include "support/temp_folder.h"

namespace hobos::mission {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;  // the exit status, -1 when killed by a signal
  std::string output;
};

// Runs `hobos scavenge` with the arguments, its output and errors together.
Outcome scavenge(const std::string& arguments) {
  const std::string command = std::string(HOBOS_CLI) + " scavenge " + arguments + " 2>&1";
  Outcome outcome;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return outcome;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof(buffer), pipe))
    outcome.output.append(buffer, n);
  const int status = ::pclose(pipe);
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Expects a failed run (an exit status, no signal) whose message holds `needle`.
void expectRefused(const std::string& arguments, const std::string& needle) {
  const Outcome o = scavenge(arguments);
  EXPECT_GT(o.status, 0) << o.output;
  EXPECT_NE(o.output.find(needle), std::string::npos) << o.output;
}

TEST(ScavengeCli, BadFloorPlansAreNamedAndRefused) {
  const test::TempFolder dir("hobos_scavenge_cli");
  const std::string out = " --out " + (dir.path() / "out").string();

  expectRefused("--floor-plan " + (dir.path() / "missing.yaml").string() + out, "missing.yaml");

  writeText(dir.path() / "malformed.yaml", "image: plan.pgm\nresolution: [0.1\n");
  expectRefused("--floor-plan " + (dir.path() / "malformed.yaml").string() + out,
                "malformed.yaml:");

  writeText(dir.path() / "empty.yaml", "");
  expectRefused("--floor-plan " + (dir.path() / "empty.yaml").string() + out, "empty.yaml");

  writeText(dir.path() / "broken.yaml",
            "image: broken.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  writeText(dir.path() / "broken.pgm", "P5\n4 4\n255\n\x01\x02");
  expectRefused("--floor-plan " + (dir.path() / "broken.yaml").string() + out, "broken.pgm");

  // A well-formed plan of 2 m x 2 m far from the office's starts.
  io::MapServerMap far;
  far.width = far.height = 20;
  far.resolution_m = 0.1;
  far.origin_x_m = 100.0;
  far.cells.assign(400, io::kMapFree);
  io::writeMapServer(dir.path() / "far.yaml", far);
  expectRefused("--robots 2 --floor-plan " + (dir.path() / "far.yaml").string() + out,
                "does not cover");
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "metrics.json"));
}

TEST(ScavengeCli, ViewLinksOutOfRangeAreNamedAndRefused) {
  const test::TempFolder dir("hobos_scavenge_cli_links");
  const std::string out = " --out " + (dir.path() / "out").string();
  expectRefused("--link-views-within -1" + out, "--link-views-within");
  expectRefused("--link-views-within 1 --link-views-angle 200" + out, "--link-views-angle");
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace hobos::mission
