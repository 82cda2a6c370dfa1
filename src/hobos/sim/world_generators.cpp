#include "hobos/sim/world_generators.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "hobos/core/error.h"
#include "hobos/sim/counter_rng.h"
#include "hobos/sim/mesh_shapes.h"

namespace hobos::sim {
namespace {

using Vec2d = Eigen::Vector2d;

// Boxes reaching below this height (and above the floor) block a ground robot.
constexpr double kFootprintTop_m = 1.2;
// The least distance between two generated robot starts, and from an object to a start.
constexpr double kStartSpacing_m = 1.5;
constexpr double kObjectClearance_m = 0.3;

struct Rect {
  Vec2d min, max;
};

double distanceToRect(const Vec2d& p, const Rect& rect) {
  const Vec2d outside = (rect.min - p).cwiseMax(p - rect.max).cwiseMax(Vec2d::Zero());
  return outside.norm();
}

std::string numbered(const std::string& prefix, int a, int b = -1) {
  char buffer[64];
  if (b < 0)
    std::snprintf(buffer, sizeof(buffer), "%s%02d", prefix.c_str(), a);
  else
    std::snprintf(buffer, sizeof(buffer), "%s%02d_%02d", prefix.c_str(), a, b);
  return buffer;
}

// Random numbers for one generator: each part of a world draws from its own stream, so that
// adding draws to one part does not move the others.
class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t part) : rng_(streamKey(seed, part)) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * rng_.uniform(); }
  bool chance(double p) { return rng_.uniform() < p; }
  int integer(int lo, int hi_inclusive) {  // uniform in [lo, hi]
    const auto span = std::uint64_t(hi_inclusive - lo + 1);
    return lo + int(rng_.bits() % span);
  }

 private:
  CounterRng rng_;
};

// Collects boxes into one mesh (a surface per distinct name) and their floor footprints,
// and places robot starts and objects in the free space between them.
class WorldBuilder {
 public:
  explicit WorldBuilder(std::string name) { world_.name = std::move(name); }

  void addBox(const Vec3d& min, const Vec3d& max, const std::string& surface) {
    const WorldMesh part = boxMesh(min, max, surface);
    const std::uint32_t id = surfaceId(surface);
    const auto offset = std::uint32_t(world_.mesh.vertices.size());
    world_.mesh.vertices.insert(world_.mesh.vertices.end(), part.vertices.begin(),
                                part.vertices.end());
    for (const auto& t : part.triangles) {
      world_.mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      world_.mesh.surface_ids.push_back(id);
    }
    if (min.z() < kFootprintTop_m && max.z() > 0.0)
      footprints_.push_back({min.head<2>(), max.head<2>()});
  }
  // A floor slab under [min, max] (its top at z = 0) and, if ceiling_m > 0, a ceiling slab.
  void addFloorAndCeiling(const Vec2d& min, const Vec2d& max, double ceiling_m) {
    addBox(Vec3d(min.x(), min.y(), -0.2), Vec3d(max.x(), max.y(), 0.0), "floor");
    if (ceiling_m > 0.0)
      addBox(Vec3d(min.x(), min.y(), ceiling_m), Vec3d(max.x(), max.y(), ceiling_m + 0.2),
             "ceiling");
  }
  // Four walls of the given thickness inside the rectangle [min, max], from the floor up.
  void addOuterWalls(const Vec2d& min, const Vec2d& max, double thickness_m, double height_m) {
    const double t = thickness_m, h = height_m;
    addBox(Vec3d(min.x(), min.y(), 0), Vec3d(max.x(), min.y() + t, h), "wall_south");
    addBox(Vec3d(min.x(), max.y() - t, 0), Vec3d(max.x(), max.y(), h), "wall_north");
    addBox(Vec3d(min.x(), min.y() + t, 0), Vec3d(min.x() + t, max.y() - t, h), "wall_west");
    addBox(Vec3d(max.x() - t, min.y() + t, 0), Vec3d(max.x(), max.y() - t, h), "wall_east");
  }

  [[nodiscard]] double clearance(const Vec2d& p) const {
    double nearest = 1e30;
    for (const Rect& r : footprints_) nearest = std::min(nearest, distanceToRect(p, r));
    return nearest;
  }
  // Whether p lies in `region` and at least margin_m from its edges and from all geometry.
  [[nodiscard]] bool fits(const Vec2d& p, const Rect& region, double margin_m) const {
    return (p.array() >= region.min.array() + margin_m).all() &&
           (p.array() <= region.max.array() - margin_m).all() && clearance(p) >= margin_m;
  }

  // Adds the candidates that are free (and far enough from the starts so far), in order,
  // until `wanted` starts exist.
  void addStarts(const std::vector<Vec2d>& candidates, double yaw_rad, std::size_t wanted) {
    for (const Vec2d& p : candidates) {
      if (world_.robot_starts.size() >= wanted) break;
      if (clearance(p) < kStartClearance_m || !farFromStarts(p, kStartSpacing_m)) continue;
      addStart(p, yaw_rad);
    }
  }
  // Draws starts uniformly in `region` (free and spread out), with random headings.
  void sampleStarts(Random& random, const Rect& region, std::size_t wanted) {
    for (int attempt = 0; attempt < 20000 && world_.robot_starts.size() < wanted; ++attempt) {
      const Vec2d p(random.uniform(region.min.x(), region.max.x()),
                    random.uniform(region.min.y(), region.max.y()));
      const double yaw = random.uniform(-M_PI, M_PI);
      if (!fits(p, region, kStartClearance_m) || !farFromStarts(p, kStartSpacing_m)) continue;
      addStart(p, yaw);
    }
    assert(world_.robot_starts.size() == wanted);
  }
  // Draws `count` 0.3 m boxes standing on the floor in free space, away from the starts.
  void sampleObjects(Random& random, const Rect& region, int count) {
    static const std::array<const char*, 8> kNames = {"red_box",    "green_box",  "blue_box",
                                                      "yellow_box", "orange_box", "purple_box",
                                                      "white_box",  "black_box"};
    const double half = 0.15;
    for (int attempt = 0; attempt < 20000 && int(world_.objects.size()) < count; ++attempt) {
      const Vec2d p(random.uniform(region.min.x(), region.max.x()),
                    random.uniform(region.min.y(), region.max.y()));
      if (!fits(p, region, half * std::sqrt(2.0) + kObjectClearance_m)) continue;
      if (!farFromStarts(p, kStartSpacing_m)) continue;
      bool far = true;
      for (const ObjectToFind& o : world_.objects)
        far = far && (o.position_world.head<2>() - p).norm() >= kStartSpacing_m;
      if (!far) continue;
      ObjectToFind object;
      object.name = kNames[world_.objects.size() % kNames.size()];
      object.position_world = Vec3d(p.x(), p.y(), half);
      object.size_m = Vec3d::Constant(2.0 * half);
      object.yaw_rad = random.uniform(-M_PI, M_PI);
      world_.objects.push_back(object);
    }
    assert(int(world_.objects.size()) == count);
  }

  void setExploreBox(const Vec3d& min, const Vec3d& max) {
    world_.explore_box.min = min;
    world_.explore_box.max = max;
  }
  [[nodiscard]] World take() { return std::move(world_); }

 private:
  std::uint32_t surfaceId(const std::string& name) {
    const auto [it, added] = surface_ids_.emplace(name, world_.mesh.surface_names.size());
    if (added) world_.mesh.surface_names.push_back(name);
    return it->second;
  }
  [[nodiscard]] bool farFromStarts(const Vec2d& p, double spacing_m) const {
    for (const RobotStart& s : world_.robot_starts)
      if ((s.position_world.head<2>() - p).norm() < spacing_m) return false;
    return true;
  }
  void addStart(const Vec2d& p, double yaw_rad) {
    RobotStart start;
    start.name = "r";
    start.name += std::to_string(world_.robot_starts.size() + 1);
    start.position_world = Vec3d(p.x(), p.y(), 0.0);
    start.yaw_rad = yaw_rad;
    world_.robot_starts.push_back(start);
  }

  World world_;
  std::map<std::string, std::uint32_t> surface_ids_;
  std::vector<Rect> footprints_;
};

// A parked car as boxes: body on four wheels and a cabin, its length along y (bays are
// perpendicular to the aisle). `front_north` puts the bonnet (the longer free end) north.
void addCar(WorldBuilder& builder, Random& random, const Vec2d& center, bool front_north,
            const std::string& name) {
  const double length = random.uniform(3.9, 4.4), width = random.uniform(1.70, 1.85);
  const double body_top = random.uniform(0.95, 1.05), roof = random.uniform(1.40, 1.55);
  const double cabin_length = length * random.uniform(0.48, 0.58);
  const double x0 = center.x() - width / 2, x1 = center.x() + width / 2;
  const double y0 = center.y() - length / 2, y1 = center.y() + length / 2;
  builder.addBox(Vec3d(x0, y0, 0.30), Vec3d(x1, y1, body_top), name);
  // The cabin sits back from the bonnet.
  const double shift = (front_north ? -1.0 : 1.0) * 0.12 * length;
  const double cy = center.y() + shift;
  builder.addBox(Vec3d(x0 + 0.08, cy - cabin_length / 2, body_top),
                 Vec3d(x1 - 0.08, cy + cabin_length / 2, roof), name + "_cabin");
  const double axle = length / 2 - 0.75;
  for (const double sy : {-1.0, 1.0}) {
    for (const double sx : {-1.0, 1.0}) {
      const double wx = center.x() + sx * (width / 2 - 0.14);
      const double wy = center.y() + sy * axle;
      builder.addBox(Vec3d(wx - 0.11, wy - 0.31, 0.0), Vec3d(wx + 0.11, wy + 0.31, 0.62),
                     name + "_wheels");
    }
  }
}

}  // namespace

World generateCarpark(std::uint64_t seed) {
  // 22 m x 15 m (paper 000, Section V), walls inside that footprint. Bays 2.5 m x 5 m on
  // the south and north sides of a 4.4 m aisle along x; pillars on the aisle edges every
  // three bays, with ceiling beams across above them.
  constexpr double kLength = 22.0, kWidth = 15.0, kCeiling = 2.5, kWall = 0.3;
  constexpr double kBayWidth = 2.5, kBayDepth = 5.0, kFirstBay = 1.0;
  constexpr int kBays = 8;
  WorldBuilder builder("carpark");
  builder.addFloorAndCeiling(Vec2d(0, 0), Vec2d(kLength, kWidth), kCeiling);
  builder.addOuterWalls(Vec2d(0, 0), Vec2d(kLength, kWidth), kWall, kCeiling);

  const double south_front = kWall + kBayDepth;           // aisle edge of the south bays
  const double north_front = kWidth - kWall - kBayDepth;  // aisle edge of the north bays
  for (int k = 1; k < kBays; k += 3) {
    const double x = kFirstBay + k * kBayWidth;
    builder.addBox(Vec3d(x - 0.2, south_front - 0.4, 0), Vec3d(x + 0.2, south_front, kCeiling),
                   numbered("pillar_s", k));
    builder.addBox(Vec3d(x - 0.2, north_front, 0), Vec3d(x + 0.2, north_front + 0.4, kCeiling),
                   numbered("pillar_n", k));
    builder.addBox(Vec3d(x - 0.2, kWall, kCeiling - 0.3), Vec3d(x + 0.2, kWidth - kWall, kCeiling),
                   numbered("beam_", k));
  }

  Random random(seed, 1);
  for (int side = 0; side < 2; ++side) {
    for (int bay = 0; bay < kBays; ++bay) {
      if (!random.chance(0.7)) continue;  // an empty bay
      const double cx = kFirstBay + (bay + 0.5) * kBayWidth + random.uniform(-0.1, 0.1);
      // Parked against the back wall with a small gap.
      const double gap = random.uniform(0.15, 0.35);
      const bool nose_in = random.chance(0.5);
      Random car_random(seed, 100 + std::uint64_t(side * kBays + bay));
      const double length_hint = 4.4;  // the longest car; the car is centred in its space
      const double cy =
          side == 0 ? kWall + gap + length_hint / 2 : kWidth - kWall - gap - length_hint / 2;
      const bool front_north = (side == 0) == nose_in;
      addCar(builder, car_random, Vec2d(cx, cy), front_north,
             numbered(side == 0 ? "car_s" : "car_n", bay));
    }
  }

  // Starts along the middle of the aisle, facing along it.
  std::vector<Vec2d> candidates;
  for (double x = 2.0; x < kLength - 1.0; x += 3.5) candidates.emplace_back(x, kWidth / 2);
  builder.addStarts(candidates, 0.0, 6);
  Random object_random(seed, 2);
  builder.sampleObjects(object_random, {Vec2d(0, 0), Vec2d(kLength, kWidth)}, 4);
  builder.setExploreBox(Vec3d(0, 0, 0), Vec3d(kLength, kWidth, kCeiling));
  World world = builder.take();
  // The loop of the paper's car park runs: east along the south half of the aisle, back
  // west along its north half.
  world.routes.push_back(
      Route{"loop",
            {Vec2d(2.0, kWidth / 2 - 1.0), Vec2d(kLength - 2.0, kWidth / 2 - 1.0),
             Vec2d(kLength - 2.0, kWidth / 2 + 1.0), Vec2d(2.0, kWidth / 2 + 1.0)},
            true});
  return world;
}

World generateStorage(std::uint64_t seed) {
  // 50 m x 25 m hall (paper 000, Section V), 8 m high. West: four double pallet racks of
  // eight 2.7 m bays along x, 3 m aisles between them. East: a yard of 20 ft containers in
  // two columns, some stacked two high. A 5 m main aisle along y between the two parts.
  constexpr double kLength = 50.0, kWidth = 25.0, kCeiling = 8.0, kWall = 0.4;
  constexpr double kBay = 2.7, kRackDepth = 2.2, kRackStartX = 3.0;
  constexpr int kBays = 8, kRows = 4, kLevels = 4;
  constexpr double kLevelZ[kLevels] = {0.1, 1.55, 3.0, 4.45};
  constexpr double kRackTop = 6.0;
  WorldBuilder builder("storage");
  builder.addFloorAndCeiling(Vec2d(0, 0), Vec2d(kLength, kWidth), kCeiling);
  builder.addOuterWalls(Vec2d(0, 0), Vec2d(kLength, kWidth), kWall, kCeiling);
  for (double x = 5.0; x < kLength; x += 5.0)  // roof trusses
    builder.addBox(Vec3d(x - 0.15, kWall, kCeiling - 0.8),
                   Vec3d(x + 0.15, kWidth - kWall, kCeiling), numbered("truss_", int(x)));

  Random load_random(seed, 1);
  const double rack_end_x = kRackStartX + kBays * kBay;
  for (int row = 0; row < kRows; ++row) {
    const double y0 = 2.4 + row * 5.2, y1 = y0 + kRackDepth;
    const std::string rack = numbered("rack_", row);
    for (int i = 0; i <= kBays; ++i) {  // uprights: front, middle and back lines
      const double x = kRackStartX + i * kBay;
      for (const double y : {y0 + 0.05, 0.5 * (y0 + y1), y1 - 0.05})
        builder.addBox(Vec3d(x - 0.05, y - 0.05, 0), Vec3d(x + 0.05, y + 0.05, kRackTop), rack);
    }
    for (const double z : kLevelZ)  // shelf decks over the whole row
      builder.addBox(Vec3d(kRackStartX, y0, z), Vec3d(rack_end_x, y1, z + 0.1), rack + "_deck");
    // Pallet loads: two slots per bay, side and level.
    for (int bay = 0; bay < kBays; ++bay) {
      for (int side = 0; side < 2; ++side) {
        for (int level = 0; level < kLevels; ++level) {
          for (int slot = 0; slot < 2; ++slot) {
            if (!load_random.chance(0.55)) continue;
            const double sx = load_random.uniform(1.0, 1.2), sy = load_random.uniform(0.8, 1.0);
            const double sz = load_random.uniform(0.5, 1.2);
            const double cx = kRackStartX + bay * kBay + (slot + 0.5) * kBay / 2;
            const double cy = side == 0 ? y0 + 0.55 : y1 - 0.55;
            const double base = kLevelZ[level] + 0.1;
            builder.addBox(Vec3d(cx - sx / 2, cy - sy / 2, base),
                           Vec3d(cx + sx / 2, cy + sy / 2, base + sz),
                           rack + numbered("_load_", bay * 16 + side * 8 + level * 2 + slot));
          }
        }
      }
    }
  }

  Random container_random(seed, 2);
  constexpr double kContainerL = 6.06, kContainerW = 2.44, kContainerH = 2.59;
  const std::array<double, 2> columns_x = {31.0, 39.5};
  for (int column = 0; column < 2; ++column) {
    for (int row = 0; row < 6; ++row) {
      if (!container_random.chance(0.6)) continue;
      const double x0 = columns_x[column] + container_random.uniform(-0.3, 0.3);
      const double y0 = 1.5 + row * 3.6 + container_random.uniform(-0.2, 0.2);
      const std::string name = numbered("container_", column, row);
      builder.addBox(Vec3d(x0, y0, 0), Vec3d(x0 + kContainerL, y0 + kContainerW, kContainerH),
                     name);
      if (container_random.chance(0.35))
        builder.addBox(Vec3d(x0 + 0.05, y0, kContainerH),
                       Vec3d(x0 + kContainerL + 0.05, y0 + kContainerW, 2 * kContainerH),
                       name + "_top");
    }
  }

  std::vector<Vec2d> candidates;  // in the main aisle
  for (double y = 3.0; y < kWidth - 1.0; y += 4.0) candidates.emplace_back(27.5, y);
  builder.addStarts(candidates, M_PI / 2, 6);
  Random object_random(seed, 3);
  builder.sampleObjects(object_random, {Vec2d(0, 0), Vec2d(kLength, kWidth)}, 6);
  builder.setExploreBox(Vec3d(0, 0, 0), Vec3d(kLength, kWidth, kCeiling));
  World world = builder.take();
  // Around the second rack, along the aisles on both of its sides: 59 m a lap (the paper's
  // double loop in the hall, Section V-B, was 104 m).
  world.routes.push_back(Route{
      "loop", {Vec2d(26.0, 6.1), Vec2d(1.7, 6.1), Vec2d(1.7, 11.3), Vec2d(26.0, 11.3)}, true});
  // A co-localization marker at the far end of the loop's first aisle, at camera height
  // (the paper's AprilTag cube, seen around the middle of the robots' loops).
  Transform T_world_tag = Transform::Identity();
  T_world_tag.translation() = Vec3d(0.75, 6.1, 0.45);
  world.landmarks.push_back(Landmark{"tag_cube", T_world_tag});
  return world;
}

namespace {

// A straight wall along x over [x0, x1] x [y0, y1] with door gaps, each `door_width` wide and
// 2.1 m high under a lintel.
void addWallWithDoors(WorldBuilder& builder, double x0, double x1, double y0, double y1,
                      double height, std::vector<double> door_centers, double door_width,
                      const std::string& name) {
  std::sort(door_centers.begin(), door_centers.end());
  double from = x0;
  for (const double door : door_centers) {
    const double a = door - door_width / 2, b = door + door_width / 2;
    if (a > from) builder.addBox(Vec3d(from, y0, 0), Vec3d(a, y1, height), name);
    builder.addBox(Vec3d(a, y0, 2.1), Vec3d(b, y1, height), name + "_lintel");
    from = b;
  }
  if (x1 > from) builder.addBox(Vec3d(from, y0, 0), Vec3d(x1, y1, height), name);
}

// A desk: top and four legs, `width` along x and `depth` along y.
void addDesk(WorldBuilder& builder, const Vec2d& min, double width, double depth,
             const std::string& name) {
  builder.addBox(Vec3d(min.x(), min.y(), 0.72), Vec3d(min.x() + width, min.y() + depth, 0.76),
                 name);
  for (const double dx : {0.02, width - 0.07})
    for (const double dy : {0.02, depth - 0.07})
      builder.addBox(Vec3d(min.x() + dx, min.y() + dy, 0),
                     Vec3d(min.x() + dx + 0.05, min.y() + dy + 0.05, 0.72), name + "_legs");
}

}  // namespace

World generateOffice(std::uint64_t seed) {
  // 24 m x 16 m, 2.7 m high. A 2 m corridor along x (y in [7, 9]) and a 2 m cross corridor
  // along y (x in [11, 13]) split the floor into four blocks of rooms; each room has a door
  // onto the long corridor and some furniture.
  constexpr double kLength = 24.0, kWidth = 16.0, kCeiling = 2.7;
  constexpr double kOuterWall = 0.25, kInnerWall = 0.12, kDoor = 0.9;
  WorldBuilder builder("office");
  builder.addFloorAndCeiling(Vec2d(0, 0), Vec2d(kLength, kWidth), kCeiling);
  builder.addOuterWalls(Vec2d(0, 0), Vec2d(kLength, kWidth), kOuterWall, kCeiling);

  Random random(seed, 1);
  struct Block {
    double x0, x1, y0, y1;
    bool corridor_north;  // the long corridor is on the block's north side
  };
  const std::array<Block, 4> blocks = {{
      {kOuterWall, 11.0, kOuterWall, 7.0, true},
      {13.0, kLength - kOuterWall, kOuterWall, 7.0, true},
      {kOuterWall, 11.0, 9.0, kWidth - kOuterWall, false},
      {13.0, kLength - kOuterWall, 9.0, kWidth - kOuterWall, false},
  }};
  int room_index = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Block& block = blocks[b];
    // Walls facing the cross corridor (the block side nearer x = 12).
    if (block.x1 <= 11.0)
      builder.addBox(Vec3d(block.x1 - kInnerWall, block.y0, 0), Vec3d(block.x1, block.y1, kCeiling),
                     numbered("wall_block_", int(b)));
    else
      builder.addBox(Vec3d(block.x0, block.y0, 0), Vec3d(block.x0 + kInnerWall, block.y1, kCeiling),
                     numbered("wall_block_", int(b)));
    // Rooms: split the block along x into widths of 3 to 4.5 m.
    std::vector<double> splits = {block.x0};
    while (block.x1 - splits.back() > 7.0)
      splits.push_back(splits.back() + random.uniform(3.0, 4.5));
    splits.push_back(block.x1);
    const double wall_y0 = block.corridor_north ? block.y1 - kInnerWall : block.y0;
    const double wall_y1 = wall_y0 + kInnerWall;
    std::vector<double> doors;
    for (std::size_t r = 0; r + 1 < splits.size(); ++r, ++room_index) {
      const double rx0 = splits[r] + (r == 0 && block.x0 > 12.0 ? kInnerWall : 0.0);
      const double rx1 =
          splits[r + 1] - (r + 2 == splits.size() && block.x1 < 12.0 ? kInnerWall : 0.0);
      if (r > 0)  // partition to the previous room
        builder.addBox(Vec3d(splits[r] - kInnerWall / 2, block.y0, 0),
                       Vec3d(splits[r] + kInnerWall / 2, block.y1, kCeiling),
                       numbered("wall_room_", room_index));
      const double margin = kDoor / 2 + 0.3;
      const double door = random.uniform(rx0 + margin, rx1 - margin);
      doors.push_back(door);
      // Furniture away from the door: the room's half far from the corridor is free of it.
      const double inner_y0 = block.corridor_north ? block.y0 : wall_y1;
      const double inner_y1 = block.corridor_north ? wall_y0 : block.y1;
      const std::string room = numbered("room_", room_index);
      const double far_y = block.corridor_north ? inner_y0 + 0.3 : inner_y1 - 1.0;
      const int desks = rx1 - rx0 >= 3.6 && random.chance(0.5) ? 2 : 1;
      const double slot = (rx1 - rx0 - 0.4) / desks;
      for (int d = 0; d < desks; ++d) {
        const double width = random.uniform(1.2, std::min(1.6, slot - 0.2));
        const double x = rx0 + 0.2 + d * slot + random.uniform(0.0, slot - width);
        addDesk(builder, Vec2d(x, far_y), width, 0.7, room + numbered("_desk_", d));
      }
      if (random.chance(0.6)) {  // a cabinet against the side wall, mid-depth
        const double cy = 0.5 * (inner_y0 + inner_y1) - 0.5;
        const bool west = random.chance(0.5);
        const double cx = west ? rx0 + 0.1 : rx1 - 0.6;
        builder.addBox(Vec3d(cx, cy, 0), Vec3d(cx + 0.5, cy + 1.0, random.uniform(1.2, 1.9)),
                       room + "_cabinet");
      }
    }
    addWallWithDoors(builder, block.x0, block.x1, wall_y0, wall_y1, kCeiling, doors, kDoor,
                     numbered("wall_corridor_", int(b)));
  }

  std::vector<Vec2d> candidates = {{2.0, 8.0},  {5.5, 8.0},  {9.0, 8.0},  {15.0, 8.0},
                                   {18.5, 8.0}, {22.0, 8.0}, {12.0, 2.0}, {12.0, 14.0}};
  builder.addStarts(candidates, 0.0, 8);
  Random object_random(seed, 2);
  builder.sampleObjects(object_random, {Vec2d(0, 0), Vec2d(kLength, kWidth)}, 5);
  builder.setExploreBox(Vec3d(0, 0, 0), Vec3d(kLength, kWidth, kCeiling));
  return builder.take();
}

World generateConference(std::uint64_t seed) {
  // 14 m x 9 m, 2.7 m high: the HOBOS paper's scavenger hunt in a small conference space. A
  // hall (x < 9 m) with four tables and, through two 1.2 m doors, a poster room with three
  // poster boards; the seed moves the doors, the tables and the boards.
  constexpr double kLength = 14.0, kWidth = 9.0, kCeiling = 2.7;
  constexpr double kOuterWall = 0.2, kPartitionX = 9.0, kPartition = 0.12, kDoor = 1.2;
  WorldBuilder builder("conference");
  builder.addFloorAndCeiling(Vec2d(0, 0), Vec2d(kLength, kWidth), kCeiling);
  builder.addOuterWalls(Vec2d(0, 0), Vec2d(kLength, kWidth), kOuterWall, kCeiling);

  Random random(seed, 1);
  // The partition between hall and poster room, from wall to wall, with its two doors.
  const std::array<double, 2> doors = {2.2 + random.uniform(-0.4, 0.4),
                                       6.8 + random.uniform(-0.4, 0.4)};
  double y = kOuterWall;
  for (std::size_t d = 0; d <= doors.size(); ++d) {
    const double y_end = d < doors.size() ? doors[d] - kDoor / 2 : kWidth - kOuterWall;
    builder.addBox(Vec3d(kPartitionX, y, 0), Vec3d(kPartitionX + kPartition, y_end, kCeiling),
                   numbered("wall_partition_", int(d)));
    if (d < doors.size()) y = doors[d] + kDoor / 2;
  }
  // Tables of 1.4 m x 0.8 m, 0.75 m high, on a 2 x 2 grid of the hall.
  int table = 0;
  for (const double ty : {2.6, 6.4})
    for (const double tx : {3.0, 6.3}) {
      const Vec2d c(tx + random.uniform(-0.3, 0.3), ty + random.uniform(-0.3, 0.3));
      builder.addBox(Vec3d(c.x() - 0.7, c.y() - 0.4, 0), Vec3d(c.x() + 0.7, c.y() + 0.4, 0.75),
                     numbered("table_", table++));
    }
  // Poster boards 1.4 m wide, 1.8 m high, facing along x.
  const std::array<double, 3> board_x = {10.6, 12.2, 10.6};
  const std::array<double, 3> board_y = {2.4, 4.5, 6.6};
  for (std::size_t b = 0; b < board_x.size(); ++b) {
    const double by = board_y[b] + random.uniform(-0.3, 0.3);
    builder.addBox(Vec3d(board_x[b], by - 0.7, 0), Vec3d(board_x[b] + 0.08, by + 0.7, 1.8),
                   numbered("poster_board_", int(b)));
  }

  const std::vector<Vec2d> candidates = {{1.0, 1.0}, {1.0, 2.5}, {1.0, 4.5}, {1.0, 6.5},
                                         {1.0, 8.0}, {4.6, 4.5}, {8.0, 1.0}, {8.0, 8.0}};
  builder.addStarts(candidates, 0.0, 8);
  Random object_random(seed, 2);
  builder.sampleObjects(object_random, {Vec2d(0, 0), Vec2d(kLength, kWidth)}, 4);
  builder.setExploreBox(Vec3d(0, 0, 0), Vec3d(kLength, kWidth, kCeiling));
  return builder.take();
}

World generateMaze(std::uint64_t seed) {
  // A perfect maze on kColumns x kRows cells by a randomized depth-first search (the
  // recursive backtracker, with an explicit stack). Walls on the cell lines, merged into runs.
  constexpr int kColumns = 8, kRows = 6;
  constexpr double kCell = 2.0, kWall = 0.15, kHeight = 2.0;
  Random random(seed, 1);
  // east[c][r]: wall between (c, r) and (c + 1, r); north[c][r]: between (c, r) and (c, r + 1).
  std::vector<std::vector<bool>> east(kColumns, std::vector<bool>(kRows, true));
  std::vector<std::vector<bool>> north(kColumns, std::vector<bool>(kRows, true));
  std::vector<std::vector<bool>> visited(kColumns, std::vector<bool>(kRows, false));
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  visited[0][0] = true;
  while (!stack.empty()) {
    const auto [c, r] = stack.back();
    std::vector<std::pair<int, int>> next;
    for (const auto& [dc, dr] :
         {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int nc = c + dc, nr = r + dr;
      if (nc >= 0 && nc < kColumns && nr >= 0 && nr < kRows && !visited[nc][nr])
        next.emplace_back(nc, nr);
    }
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const auto [nc, nr] = next[std::size_t(random.integer(0, int(next.size()) - 1))];
    if (nc != c)
      east[std::min(c, nc)][r] = false;
    else
      north[c][std::min(r, nr)] = false;
    visited[nc][nr] = true;
    stack.emplace_back(nc, nr);
  }

  WorldBuilder builder("maze");
  const double h = kWall / 2;
  const double x_end = kColumns * kCell, y_end = kRows * kCell;
  builder.addFloorAndCeiling(Vec2d(-h, -h), Vec2d(x_end + h, y_end + h), 0.0);
  // Lines y = j * cell (j = 0 .. rows): runs of present walls along x.
  for (int j = 0; j <= kRows; ++j) {
    int run_start = -1;
    for (int c = 0; c <= kColumns; ++c) {
      const bool present = c < kColumns && (j == 0 || j == kRows || north[c][j - 1]);
      if (present && run_start < 0) run_start = c;
      if (!present && run_start >= 0) {
        builder.addBox(Vec3d(run_start * kCell - h, j * kCell - h, 0),
                       Vec3d(c * kCell + h, j * kCell + h, kHeight), numbered("wall_x_", j));
        run_start = -1;
      }
    }
  }
  for (int i = 0; i <= kColumns; ++i) {
    int run_start = -1;
    for (int r = 0; r <= kRows; ++r) {
      const bool present = r < kRows && (i == 0 || i == kColumns || east[i - 1][r]);
      if (present && run_start < 0) run_start = r;
      if (!present && run_start >= 0) {
        builder.addBox(Vec3d(i * kCell - h, run_start * kCell - h, 0),
                       Vec3d(i * kCell + h, r * kCell + h, kHeight), numbered("wall_y_", i));
        run_start = -1;
      }
    }
  }

  auto center = [&](int c, int r) { return Vec2d((c + 0.5) * kCell, (r + 0.5) * kCell); };
  builder.addStarts({center(0, 0), center(kColumns - 1, kRows - 1), center(kColumns - 1, 0),
                     center(0, kRows - 1), center(3, 2), center(4, 3)},
                    0.0, 6);
  Random object_random(seed, 2);
  builder.sampleObjects(object_random, {Vec2d(0, 0), Vec2d(x_end, y_end)}, 4);
  builder.setExploreBox(Vec3d(-h, -h, 0), Vec3d(x_end + h, y_end + h, kHeight));
  return builder.take();
}

namespace {

// A 2-D map extruded: the free region is the rectangle [0, size] less the solid rectangles,
// closed by walls outside it; a floor and no ceiling.
World extrudedMap(const std::string& name, std::uint64_t seed, const Vec2d& size,
                  const std::vector<Rect>& solids) {
  constexpr double kHeight = 2.5, kWall = 0.3;
  WorldBuilder builder(name);
  builder.addFloorAndCeiling(Vec2d(-kWall, -kWall), size + Vec2d(kWall, kWall), 0.0);
  builder.addOuterWalls(Vec2d(-kWall, -kWall), size + Vec2d(kWall, kWall), kWall, kHeight);
  for (std::size_t i = 0; i < solids.size(); ++i)
    builder.addBox(Vec3d(solids[i].min.x(), solids[i].min.y(), 0),
                   Vec3d(solids[i].max.x(), solids[i].max.y(), kHeight),
                   numbered("block_", int(i)));
  Random random(seed, 1);
  builder.sampleStarts(random, {Vec2d(0, 0), size}, 6);
  Random object_random(seed, 2);
  builder.sampleObjects(object_random, {Vec2d(0, 0), size}, 4);
  builder.setExploreBox(Vec3d(0, 0, 0), Vec3d(size.x(), size.y(), kHeight));
  return builder.take();
}

}  // namespace

World generateHobosU(std::uint64_t seed) {
  // HOBOS Fig. 9: a U opening north, 20 m x 20 m, arms 7 m wide around a 6 m x 13 m notch.
  return extrudedMap("hobos_u", seed, Vec2d(20, 20), {{Vec2d(7, 7), Vec2d(13, 20)}});
}

World generateHobosHoles(std::uint64_t seed) {
  // HOBOS Fig. 10: a non-convex region (a 7 m x 6 m corner notch) with four holes.
  return extrudedMap("hobos_holes", seed, Vec2d(24, 18),
                     {{Vec2d(17, 12), Vec2d(24, 18)},
                      {Vec2d(4, 4), Vec2d(8, 7)},
                      {Vec2d(11, 3), Vec2d(14, 8)},
                      {Vec2d(5, 11), Vec2d(9, 14)},
                      {Vec2d(17, 5), Vec2d(21, 8)}});
}

namespace {

struct Generator {
  const char* name;
  World (*generate)(std::uint64_t);
};
constexpr std::array<Generator, 7> kGenerators = {{
    {"carpark", &generateCarpark},
    {"storage", &generateStorage},
    {"office", &generateOffice},
    {"conference", &generateConference},
    {"maze", &generateMaze},
    {"hobos_u", &generateHobosU},
    {"hobos_holes", &generateHobosHoles},
}};

}  // namespace

std::vector<std::string> worldGeneratorNames() {
  std::vector<std::string> names;
  for (const Generator& g : kGenerators) names.emplace_back(g.name);
  return names;
}

World generateWorld(const std::string& name, std::uint64_t seed) {
  for (const Generator& g : kGenerators)
    if (name == g.name) return g.generate(seed);
  std::string valid;
  for (const Generator& g : kGenerators) valid += std::string(valid.empty() ? "" : ", ") + g.name;
  throw InputError("unknown world generator '" + name + "' (valid: " + valid + ")");
}

}  // namespace hobos::sim
