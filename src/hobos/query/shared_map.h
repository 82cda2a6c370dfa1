#pragma once
// A manifold map shared between a mapping thread (integration) and query threads
// (planners): readers hold a shared lock, the writer a unique one. The TSDF's hash maps are
// not safe for concurrent insert and find, so every access goes through read() or write().

#include <mutex>
#include <shared_mutex>
#include <utility>

#include "hobos/manifold/manifold_map.h"

namespace hobos::query {

class SharedMap {
 public:
  SharedMap(RobotId robot, manifold::PrivateMapConfig config) : map_(robot, config) {}
  SharedMap(const SharedMap&) = delete;
  SharedMap& operator=(const SharedMap&) = delete;

  // Calls f(const ManifoldMap&) under a shared lock; returns what f returns. Nothing f
  // returns may refer into the map after the call.
  template <typename F>
  auto read(F&& f) const {
    std::shared_lock lock(mutex_);
    return std::forward<F>(f)(std::as_const(map_));
  }
  // Calls f(ManifoldMap&) under a unique lock; returns what f returns.
  template <typename F>
  auto write(F&& f) {
    std::unique_lock lock(mutex_);
    return std::forward<F>(f)(map_);
  }

 private:
  mutable std::shared_mutex mutex_;
  manifold::ManifoldMap map_;
};

}  // namespace hobos::query
