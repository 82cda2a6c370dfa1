#pragma once
// 2-D occupancy maps in the ROS map_server format: a binary PGM (P5) image and a YAML file
// (image, resolution, origin [x, y, yaw], negate, occupied_thresh, free_thresh) that
// map_server, nav2_map_server and other standard tools read.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace hobos::io {

// Cell values of nav_msgs/OccupancyGrid.
inline constexpr std::int8_t kMapFree = 0;
inline constexpr std::int8_t kMapOccupied = 100;
inline constexpr std::int8_t kMapUnknown = -1;

struct MapServerMap {
  int width = 0, height = 0;  // cells along x and y
  double resolution_m = 0.2;
  double origin_x_m = 0.0, origin_y_m = 0.0, origin_yaw_rad = 0.0;  // of cell (0, 0)
  std::vector<std::int8_t> cells;  // row-major, row 0 at the lowest y (map convention)

  friend bool operator==(const MapServerMap&, const MapServerMap&) = default;
};

// Writes `<stem>.pgm` (occupied 0, free 254, unknown 205; top image row = highest y) and
// `yaml_path` naming it, each written atomically. Throws InputError naming the file on
// failure, or for a map whose cells do not match its size or hold other values.
void writeMapServer(const std::filesystem::path& yaml_path, const MapServerMap& map);

// Reads the YAML and the image it names (relative to the YAML's folder) and thresholds
// the pixels as map_server's trinary mode does. Throws InputError naming the file and line
// for malformed input.
[[nodiscard]] MapServerMap readMapServer(const std::filesystem::path& yaml_path);

}  // namespace hobos::io
