// deploy_bench: area deployment on the HOBOS paper's two kinds of space (the U-shaped map of
// Fig. 9 and the map with holes of Fig. 10): the Potts model (Eq. 8) against the geodesic
// Voronoi (Lloyd) baseline of the Eq. (7) discussion, both from the same uniformly sampled
// agent squares, and the grown start the Potts model improves on. Prints, per map and agent
// count, the median over seeds of the area imbalance (largest / smallest region), the
// coefficient of variation of the areas, the boundary length and the time, and how many runs
// gave contiguous regions; the worst imbalance and the worst spread (largest minus smallest
// area) over the seeds as well.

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
  CLI11_PARSE(app, argc, argv);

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
