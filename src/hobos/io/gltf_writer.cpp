#include "hobos/io/gltf_writer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "hobos/io/atomic_file.h"
#include "hobos/io/mesh_bytes.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

// glTF's numbers (glTF 2.0 specification, 3.6 and 4.4).
constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kGlbVersion = 2;
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

// Z-up world to glTF's Y-up: (x, y, z) -> (x, z, -y).
Vec3f toYUp(const Vec3f& p_world) { return {p_world.x(), p_world.z(), -p_world.y()}; }

// An sRGB byte as a linear value in [0, 1] (IEC 61966-2-1).
double srgbToLinear(std::uint8_t byte) {
  const double c = byte / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

void checkMesh(const TriangleMesh& mesh) {
  checkMeshIsWhole(mesh, "writeGlb");
  for (const Vec3f& v : mesh.vertices)
    if (!v.allFinite()) throw std::invalid_argument("writeGlb: a vertex is not finite");
}

void writeUint32(std::ostream& out, std::uint32_t value) {
  std::vector<char> bytes;
  appendLittleEndian(bytes, value);
  out.write(bytes.data(), 4);
}

// The parts of the BIN chunk, one buffer view each, in this order.
struct BinLayout {
  std::size_t positions = 0, normals = 0, colors = 0, indices = 0;  // bytes of each
  [[nodiscard]] std::size_t total() const { return positions + normals + colors + indices; }
};

BinLayout binLayout(const TriangleMesh& mesh) {
  BinLayout layout;
  if (mesh.triangles.empty()) return layout;
  const std::size_t n = mesh.vertices.size();
  layout.positions = n * 12;
  layout.normals = mesh.normals.empty() ? 0 : n * 12;
  layout.colors = mesh.colors.empty() ? 0 : n * 8;
  layout.indices = mesh.triangles.size() * 12;
  return layout;
}

nlohmann::json gltfJson(const TriangleMesh& mesh, const BinLayout& layout,
                        const std::string& name) {
  nlohmann::json gltf = {{"asset", {{"version", "2.0"}, {"generator", "HOBOS"}}}, {"scene", 0}};
  if (mesh.triangles.empty()) {
    gltf["scenes"] = nlohmann::json::array({nlohmann::json::object({{"name", name}})});
    return gltf;
  }
  Vec3f min = Vec3f::Constant(std::numeric_limits<float>::max());
  Vec3f max = Vec3f::Constant(std::numeric_limits<float>::lowest());
  for (const Vec3f& v : mesh.vertices) {
    const Vec3f p = toYUp(v);
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  const std::size_t n = mesh.vertices.size();
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  nlohmann::json attributes = nlohmann::json::object();
  std::size_t offset = 0;
  auto addView = [&](std::size_t bytes, int target) {
    views.push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
    offset += bytes;
    return views.size() - 1;
  };
  attributes["POSITION"] = accessors.size();
  accessors.push_back({{"bufferView", addView(layout.positions, kArrayBuffer)},
                       {"componentType", kFloat},
                       {"count", n},
                       {"type", "VEC3"},
                       {"min", nlohmann::json::array({min.x(), min.y(), min.z()})},
                       {"max", nlohmann::json::array({max.x(), max.y(), max.z()})}});
  if (layout.normals > 0) {
    attributes["NORMAL"] = accessors.size();
    accessors.push_back({{"bufferView", addView(layout.normals, kArrayBuffer)},
                         {"componentType", kFloat},
                         {"count", n},
                         {"type", "VEC3"}});
  }
  if (layout.colors > 0) {
    attributes["COLOR_0"] = accessors.size();
    accessors.push_back({{"bufferView", addView(layout.colors, kArrayBuffer)},
                         {"componentType", kUnsignedShort},
                         {"normalized", true},
                         {"count", n},
                         {"type", "VEC4"}});
  }
  const std::size_t indices = accessors.size();
  accessors.push_back({{"bufferView", addView(layout.indices, kElementArrayBuffer)},
                       {"componentType", kUnsignedInt},
                       {"count", mesh.triangles.size() * 3},
                       {"type", "SCALAR"}});
  using nlohmann::json;
  json primitive = {
      {"attributes", attributes}, {"indices", indices}, {"material", 0}, {"mode", kTriangles}};
  json material = {{"name", name},
                   {"pbrMetallicRoughness",
                    {{"baseColorFactor", json::array({1.0, 1.0, 1.0, 1.0})},
                     {"metallicFactor", 0.0},
                     {"roughnessFactor", 1.0}}},
                   {"doubleSided", true}};
  gltf["scenes"] = json::array({json{{"name", name}, {"nodes", json::array({0})}}});
  gltf["nodes"] = json::array({json{{"name", name}, {"mesh", 0}}});
  gltf["meshes"] =
      json::array({json{{"name", name}, {"primitives", json::array({std::move(primitive)})}}});
  gltf["materials"] = json::array({std::move(material)});
  gltf["buffers"] = json::array({json{{"byteLength", layout.total()}}});
  gltf["bufferViews"] = views;
  gltf["accessors"] = accessors;
  return gltf;
}

// Writes the BIN chunk's data: positions, normals, colours, indices.
void writeBin(std::ostream& out, const TriangleMesh& mesh) {
  constexpr std::size_t kFlushBytes = 1 << 20;
  std::vector<char> buffer;
  buffer.reserve(kFlushBytes + 64);
  auto flush = [&](bool force) {
    if (buffer.size() >= kFlushBytes || (force && !buffer.empty())) {
      out.write(buffer.data(), std::streamsize(buffer.size()));
      buffer.clear();
    }
  };
  for (const Vec3f& v : mesh.vertices) {
    const Vec3f p = toYUp(v);
    for (int k = 0; k < 3; ++k) appendLittleEndian(buffer, p[k]);
    flush(false);
  }
  for (const Vec3f& normal : mesh.normals) {
    // Unit length as glTF requires; a degenerate normal points up.
    const float length = normal.norm();
    const Vec3f unit =
        std::isfinite(length) && length > 1e-12f ? Vec3f(normal / length) : Vec3f(0.0f, 0.0f, 1.0f);
    const Vec3f n = toYUp(unit);
    for (int k = 0; k < 3; ++k) appendLittleEndian(buffer, n[k]);
    flush(false);
  }
  if (!mesh.colors.empty()) {
    std::array<std::uint16_t, 256> linear{};
    for (int b = 0; b < 256; ++b)
      linear[std::size_t(b)] = std::uint16_t(std::lround(srgbToLinear(std::uint8_t(b)) * 65535.0));
    for (const Rgb8& c : mesh.colors) {
      for (const std::uint8_t byte : {c.r, c.g, c.b}) appendLittleEndian(buffer, linear[byte]);
      appendLittleEndian(buffer, std::uint16_t(65535));
      flush(false);
    }
  }
  for (const auto& triangle : mesh.triangles) {
    for (const std::uint32_t v : triangle) appendLittleEndian(buffer, v);
    flush(false);
  }
  flush(true);
}

}  // namespace

void writeGlb(const fs::path& path, const TriangleMesh& mesh_world, const std::string& name) {
  checkMesh(mesh_world);
  const BinLayout layout = binLayout(mesh_world);
  std::string json = gltfJson(mesh_world, layout, name).dump();
  json.append((4 - json.size() % 4) % 4, ' ');  // chunks are 4-byte aligned; JSON pads with spaces
  // Every part of the BIN chunk is a multiple of 4 bytes, so it needs no padding.
  const bool has_bin = layout.total() > 0;
  const std::uint64_t length =
      12 + 8 + std::uint64_t(json.size()) + (has_bin ? 8 + std::uint64_t(layout.total()) : 0);
  if (length > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("writeGlb: the mesh needs " + std::to_string(length) +
                                " bytes, more than GLB's 4 GiB");
  writeFileAtomically(path, [&](std::ostream& out) {
    writeUint32(out, kGlbMagic);
    writeUint32(out, kGlbVersion);
    writeUint32(out, std::uint32_t(length));
    writeUint32(out, std::uint32_t(json.size()));
    writeUint32(out, kChunkJson);
    out.write(json.data(), std::streamsize(json.size()));
    if (!has_bin) return;
    writeUint32(out, std::uint32_t(layout.total()));
    writeUint32(out, kChunkBin);
    writeBin(out, mesh_world);
  });
}

}  // namespace hobos::io
