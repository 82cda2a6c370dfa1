#include "hobos/io/map_server_file.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <sstream>
#include <string>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"

namespace hobos::io {

namespace {

constexpr std::uint8_t kPixelOccupied = 0, kPixelFree = 254, kPixelUnknown = 205;

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& what) {
  throw InputError(file.string() + ":" + std::to_string(line) + ": " + what);
}

// A P5 header reader that counts lines and skips comments.
class PgmHeader {
 public:
  PgmHeader(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes)
      : file_(file), bytes_(bytes) {}

  void skipSpaceAndComments() {
    while (pos_ < bytes_.size()) {
      const char c = char(bytes_[pos_]);
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
        ++pos_;
      } else {
        return;
      }
    }
  }
  std::string token() {
    skipSpaceAndComments();
    std::string out;
    while (pos_ < bytes_.size() && !std::isspace(bytes_[pos_]) && bytes_[pos_] != '#')
      out.push_back(char(bytes_[pos_++]));
    if (out.empty()) fail(file_, line_, "unexpected end of the PGM header");
    return out;
  }
  int number(const char* what, int min, int max) {
    const std::string t = token();
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || value < min || value > max)
      fail(file_, line_, std::string("bad PGM ") + what + " '" + t + "'");
    return int(value);
  }
  // The single whitespace after maxval.
  std::size_t dataStart() {
    if (pos_ >= bytes_.size() || !std::isspace(bytes_[pos_]))
      fail(file_, line_, "expected whitespace before the PGM pixels");
    return pos_ + 1;
  }
  [[nodiscard]] int line() const { return line_; }

 private:
  const std::filesystem::path& file_;
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

std::string formatDouble(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

template <typename T>
T scalar(const std::filesystem::path& file, const YAML::Node& root, const char* key) {
  const YAML::Node node = root[key];
  if (!node) fail(file, root.Mark().line + 1, std::string("missing key '") + key + "'");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(file, node.Mark().line + 1, std::string("bad value of '") + key + "'");
  }
}

}  // namespace

void writeMapServer(const std::filesystem::path& yaml_path, const MapServerMap& map) {
  if (map.width <= 0 || map.height <= 0 ||
      map.cells.size() != std::size_t(map.width) * std::size_t(map.height))
    throw InputError(yaml_path.string() + ": map cells do not match its size");
  if (!(std::isfinite(map.resolution_m) && map.resolution_m > 0.0) ||
      !std::isfinite(map.origin_x_m) || !std::isfinite(map.origin_y_m) ||
      !std::isfinite(map.origin_yaw_rad))
    throw InputError(yaml_path.string() + ": map resolution or origin is not valid");
  std::vector<std::uint8_t> pixels(map.cells.size());
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const std::int8_t v = map.cells[std::size_t(y) * map.width + x];
      std::uint8_t p = kPixelUnknown;
      if (v == kMapFree)
        p = kPixelFree;
      else if (v == kMapOccupied)
        p = kPixelOccupied;
      else if (v != kMapUnknown)
        throw InputError(yaml_path.string() + ": map cell value " + std::to_string(int(v)) +
                         " is not 0, 100 or -1");
      pixels[std::size_t(map.height - 1 - y) * map.width + x] = p;
    }
  std::filesystem::path pgm_path = yaml_path;
  pgm_path.replace_extension(".pgm");
  writeFileAtomically(pgm_path, [&](std::ostream& out) {
    out << "P5\n# HOBOS occupancy map\n" << map.width << ' ' << map.height << "\n255\n";
    out.write(reinterpret_cast<const char*>(pixels.data()), std::streamsize(pixels.size()));
  });
  writeFileAtomically(yaml_path, [&](std::ostream& out) {
    out << "image: " << pgm_path.filename().string() << '\n'
        << "mode: trinary\n"
        << "resolution: " << formatDouble(map.resolution_m) << '\n'
        << "origin: [" << formatDouble(map.origin_x_m) << ", " << formatDouble(map.origin_y_m)
        << ", " << formatDouble(map.origin_yaw_rad) << "]\n"
        << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  });
}

MapServerMap readMapServer(const std::filesystem::path& yaml_path) {
  const std::vector<std::uint8_t> yaml_bytes = readFileBytes(yaml_path);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_bytes.begin(), yaml_bytes.end()));
  } catch (const YAML::Exception& e) {
    fail(yaml_path, e.mark.line + 1, e.msg);
  }
  if (!root.IsMap()) fail(yaml_path, 1, "expected a map of keys");
  MapServerMap map;
  const auto image = scalar<std::string>(yaml_path, root, "image");
  map.resolution_m = scalar<double>(yaml_path, root, "resolution");
  if (!(std::isfinite(map.resolution_m) && map.resolution_m > 0.0))
    fail(yaml_path, root["resolution"].Mark().line + 1, "resolution must be positive");
  const YAML::Node origin = root["origin"];
  if (!origin) fail(yaml_path, root.Mark().line + 1, "missing key 'origin'");
  std::vector<double> o;
  try {
    o = origin.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    o.clear();
  }
  if (o.size() != 3 || !std::isfinite(o[0]) || !std::isfinite(o[1]) || !std::isfinite(o[2]))
    fail(yaml_path, origin.Mark().line + 1, "origin must be [x, y, yaw]");
  map.origin_x_m = o[0];
  map.origin_y_m = o[1];
  map.origin_yaw_rad = o[2];
  const int negate = scalar<int>(yaml_path, root, "negate");
  if (negate != 0 && negate != 1)
    fail(yaml_path, root["negate"].Mark().line + 1, "negate must be 0 or 1");
  const auto occupied_thresh = scalar<double>(yaml_path, root, "occupied_thresh");
  const auto free_thresh = scalar<double>(yaml_path, root, "free_thresh");
  if (!(free_thresh >= 0.0 && free_thresh <= occupied_thresh && occupied_thresh <= 1.0))
    fail(yaml_path, root["free_thresh"].Mark().line + 1, "thresholds must be 0<=free<=occ<=1");
  if (const YAML::Node mode = root["mode"]; mode) {
    const auto m = scalar<std::string>(yaml_path, root, "mode");
    if (m != "trinary") fail(yaml_path, mode.Mark().line + 1, "only mode 'trinary' is read");
  }

  std::filesystem::path pgm_path = std::filesystem::path(image);
  if (pgm_path.is_relative()) pgm_path = yaml_path.parent_path() / pgm_path;
  const std::vector<std::uint8_t> bytes = readFileBytes(pgm_path);
  PgmHeader header(pgm_path, bytes);
  if (header.token() != "P5") fail(pgm_path, header.line(), "not a binary PGM (P5)");
  map.width = header.number("width", 1, 1 << 16);
  map.height = header.number("height", 1, 1 << 16);
  const int maxval = header.number("maxval", 1, 255);
  const std::size_t start = header.dataStart();
  const std::size_t count = std::size_t(map.width) * std::size_t(map.height);
  if (bytes.size() - start != count)
    fail(pgm_path, header.line(),
         "expected " + std::to_string(count) + " pixel bytes, found " +
             std::to_string(bytes.size() - start));
  map.cells.resize(count);
  for (int row = 0; row < map.height; ++row)
    for (int x = 0; x < map.width; ++x) {
      const int v = bytes[start + std::size_t(row) * map.width + x];
      if (v > maxval) fail(pgm_path, header.line(), "pixel above maxval");
      const double value = double(v) / maxval;
      const double p = negate ? value : 1.0 - value;
      const std::int8_t cell = p > occupied_thresh ? kMapOccupied
                               : p < free_thresh   ? kMapFree
                                                   : kMapUnknown;
      map.cells[std::size_t(map.height - 1 - row) * map.width + x] = cell;
    }
  return map;
}

}  // namespace hobos::io
