#pragma once
// The baseline of the paper's Eq. (7) discussion: a Voronoi partition, made geodesic for the
// non-convex floor plan (distances are shortest 4-connected paths through free squares, so a
// region bends around obstacles as in the paper's Fig. 8), improved by Lloyd's iteration:
// assign every square to its nearest generator, move each generator to its region's geodesic
// centroid, repeat until no generator moves or a cap.

#include <string>
#include <vector>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"

namespace hobos::deploy {

struct VoronoiConfig {
  int max_iterations = 100;  // Lloyd steps at most (not in the paper)
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct VoronoiResult {
  Partition partition;          // of the final generators
  std::vector<int> generators;  // final generator squares, region k's is generators[k]
  int iterations = 0;           // Lloyd steps made
  bool converged = false;       // the last step moved no generator
};

// Geodesic nearest-generator assignment: one breadth-first search from all generators at once;
// a square at equal distance from several goes to the one whose wave reaches it first (the
// lower index among those of its nearest neighbours' labels). Regions are contiguous.
[[nodiscard]] Partition assignNearestGenerator(const FloorPlan& plan,
                                               const std::vector<int>& generators);

// The square of a region with the least sum of squared geodesic distances (inside the region)
// to the region's squares: the geodesic counterpart of the centroid. Ties go to the lowest
// index; -1 for an empty region.
[[nodiscard]] int geodesicCentroid(const FloorPlan& plan, const Partition& partition, int region);

// Lloyd's iteration from the given generators (distinct free squares). Throws InputError for
// an invalid config, no generator, or a generator that is not a free square.
[[nodiscard]] VoronoiResult geodesicVoronoi(const FloorPlan& plan, std::vector<int> generators,
                                            const VoronoiConfig& config = {});

}  // namespace hobos::deploy
