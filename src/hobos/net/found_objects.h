#pragma once
// The objects a robot knows have been found in the whole fleet (HOBOS paper, "State
// Update": the count travels in general info, the list in objects found).

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "hobos/net/wire_messages.h"

namespace hobos::net {

class FoundObjects {
 public:
  // False if the object was known already (the first report of it is kept).
  bool add(const FoundObject& object) {
    if (!objects_.try_emplace(object.id, object).second) return false;
    digest_ ^= mix(object.id);
    return true;
  }
  [[nodiscard]] std::size_t size() const { return objects_.size(); }
  // Order-free digest of the ids: equal sets have equal digests.
  [[nodiscard]] std::uint64_t digest() const { return digest_; }
  [[nodiscard]] std::vector<FoundObject> all() const {
    std::vector<FoundObject> out;
    out.reserve(objects_.size());
    for (const auto& [id, object] : objects_) out.push_back(object);
    return out;
  }

 private:
  static std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }
  std::map<ObjectId, FoundObject> objects_;
  std::uint64_t digest_ = 0;
};

}  // namespace hobos::net
