// The scaling table of the scavenger hunt from run summaries: medians over seeds, the speed-up
// against the smallest team, runs that did not find everything marked as lower bounds.

#include <gtest/gtest.h>

#include "hobos/mission/scavenge_experiment.h"

namespace hobos::mission {
namespace {

ScavengeRunSummary run(int robots, std::uint64_t seed, double all_found_s, double end_s) {
  ScavengeRunSummary r;
  r.robots = robots;
  r.seed = seed;
  r.objects = 5;
  r.found = all_found_s >= 0.0 ? 5 : 4;
  r.all_found_s = all_found_s;
  r.sim_time_s = end_s;
  r.mean_error_m = 0.2;
  return r;
}

TEST(ScavengeExperiment, TheTableHoldsMediansAndSpeedUps) {
  const std::vector<ScavengeRunSummary> runs = {run(1, 1, 400.0, 400.0), run(1, 2, 600.0, 600.0),
                                                run(1, 3, 500.0, 500.0), run(4, 1, 200.0, 200.0),
                                                run(4, 2, -1.0, 300.0),  run(4, 3, 100.0, 100.0)};
  const std::string table = scavengeTableMarkdown(runs);
  // One robot: median 500 s; four: median of 200, 300 (a lower bound) and 100 is 200 s.
  EXPECT_NE(table.find("| 1 | 3 | 3 | 500.0 | 1.00 | 1.00 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 4 | 3 | 2 | 200.0 (>=) | 2.50 | 4.00 |"), std::string::npos) << table;
  const std::string csv = scavengeRunsCsv(runs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_NE(csv.find("4,2,4,5,-1.00,300.00,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace hobos::mission
