#pragma once
// Readers of the files HOBOS exports, written for the tests from the formats' specifications and
// independent of HOBOS's own writers and readers: PLY (header, ASCII and binary bodies), GLB
// (binary glTF 2.0: container, JSON and accessors), map_server maps (YAML by yaml-cpp, as
// map_server reads it, and P5 PGM with map_server's pixel rule), TUM trajectories and RFC 4180
// CSV. Each throws std::runtime_error saying what breaks the format.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hobos::test {

inline std::vector<std::uint8_t> fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string fileText(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = fileBytes(path);
  return {bytes.begin(), bytes.end()};
}

// Little-endian scalars from raw bytes, whatever the machine.
template <typename T>
T littleEndian(const std::uint8_t* at) {
  std::array<std::uint8_t, sizeof(T)> b;
  std::memcpy(b.data(), at, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b.begin(), b.end());
  T value;
  std::memcpy(&value, b.data(), sizeof(T));
  return value;
}

// ---------------------------------------------------------------------------------------------
// PLY (Greg Turk's format, as MeshLab and CloudCompare read it).

struct PlyProperty {
  std::string name, type;       // type: of the value, or of a list's items
  std::string list_count_type;  // empty for a scalar property
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyFile {
  std::string format;  // ascii, binary_little_endian, binary_big_endian
  std::string version;
  std::vector<PlyElement> elements;
  std::size_t header_bytes = 0, body_bytes = 0;
  // Every element's rows: each property's values in order (a list as its count, then items).
  std::map<std::string, std::vector<std::vector<double>>> rows;
};

inline std::size_t plyTypeSize(const std::string& type) {
  static const std::map<std::string, std::size_t> sizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  if (it == sizes.end()) throw std::runtime_error("PLY: unknown type '" + type + "'");
  return it->second;
}

inline double plyBinaryValue(const std::string& type, const std::uint8_t* at) {
  if (type == "char" || type == "int8") return littleEndian<std::int8_t>(at);
  if (type == "uchar" || type == "uint8") return littleEndian<std::uint8_t>(at);
  if (type == "short" || type == "int16") return littleEndian<std::int16_t>(at);
  if (type == "ushort" || type == "uint16") return littleEndian<std::uint16_t>(at);
  if (type == "int" || type == "int32") return littleEndian<std::int32_t>(at);
  if (type == "uint" || type == "uint32") return littleEndian<std::uint32_t>(at);
  if (type == "float" || type == "float32") return littleEndian<float>(at);
  return littleEndian<double>(at);
}

inline PlyFile readPlyFile(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = fileBytes(path);
  PlyFile ply;
  std::size_t at = 0;
  auto line = [&]() {
    std::string text;
    while (at < bytes.size() && bytes[at] != '\n') text.push_back(char(bytes[at++]));
    if (at == bytes.size()) throw std::runtime_error("PLY: header without end_header");
    ++at;
    return text;
  };
  if (line() != "ply") throw std::runtime_error("PLY: first line is not 'ply'");
  for (;;) {
    std::istringstream words(line());
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      words >> ply.format >> ply.version;
    } else if (keyword == "element") {
      PlyElement element;
      words >> element.name >> element.count;
      ply.elements.push_back(element);
    } else if (keyword == "property") {
      if (ply.elements.empty()) throw std::runtime_error("PLY: property before an element");
      PlyProperty p;
      words >> p.type;
      if (p.type == "list") words >> p.list_count_type >> p.type;
      words >> p.name;
      if (!words) throw std::runtime_error("PLY: short property line");
      ply.elements.back().properties.push_back(p);
    } else {
      throw std::runtime_error("PLY: unknown header line '" + keyword + "'");
    }
  }
  ply.header_bytes = at;
  ply.body_bytes = bytes.size() - at;
  if (ply.format == "ascii") {
    std::istringstream body(std::string(bytes.begin() + long(at), bytes.end()));
    for (const PlyElement& e : ply.elements)
      for (std::size_t r = 0; r < e.count; ++r) {
        std::vector<double> row;
        for (const PlyProperty& p : e.properties) {
          double v = 0;
          if (!(body >> v)) throw std::runtime_error("PLY: ASCII body ends early");
          row.push_back(v);
          if (!p.list_count_type.empty())
            for (int k = 0; k < int(v); ++k) {
              double item = 0;
              if (!(body >> item)) throw std::runtime_error("PLY: ASCII list ends early");
              row.push_back(item);
            }
        }
        ply.rows[e.name].push_back(row);
      }
    return ply;
  }
  if (ply.format != "binary_little_endian") throw std::runtime_error("PLY: format " + ply.format);
  for (const PlyElement& e : ply.elements)
    for (std::size_t r = 0; r < e.count; ++r) {
      std::vector<double> row;
      auto take = [&](const std::string& type) {
        const std::size_t size = plyTypeSize(type);
        if (at + size > bytes.size()) throw std::runtime_error("PLY: binary body ends early");
        const double v = plyBinaryValue(type, bytes.data() + at);
        at += size;
        return v;
      };
      for (const PlyProperty& p : e.properties) {
        if (p.list_count_type.empty()) {
          row.push_back(take(p.type));
          continue;
        }
        const double count = take(p.list_count_type);
        row.push_back(count);
        for (int k = 0; k < int(count); ++k) row.push_back(take(p.type));
      }
      ply.rows[e.name].push_back(row);
    }
  if (at != bytes.size())
    throw std::runtime_error("PLY: " + std::to_string(bytes.size() - at) +
                             " bytes after the last element");
  return ply;
}

// ---------------------------------------------------------------------------------------------
// GLB (glTF 2.0 specification, section 4: the binary container).

struct GlbFile {
  std::uint32_t version = 0, length = 0;
  nlohmann::json json;
  std::vector<std::uint8_t> bin;  // empty when the file has no BIN chunk
};

inline GlbFile readGlbFile(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = fileBytes(path);
  if (bytes.size() < 20) throw std::runtime_error("GLB: shorter than its headers");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) throw std::runtime_error("GLB: magic is not glTF");
  GlbFile glb;
  glb.version = littleEndian<std::uint32_t>(bytes.data() + 4);
  glb.length = littleEndian<std::uint32_t>(bytes.data() + 8);
  if (glb.length != bytes.size())
    throw std::runtime_error("GLB: length " + std::to_string(glb.length) + " but the file has " +
                             std::to_string(bytes.size()) + " bytes");
  std::size_t at = 12;
  int chunk = 0;
  while (at < bytes.size()) {
    if (at % 4 != 0) throw std::runtime_error("GLB: chunk not 4-byte aligned");
    if (at + 8 > bytes.size()) throw std::runtime_error("GLB: truncated chunk header");
    const std::uint32_t size = littleEndian<std::uint32_t>(bytes.data() + at);
    const std::uint32_t type = littleEndian<std::uint32_t>(bytes.data() + at + 4);
    at += 8;
    if (size % 4 != 0) throw std::runtime_error("GLB: chunk length not a multiple of 4");
    if (at + size > bytes.size()) throw std::runtime_error("GLB: chunk runs past the file");
    if (chunk == 0) {
      if (type != 0x4E4F534Au) throw std::runtime_error("GLB: first chunk is not JSON");
      glb.json = nlohmann::json::parse(bytes.begin() + long(at), bytes.begin() + long(at + size));
    } else if (chunk == 1 && type == 0x004E4942u) {
      glb.bin.assign(bytes.begin() + long(at), bytes.begin() + long(at + size));
    } else if (chunk == 1) {
      throw std::runtime_error("GLB: second chunk is not BIN");
    }
    at += size;
    ++chunk;
  }
  if (chunk == 0) throw std::runtime_error("GLB: no JSON chunk");
  return glb;
}

// An accessor's elements as doubles (normalized integers mapped to [0, 1]), each of its
// components, after checking that it lies within its buffer view and the BIN chunk.
inline std::vector<std::vector<double>> glbAccessor(const GlbFile& glb, std::size_t index) {
  const nlohmann::json& a = glb.json.at("accessors").at(index);
  const nlohmann::json& view = glb.json.at("bufferViews").at(a.at("bufferView").get<std::size_t>());
  if (view.at("buffer").get<int>() != 0) throw std::runtime_error("glTF: not buffer 0");
  static const std::map<std::string, int> kComponents = {
      {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
  static const std::map<int, std::size_t> kSizes = {{5120, 1}, {5121, 1}, {5122, 2},
                                                    {5123, 2}, {5125, 4}, {5126, 4}};
  const int components = kComponents.at(a.at("type").get<std::string>());
  const int type = a.at("componentType").get<int>();
  const std::size_t size = kSizes.at(type);
  const std::size_t element = size * std::size_t(components);
  const std::size_t stride = view.value("byteStride", element);
  const std::size_t count = a.at("count").get<std::size_t>();
  const std::size_t view_offset = view.value("byteOffset", std::size_t(0));
  const std::size_t view_length = view.at("byteLength").get<std::size_t>();
  const std::size_t offset = a.value("byteOffset", std::size_t(0));
  if (count == 0) throw std::runtime_error("glTF: accessor count 0");
  if (view_offset + view_length > glb.bin.size())
    throw std::runtime_error("glTF: buffer view runs past the BIN chunk");
  if (offset + stride * (count - 1) + element > view_length)
    throw std::runtime_error("glTF: accessor runs past its buffer view");
  if ((view_offset + offset) % size != 0) throw std::runtime_error("glTF: accessor misaligned");
  const bool normalized = a.value("normalized", false);
  std::vector<std::vector<double>> out(count, std::vector<double>(std::size_t(components)));
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < components; ++c) {
      const std::uint8_t* at = glb.bin.data() + view_offset + offset + i * stride + c * size;
      double v = 0.0;
      switch (type) {
        case 5121:
          v = at[0];
          if (normalized) v /= 255.0;
          break;
        case 5123:
          v = littleEndian<std::uint16_t>(at);
          if (normalized) v /= 65535.0;
          break;
        case 5125:
          v = littleEndian<std::uint32_t>(at);
          break;
        case 5126:
          v = littleEndian<float>(at);
          break;
        default:
          throw std::runtime_error("glTF: component type " + std::to_string(type));
      }
      out[i][std::size_t(c)] = v;
    }
  return out;
}

// ---------------------------------------------------------------------------------------------
// map_server maps: the YAML as map_server reads it (yaml-cpp) and the P5 image with its rule:
// p = (255 - value) / 255 (negate 0) or value / 255 (negate 1); occupied if p > occupied_thresh,
// free if p < free_thresh, unknown otherwise (trinary mode).

struct MapServerRead {
  std::string image;
  double resolution = 0.0;
  std::vector<double> origin;
  int negate = -1;
  double occupied_thresh = -1.0, free_thresh = -1.0;
  std::optional<std::string> mode;
  int width = 0, height = 0, maxval = 0;
  std::vector<std::int8_t> cells;  // 100, 0, -1; row 0 at the lowest y (bottom image row)
};

inline MapServerRead readMapServerFiles(const std::filesystem::path& yaml_path) {
  MapServerRead map;
  const YAML::Node root = YAML::LoadFile(yaml_path.string());
  map.image = root["image"].as<std::string>();
  map.resolution = root["resolution"].as<double>();
  map.origin = root["origin"].as<std::vector<double>>();
  map.negate = root["negate"].as<int>();
  map.occupied_thresh = root["occupied_thresh"].as<double>();
  map.free_thresh = root["free_thresh"].as<double>();
  if (root["mode"]) map.mode = root["mode"].as<std::string>();
  const std::filesystem::path image = std::filesystem::path(map.image).is_absolute()
                                          ? std::filesystem::path(map.image)
                                          : yaml_path.parent_path() / map.image;
  const std::vector<std::uint8_t> bytes = fileBytes(image);
  std::size_t at = 0;
  auto token = [&]() {
    for (;;) {  // whitespace and comments
      while (at < bytes.size() && std::isspace(bytes[at])) ++at;
      if (at < bytes.size() && bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n') ++at;
        continue;
      }
      break;
    }
    std::string t;
    while (at < bytes.size() && !std::isspace(bytes[at])) t.push_back(char(bytes[at++]));
    return t;
  };
  if (token() != "P5") throw std::runtime_error("PGM: not P5");
  map.width = std::stoi(token());
  map.height = std::stoi(token());
  map.maxval = std::stoi(token());
  if (map.maxval <= 0 || map.maxval > 255) throw std::runtime_error("PGM: maxval not 1..255");
  ++at;  // the single whitespace after maxval
  const std::size_t n = std::size_t(map.width) * std::size_t(map.height);
  if (bytes.size() - at != n)
    throw std::runtime_error("PGM: " + std::to_string(bytes.size() - at) + " pixel bytes for " +
                             std::to_string(n) + " pixels");
  map.cells.resize(n);
  for (int row = 0; row < map.height; ++row)
    for (int x = 0; x < map.width; ++x) {
      const double value = bytes[at + std::size_t(row) * map.width + x];
      const double p = map.negate ? value / 255.0 : (255.0 - value) / 255.0;
      const std::int8_t cell = p > map.occupied_thresh ? 100 : p < map.free_thresh ? 0 : -1;
      map.cells[std::size_t(map.height - 1 - row) * map.width + x] = cell;
    }
  return map;
}

// ---------------------------------------------------------------------------------------------
// TUM trajectories (the TUM RGB-D benchmark's format, as evo reads it).

struct TumPose {
  double t = 0, tx = 0, ty = 0, tz = 0, qx = 0, qy = 0, qz = 0, qw = 1;
};

inline std::vector<TumPose> readTumFile(const std::filesystem::path& path) {
  std::istringstream lines(fileText(path));
  std::vector<TumPose> poses;
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> v;
    for (std::string word; fields >> word;) v.push_back(std::stod(word));
    if (v.size() != 8)
      throw std::runtime_error("TUM line " + std::to_string(number) + ": " +
                               std::to_string(v.size()) + " fields, not 8");
    poses.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  }
  return poses;
}

// ---------------------------------------------------------------------------------------------
// CSV as RFC 4180 defines it: fields in double quotes may hold commas, line breaks and doubled
// quotes; lines end in CRLF (or LF alone).

inline std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, was_quoted = false;
  std::size_t i = 0;
  auto endField = [&]() {
    row.push_back(field);
    field.clear();
    was_quoted = false;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        i += 2;
      } else if (c == '"') {
        quoted = false;
        ++i;
      } else {
        field += c;
        ++i;
      }
      continue;
    }
    if (c == '"') {
      if (!field.empty() || was_quoted) throw std::runtime_error("CSV: quote inside a field");
      quoted = was_quoted = true;
      ++i;
    } else if (c == ',') {
      endField();
      ++i;
    } else if (c == '\r' || c == '\n') {
      endField();
      rows.push_back(row);
      row.clear();
      i += (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ? 2 : 1;
    } else {
      if (was_quoted) throw std::runtime_error("CSV: text after a closing quote");
      field += c;
      ++i;
    }
  }
  if (quoted) throw std::runtime_error("CSV: unclosed quote");
  if (!field.empty() || !row.empty()) {
    endField();
    rows.push_back(row);
  }
  return rows;
}

}  // namespace hobos::test
