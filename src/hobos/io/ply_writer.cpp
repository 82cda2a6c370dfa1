#include "hobos/io/ply_writer.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"
#include "hobos/io/mesh_bytes.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

void checkMesh(const TriangleMesh& mesh) {
  checkMeshIsWhole(mesh, "writePly");
  if (mesh.vertices.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("writePly: too many vertices for int indices");
}

std::string plyHeader(const TriangleMesh& mesh) {
  std::string header =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment HOBOS triangle mesh\n";
  header += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (!mesh.normals.empty()) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (!mesh.colors.empty())
    header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  header += "property list uchar int vertex_indices\n";
  header += "end_header\n";
  return header;
}

// ---------------------------------------------------------------------------------------------
// Reading.

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<ScalarType> parseScalarType(std::string_view name) {
  if (name == "char" || name == "int8") return ScalarType::kInt8;
  if (name == "uchar" || name == "uint8") return ScalarType::kUint8;
  if (name == "short" || name == "int16") return ScalarType::kInt16;
  if (name == "ushort" || name == "uint16") return ScalarType::kUint16;
  if (name == "int" || name == "int32") return ScalarType::kInt32;
  if (name == "uint" || name == "uint32") return ScalarType::kUint32;
  if (name == "float" || name == "float32") return ScalarType::kFloat32;
  if (name == "double" || name == "float64") return ScalarType::kFloat64;
  return std::nullopt;
}

std::size_t scalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kFloat64:
      return 8;
  }
  return 0;
}

bool isInteger(ScalarType type) {
  return type != ScalarType::kFloat32 && type != ScalarType::kFloat64;
}

template <typename T>
T loadLittleEndian(const std::uint8_t* bytes) {
  std::uint8_t copy[sizeof(T)];
  std::memcpy(copy, bytes, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(copy, copy + sizeof(T));
  T value;
  std::memcpy(&value, copy, sizeof(T));
  return value;
}

double loadScalar(ScalarType type, const std::uint8_t* bytes) {
  switch (type) {
    case ScalarType::kInt8:
      return loadLittleEndian<std::int8_t>(bytes);
    case ScalarType::kUint8:
      return loadLittleEndian<std::uint8_t>(bytes);
    case ScalarType::kInt16:
      return loadLittleEndian<std::int16_t>(bytes);
    case ScalarType::kUint16:
      return loadLittleEndian<std::uint16_t>(bytes);
    case ScalarType::kInt32:
      return loadLittleEndian<std::int32_t>(bytes);
    case ScalarType::kUint32:
      return loadLittleEndian<std::uint32_t>(bytes);
    case ScalarType::kFloat32:
      return loadLittleEndian<float>(bytes);
    case ScalarType::kFloat64:
      return loadLittleEndian<double>(bytes);
  }
  return 0.0;
}

struct Property {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // the value type (of the items, for a list)
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;  // lists only
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;

  [[nodiscard]] int find(std::string_view property) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == property && !properties[i].is_list) return int(i);
    return -1;
  }
};

class PlyParser {
 public:
  PlyParser(const fs::path& path, std::vector<std::uint8_t> bytes)
      : path_(path), bytes_(std::move(bytes)) {}

  TriangleMesh parse() {
    parseHeader();
    TriangleMesh mesh;
    std::optional<std::uint64_t> vertex_count;
    for (const Element& element : elements_) {
      if (element.name == "vertex") {
        readVertices(element, mesh);
        vertex_count = element.count;
      } else if (element.name == "face") {
        readFaces(element, mesh);
      } else {
        skipElement(element);
      }
    }
    const std::uint64_t num_vertices = vertex_count.value_or(0);
    for (const auto& triangle : mesh.triangles)
      for (const std::uint32_t v : triangle)
        if (v >= num_vertices)
          fail("face vertex index " + std::to_string(v) + " out of range (" +
               std::to_string(num_vertices) + " vertices)");
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError("PLY file '" + path_.string() + "': " + what);
  }

  std::string_view nextHeaderLine() {
    const auto* begin = reinterpret_cast<const char*>(bytes_.data());
    const std::string_view rest(begin + cursor_, bytes_.size() - cursor_);
    const std::size_t end = rest.find('\n');
    if (end == std::string_view::npos) fail("header has no end_header line");
    cursor_ += end + 1;
    std::string_view line = rest.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }

  static std::vector<std::string> words(std::string_view line) {
    std::istringstream stream{std::string(line)};
    std::vector<std::string> out;
    for (std::string word; stream >> word;) out.push_back(word);
    return out;
  }

  ScalarType scalarType(const std::string& name) const {
    const auto type = parseScalarType(name);
    if (!type) fail("unknown property type '" + name + "'");
    return *type;
  }

  void parseHeader() {
    const std::string_view magic(reinterpret_cast<const char*>(bytes_.data()),
                                 std::min<std::size_t>(bytes_.size(), 4));
    if (magic != "ply\n" && magic != "ply\r") fail("not a PLY file (does not start with 'ply')");
    if (nextHeaderLine() != "ply") fail("not a PLY file (does not start with 'ply')");
    bool have_format = false;
    for (;;) {
      const std::string_view line = nextHeaderLine();
      const std::vector<std::string> w = words(line);
      if (w.empty()) continue;
      if (w[0] == "end_header") break;
      if (w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "format") {
        if (w.size() != 3) fail("malformed format line '" + std::string(line) + "'");
        if (w[1] != "binary_little_endian")
          fail("format '" + w[1] + "' is not supported (only binary_little_endian)");
        if (w[2] != "1.0") fail("format version '" + w[2] + "' is not supported");
        have_format = true;
      } else if (w[0] == "element") {
        if (w.size() != 3) fail("malformed element line '" + std::string(line) + "'");
        Element element;
        element.name = w[1];
        try {
          std::size_t used = 0;
          element.count = std::stoull(w[2], &used);
          if (used != w[2].size() || w[2][0] == '-') throw std::invalid_argument(w[2]);
        } catch (const std::exception&) {
          fail("bad count in element line '" + std::string(line) + "'");
        }
        elements_.push_back(std::move(element));
      } else if (w[0] == "property") {
        if (elements_.empty()) fail("property before any element");
        Property property;
        if (w.size() == 5 && w[1] == "list") {
          property.is_list = true;
          property.count_type = scalarType(w[2]);
          property.type = scalarType(w[3]);
          property.name = w[4];
          if (!isInteger(property.count_type)) fail("list count type must be an integer");
        } else if (w.size() == 3) {
          property.type = scalarType(w[1]);
          property.name = w[2];
        } else {
          fail("malformed property line '" + std::string(line) + "'");
        }
        elements_.back().properties.push_back(std::move(property));
      } else {
        fail("unknown header line '" + std::string(line) + "'");
      }
    }
    if (!have_format) fail("header has no format line");
  }

  // Smallest number of bytes a row of the element can take; used to reject counts that the
  // file cannot hold before allocating for them.
  static std::size_t minRowBytes(const Element& element) {
    std::size_t bytes = 0;
    for (const Property& p : element.properties)
      bytes += p.is_list ? scalarSize(p.count_type) : scalarSize(p.type);
    return bytes;
  }

  void checkCount(const Element& element) const {
    const std::size_t row = minRowBytes(element);
    const std::size_t remaining = bytes_.size() - cursor_;
    if (row > 0 && element.count > remaining / row)
      fail("truncated: element '" + element.name + "' declares " + std::to_string(element.count) +
           " rows but only " + std::to_string(remaining) + " bytes remain");
    if (row == 0 && element.count > 0) fail("element '" + element.name + "' has no properties");
  }

  const std::uint8_t* take(std::size_t size, const Element& element, std::uint64_t row) {
    if (size > bytes_.size() - cursor_)
      fail("truncated in element '" + element.name + "' at row " + std::to_string(row) + " of " +
           std::to_string(element.count));
    const std::uint8_t* at = bytes_.data() + cursor_;
    cursor_ += size;
    return at;
  }

  // Reads the count of a list property, checked to be a sane non-negative value.
  std::uint64_t listCount(const Property& p, const Element& element, std::uint64_t row) {
    const double count = loadScalar(p.count_type, take(scalarSize(p.count_type), element, row));
    if (count < 0) fail("negative list count in element '" + element.name + "'");
    return static_cast<std::uint64_t>(count);
  }

  void skipProperty(const Property& p, const Element& element, std::uint64_t row) {
    if (!p.is_list) {
      take(scalarSize(p.type), element, row);
      return;
    }
    const std::uint64_t count = listCount(p, element, row);
    if (count > (bytes_.size() - cursor_) / scalarSize(p.type))
      fail("truncated in element '" + element.name + "' at row " + std::to_string(row));
    take(count * scalarSize(p.type), element, row);
  }

  void skipElement(const Element& element) {
    checkCount(element);
    for (std::uint64_t row = 0; row < element.count; ++row)
      for (const Property& p : element.properties) skipProperty(p, element, row);
  }

  void readVertices(const Element& element, TriangleMesh& mesh) {
    checkCount(element);
    if (element.count > std::numeric_limits<std::uint32_t>::max())
      fail("too many vertices (" + std::to_string(element.count) + ")");
    const int x = element.find("x"), y = element.find("y"), z = element.find("z");
    if (x < 0 || y < 0 || z < 0) fail("vertex element lacks x, y or z");
    const int nx = element.find("nx"), ny = element.find("ny"), nz = element.find("nz");
    const bool has_normals = nx >= 0 && ny >= 0 && nz >= 0;
    const int r = element.find("red"), g = element.find("green"), b = element.find("blue");
    const bool has_colors = r >= 0 && g >= 0 && b >= 0 &&
                            element.properties[r].type == ScalarType::kUint8 &&
                            element.properties[g].type == ScalarType::kUint8 &&
                            element.properties[b].type == ScalarType::kUint8;

    mesh.vertices.resize(element.count);
    if (has_normals) mesh.normals.resize(element.count);
    if (has_colors) mesh.colors.resize(element.count);
    std::vector<double> values(element.properties.size(), 0.0);
    for (std::uint64_t row = 0; row < element.count; ++row) {
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const Property& p = element.properties[i];
        if (p.is_list) {
          skipProperty(p, element, row);
        } else {
          values[i] = loadScalar(p.type, take(scalarSize(p.type), element, row));
        }
      }
      mesh.vertices[row] = Vec3f(float(values[x]), float(values[y]), float(values[z]));
      if (has_normals)
        mesh.normals[row] = Vec3f(float(values[nx]), float(values[ny]), float(values[nz]));
      if (has_colors)
        mesh.colors[row] =
            Rgb8{static_cast<std::uint8_t>(values[r]), static_cast<std::uint8_t>(values[g]),
                 static_cast<std::uint8_t>(values[b])};
    }
  }

  void readFaces(const Element& element, TriangleMesh& mesh) {
    checkCount(element);
    int indices = -1;
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      const Property& p = element.properties[i];
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = int(i);
    }
    if (indices < 0) fail("face element lacks a vertex_indices list");
    const Property& index_property = element.properties[indices];
    if (!isInteger(index_property.type)) fail("vertex_indices must be integers");
    const std::size_t index_size = scalarSize(index_property.type);

    mesh.triangles.reserve(mesh.triangles.size() + element.count);
    std::vector<std::uint32_t> polygon;
    for (std::uint64_t row = 0; row < element.count; ++row) {
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const Property& p = element.properties[i];
        if (int(i) != indices) {
          skipProperty(p, element, row);
          continue;
        }
        const std::uint64_t count = listCount(p, element, row);
        if (count < 3) fail("face " + std::to_string(row) + " has fewer than 3 vertices");
        if (count > (bytes_.size() - cursor_) / index_size)
          fail("truncated in element 'face' at row " + std::to_string(row) + " of " +
               std::to_string(element.count));
        polygon.clear();
        for (std::uint64_t k = 0; k < count; ++k) {
          const double v = loadScalar(p.type, take(index_size, element, row));
          if (v < 0 || v > double(std::numeric_limits<std::uint32_t>::max()))
            fail("face " + std::to_string(row) + " has vertex index " + std::to_string(v));
          polygon.push_back(static_cast<std::uint32_t>(v));
        }
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
          mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
      }
    }
  }

  const fs::path& path_;
  std::vector<std::uint8_t> bytes_;
  std::size_t cursor_ = 0;
  std::vector<Element> elements_;
};

}  // namespace

void writePly(const fs::path& path, const TriangleMesh& mesh) {
  checkMesh(mesh);
  writeFileAtomically(path, [&mesh](std::ostream& out) {
    const std::string header = plyHeader(mesh);
    out.write(header.data(), std::streamsize(header.size()));

    // Rows are staged in a bounded buffer, so large meshes are not copied whole.
    constexpr std::size_t kFlushBytes = 1 << 20;
    std::vector<char> buffer;
    buffer.reserve(kFlushBytes + 64);
    auto flushIfFull = [&](bool force) {
      if (buffer.size() >= kFlushBytes || (force && !buffer.empty())) {
        out.write(buffer.data(), std::streamsize(buffer.size()));
        buffer.clear();
      }
    };
    const bool has_normals = !mesh.normals.empty();
    const bool has_colors = !mesh.colors.empty();
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      for (int k = 0; k < 3; ++k) appendLittleEndian(buffer, mesh.vertices[v][k]);
      if (has_normals)
        for (int k = 0; k < 3; ++k) appendLittleEndian(buffer, mesh.normals[v][k]);
      if (has_colors) {
        buffer.push_back(static_cast<char>(mesh.colors[v].r));
        buffer.push_back(static_cast<char>(mesh.colors[v].g));
        buffer.push_back(static_cast<char>(mesh.colors[v].b));
      }
      flushIfFull(false);
    }
    for (const auto& triangle : mesh.triangles) {
      buffer.push_back(3);
      for (const std::uint32_t v : triangle)
        appendLittleEndian(buffer, static_cast<std::int32_t>(v));
      flushIfFull(false);
    }
    flushIfFull(true);
  });
}

TriangleMesh readPly(const fs::path& path) { return PlyParser(path, readFileBytes(path)).parse(); }

}  // namespace hobos::io
