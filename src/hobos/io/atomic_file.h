#pragma once
// Files written whole or not at all: the bytes go to a temporary file in the same folder,
// which is flushed and then renamed over the destination.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <vector>

namespace hobos::io {

// Calls `write` with a stream to the temporary file, then renames it to `path`. Throws
// InputError naming the path if anything fails; `path` is then left as it was.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);
void writeFileAtomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

// Throws InputError naming the path if it cannot be read.
[[nodiscard]] std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path);

}  // namespace hobos::io
