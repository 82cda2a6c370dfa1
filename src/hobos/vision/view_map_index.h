#pragma once
// The query image against every view of a view map at once (the C(i) of view_correspondences.h
// without matching each view in turn): one FLANN forest of randomized k-d trees over all the
// views' descriptors. Each query key asks for its k nearest map keys, and each view among them
// gets the ratio test of feature_matching.h on its own keys: its first neighbour in the list is
// the view's nearest key (d1), its second the view's second nearest (d2). A view with only one
// key in the list has d2 >= the k-th distance, and matches when d1 < ratio * (k-th distance);
// otherwise it does not. A view without a key in the list does not match either.
//
// Why not match view by view: a mapping run holds hundreds of views of ~1000 keys each, and
// brute-force matching against all of them takes seconds per image; the forest answers in
// tens of milliseconds and agrees with it to a few percent (tests/vision, docs/benchmarks.md).

#include <memory>
#include <string>

#include "hobos/vision/view_correspondences.h"
#include "hobos/vision/view_map.h"

namespace hobos::vision {

struct ViewMapIndexConfig {
  double max_distance_ratio = 0.6;  // the ratio test (feature_matching.h)
  // k: map keys looked up per query key. A place seen by many views of the run puts one key of
  // each in the list; k must exceed their number for the views' second keys to show (12 gave
  // 38% fewer matches than brute force on a straight drive, 48 gives 3%).
  int neighbours = 48;
  int trees = 4;    // randomized k-d trees of the forest
  int checks = 64;  // leaves visited per lookup (more: closer to exact)

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

class ViewMapIndex {
 public:
  // Throws InputError for an invalid config. Keeps a reference to `map`: it must outlive the
  // index.
  explicit ViewMapIndex(const ViewMap& map, const ViewMapIndexConfig& config = {});
  ~ViewMapIndex();
  ViewMapIndex(ViewMapIndex&&) noexcept;
  ViewMapIndex& operator=(ViewMapIndex&&) noexcept;

  // Per view, the query's keys that match it; C(i) per location; the naive best view. Not
  // thread-safe (FLANN's search state): one index per thread.
  [[nodiscard]] ViewMapCorrespondences match(const ImageFeatures& query) const;

  [[nodiscard]] const ViewMap& map() const { return *map_; }

 private:
  struct Forest;
  const ViewMap* map_;
  ViewMapIndexConfig config_;
  std::unique_ptr<Forest> forest_;
};

}  // namespace hobos::vision
