// deploy_bench: area deployment on the HOBOS paper's two kinds of space (the U-shaped map of
// Fig. 9 and the map with holes of Fig. 10): the Potts model (Eq. 8) against the geodesic
// Voronoi (Lloyd) baseline of the Eq. (7) discussion, both from the same uniformly sampled
// agent squares, and the grown start the Potts model improves on. Prints, per map and agent
// count, the median over seeds of the area imbalance (largest / smallest region), the
// coefficient of variation of the areas, the boundary length and the time, and how many runs
// gave contiguous regions; the worst imbalance and the worst spread (largest minus smallest
// area) over the seeds as well.
//
// With --distributed, a second table: the centralized Potts model against the distributed one
// (deploy/distributed_potts.h, all nodes in one process, messages through an in-process
// channel with --delay-max rounds of delay and --loss), with the rounds (sweeps for the
// centralized model), the messages and their bytes; --paper-only adds the distributed model
// under the paper's constraints alone (no taker rule, no routing, no piece transfers).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hobos/deploy/agent_placement.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/geodesic_voronoi.h"
#include "hobos/deploy/in_process_potts.h"
#include "hobos/deploy/paper_floor_plans.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/deploy/region_growing.h"

namespace {

using namespace hobos::deploy;

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Runs {
  std::vector<double> imbalance, cv, boundary, time_ms, sweeps, spread;
  int contiguous = 0;
  void add(const PartitionMetrics& m, double time_s, double sweep_count = 0.0) {
    imbalance.push_back(m.imbalance);
    spread.push_back(m.max_area - m.min_area);
    cv.push_back(m.area_cv);
    boundary.push_back(m.boundary_length);
    time_ms.push_back(1e3 * time_s);
    sweeps.push_back(sweep_count);
    contiguous += m.contiguous && m.unclaimed_free_squares == 0 ? 1 : 0;
  }
};

void printRow(const char* map, int agents, const char* method, const Runs& r, int seeds,
              bool with_sweeps) {
  std::printf("| %s | %d | %s | %.3f | %.3f | %.0f | %.4f | %d/%d | %.0f | %.1f | %s |\n", map,
              agents, method, median(r.imbalance),
              *std::max_element(r.imbalance.begin(), r.imbalance.end()),
              *std::max_element(r.spread.begin(), r.spread.end()), median(r.cv), r.contiguous,
              seeds, median(r.boundary), median(r.time_ms),
              with_sweeps ? std::to_string(static_cast<int>(median(r.sweeps))).c_str() : "-");
}

struct DistributedRuns {
  Runs quality;
  std::vector<double> rounds, messages, kilobytes;
  int agreed = 0;
};

void printDistributedRow(const char* map, int agents, const char* method, const DistributedRuns& r,
                         int seeds) {
  std::printf(
      "| %s | %d | %s | %.3f | %.3f | %.0f | %.4f | %d/%d | %d/%d | %.0f | %.0f | %.0f | %.0f | "
      "%.1f |\n",
      map, agents, method, median(r.quality.imbalance),
      *std::max_element(r.quality.imbalance.begin(), r.quality.imbalance.end()),
      *std::max_element(r.quality.spread.begin(), r.quality.spread.end()), median(r.quality.cv),
      r.quality.contiguous, seeds, r.agreed, seeds, median(r.quality.boundary), median(r.rounds),
      median(r.messages), median(r.kilobytes), median(r.quality.time_ms));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Area deployment: Potts model against geodesic Voronoi (Lloyd)"};
  std::vector<int> agent_counts = {2, 3, 5, 10, 20, 50};
  int seeds = 5;
  std::uint64_t first_seed = 1;
  std::string maps = "u,holes";
  DeploymentConfig config;
  VoronoiConfig voronoi;
  app.add_option("--agents", agent_counts, "agent counts")->delimiter(',');
  app.add_option("--seeds", seeds, "seeds per case (median reported)")->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", first_seed, "first seed");
  app.add_option("--maps", maps, "maps: u, holes or u,holes");
  app.add_option("--high-beta", config.potts.high_temperature_beta, "high-temperature beta");
  app.add_option("--low-beta", config.potts.low_temperature_beta, "low-temperature beta");
  app.add_option("--max-high-sweeps", config.potts.max_high_temperature_sweeps,
                 "high-temperature sweeps at most");
  app.add_option("--low-sweeps", config.potts.low_temperature_sweeps, "low-temperature sweeps");
  app.add_option("--low-slack", config.potts.low_temperature_area_slack,
                 "smoothing may take a region this many squares below the optimal area");
  app.add_option("--lloyd-iterations", voronoi.max_iterations, "Lloyd steps at most");
  bool distributed = false, paper_only = false;
  ExchangeChannel channel;
  app.add_flag("--distributed", distributed,
               "compare the distributed Potts model with the centralized one instead");
  app.add_flag("--paper-only", paper_only,
               "--distributed: also the distributed model under the paper's constraints alone");
  app.add_option("--delay-max", channel.max_delay_rounds,
                 "--distributed: messages take 1..this many rounds");
  app.add_option("--loss", channel.loss, "--distributed: share of messages lost");
  CLI11_PARSE(app, argc, argv);

  if (distributed) {
    std::printf(
        "| map | agents | method | imbalance max/min | worst imbalance | worst spread (squares) | "
        "area CV | contiguous | agreed | boundary length | rounds | messages | kB sent | "
        "time (ms) |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    DistributedPottsConfig extended;
    extended.potts = config.potts;
    DistributedPottsConfig paper = extended;
    paper.taker_at_most_optimal = false;
    paper.route_to_smaller = false;
    paper.potts.stall_sweeps_before_piece_transfers = -1;
    for (const auto& [name, plan] :
         {std::pair<const char*, FloorPlan>{"U", uShapedFloorPlan()},
          std::pair<const char*, FloorPlan>{"holes", floorPlanWithHoles()}}) {
      if (maps.find(name == std::string("U") ? "u" : "holes") == std::string::npos) continue;
      for (const int agents : agent_counts) {
        DistributedRuns central, dist, dist_paper;
        for (int k = 0; k < seeds; ++k) {
          config.seed = first_seed + static_cast<std::uint64_t>(k);
          channel.seed = config.seed;
          Deployment d;
          const double potts_s = seconds([&] { d = deployAgents(plan, agents, config); });
          central.quality.add(measurePartition(d.region, d.equalized), potts_s);
          central.rounds.push_back(d.potts.high_temperature_sweeps +
                                   d.potts.low_temperature_sweeps);
          central.messages.push_back(0);
          central.kilobytes.push_back(0);
          ++central.agreed;
          using Case = std::pair<DistributedRuns*, const DistributedPottsConfig*>;
          for (const auto& [runs, cfg] : {Case{&dist, &extended}, Case{&dist_paper, &paper}}) {
            if (runs == &dist_paper && !paper_only) continue;
            InProcessPottsRun r;
            const DistributedPottsConfig& node_config = *cfg;
            const double s = seconds([&] {
              r = runInProcessPotts(plan, agents, config, node_config, channel,
                                    2 * config.potts.max_high_temperature_sweeps + 1000);
            });
            runs->quality.add(measurePartition(r.start.region, r.partition), s);
            runs->rounds.push_back(r.rounds);
            runs->messages.push_back(static_cast<double>(r.messages_sent));
            runs->kilobytes.push_back(static_cast<double>(r.bytes_sent) / 1e3);
            runs->agreed += r.agreed ? 1 : 0;
          }
        }
        printDistributedRow(name, agents, "Potts (Eq. 8), centralized", central, seeds);
        printDistributedRow(name, agents, "distributed Potts", dist, seeds);
        if (paper_only)
          printDistributedRow(name, agents, "distributed, paper's constraints only", dist_paper,
                              seeds);
      }
    }
    return 0;
  }

  std::printf(
      "| map | agents | method | imbalance max/min | worst imbalance | worst spread (squares) | "
      "area CV | contiguous | boundary length | time (ms) | high-T sweeps or Lloyd steps |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& [name, plan] :
       {std::pair<const char*, FloorPlan>{"U", uShapedFloorPlan()},
        std::pair<const char*, FloorPlan>{"holes", floorPlanWithHoles()}}) {
    if (maps.find(name == std::string("U") ? "u" : "holes") == std::string::npos) continue;
    for (const int agents : agent_counts) {
      Runs grown, potts, lloyd;
      for (int k = 0; k < seeds; ++k) {
        config.seed = first_seed + static_cast<std::uint64_t>(k);
        Deployment d;
        const double potts_s = seconds([&] { d = deployAgents(plan, agents, config); });
        // The grown start alone (placement and growth), timed apart.
        const double grow_s = seconds([&] {
          std::mt19937_64 rng(config.seed);
          const auto squares = sampleAgentSquares(d.region, agents, rng);
          (void)growRegions(d.region, squares);
        });
        grown.add(measurePartition(d.region, d.grown), grow_s);
        potts.add(measurePartition(d.region, d.equalized), potts_s,
                  d.potts.high_temperature_sweeps);
        VoronoiResult v;
        const double lloyd_s =
            seconds([&] { v = geodesicVoronoi(d.region, d.agent_squares, voronoi); });
        lloyd.add(measurePartition(d.region, v.partition), lloyd_s, v.iterations);
      }
      printRow(name, agents, "grown start", grown, seeds, false);
      printRow(name, agents, "Potts (Eq. 8)", potts, seeds, true);
      printRow(name, agents, "geodesic Voronoi (Lloyd)", lloyd, seeds, true);
    }
  }
  return 0;
}
