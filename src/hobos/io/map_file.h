#pragma once
// Manifold map files (.hmap): the whole map, every patch with its key and pose, written
// atomically; a damaged file is refused with a message naming it.

#include <filesystem>

#include "hobos/manifold/manifold_map.h"

namespace hobos::io {

void saveMap(const std::filesystem::path& path, const manifold::ManifoldMap& map);
[[nodiscard]] manifold::ManifoldMap loadMap(const std::filesystem::path& path,
                                            const manifold::PrivateMapConfig& config = {});

}  // namespace hobos::io
