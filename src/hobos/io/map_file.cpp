#include "hobos/io/map_file.h"

#include "hobos/io/atomic_file.h"

namespace hobos::io {

void saveMap(const std::filesystem::path& path, const manifold::ManifoldMap& map) {
  writeFileAtomically(path, manifold::encodeManifoldMap(map));
}

manifold::ManifoldMap loadMap(const std::filesystem::path& path,
                              const manifold::PrivateMapConfig& config) {
  return manifold::decodeManifoldMap(readFileBytes(path), config, path.string());
}

}  // namespace hobos::io
