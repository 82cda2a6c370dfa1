// vision_bench: Markov localization (HOBOS paper, Eqs. 1-4) against the naive best-view match
// on the real 7-Scenes "redkitchen" sequence, with and without simulated occlusions by people.
//
// Protocol:
//  - Map: colour frames map-first..map-last (every map-stride-th), each a view with its SIFT
//    keys and recorded pose, partitioned into locations by the paper's rule (at least
//    min-fraction of keypoints and at least 6 matched with the previous view) for each
//    min-fraction of a sweep (the paper's 4% first); neighbours: consecutive locations, plus
//    (--link-overlaps) locations whose views match across by the same rule.
//  - Queries: the frames query-first..query-last found in the dataset (7-Scenes keeps even
//    frames only past 300), localized in order, one HMM over the whole run.
//  - Truth: the right location of a query is the location of the map view whose recorded camera
//    position is nearest to the query's recorded position. A second, stricter judge also
//    weighs the viewing direction (nearest by |dp| + 0.5 m per radian between optical axes).
//  - Occlusions, to mimic people walking by: every occlusion-every frames an episode of
//    occlusion-length frames (the last ones of each period); during it a vertical band of
//    occlusion-width of the image sweeps from left to right. "blank": the band is uniform grey (its
//    keypoints are lost). "replaced": the band shows the same columns of the map view farthest from
//    the query (features that belong elsewhere, as when distant views look alike). "full": the
//    whole frame is grey.
//  - --source sim: the same on the simulator's colour camera in the HOBOS U map (Fig. 9): a
//    mapping run along the U's centre line (a view every sim-step metres, turning in place at
//    the corners), then a query run beside it (sim-offset metres to the right, sim-phase of a
//    step later, other pixel noise). There, "people" are rendered: a 0.6 m x 0.3 m x 1.8 m box with
//    its own texture 1.3 m ahead of the camera, walking from left to right during an episode.
// Prints one markdown table row per (min-fraction, occlusion): locations, accuracy of the naive
// match and of the HMM over all queries and over occluded queries, by both judges, and the
// HMM's mean lag: truth minus estimate in location indices (mapping order; > 0: behind).
// --index: also the view map index (vision/view_map_index.h) against matching every view, on
// the unoccluded queries at the first min-fraction: time per query, the matches it misses or
// adds, the best view and the HMM's accuracy by each.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/image_file.h"
#include "hobos/io/rgbd_dataset.h"
#include "hobos/io/seven_scenes_reader.h"
#include "hobos/sim/analytic_scene.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_generators.h"
#include "hobos/vision/feature_matching.h"
#include "hobos/vision/grey_image.h"
#include "hobos/vision/location_graph.h"
#include "hobos/vision/location_partition.h"
#include "hobos/vision/markov_localizer.h"
#include "hobos/vision/sift_features.h"
#include "hobos/vision/view_correspondences.h"
#include "hobos/vision/view_map_index.h"

namespace {

using namespace hobos;
using namespace hobos::vision;

struct Frame {
  int number = 0;
  GreyImage image;
  Transform T_world_camera;
};

std::filesystem::path framePath(const std::filesystem::path& dir, int number, const char* suffix) {
  char name[64];
  std::snprintf(name, sizeof(name), "frame-%06d.%s", number, suffix);
  return dir / "frames" / name;
}

std::vector<Frame> readFrames(const std::filesystem::path& dir, int first, int last, int stride) {
  std::vector<Frame> frames;
  for (int n = first; n <= last; n += stride) {
    const auto image = framePath(dir, n, "color.jpg");
    if (!std::filesystem::exists(image)) continue;  // 7-Scenes subset: even frames past 300
    frames.push_back(
        {n, io::readGreyImageFile(image), io::readPoseMatrixFile(framePath(dir, n, "pose.txt"))});
  }
  return frames;
}

enum class Occlusion { kNone, kPeople, kBlank, kReplaced, kFull };
const char* name(Occlusion o) {
  switch (o) {
    case Occlusion::kNone:
      return "none";
    case Occlusion::kPeople:
      return "person (rendered)";
    case Occlusion::kBlank:
      return "blank band";
    case Occlusion::kReplaced:
      return "replaced band";
    case Occlusion::kFull:
      return "full frame";
  }
  return "?";
}

// The band's columns at step `step` of an episode of `length` frames: it enters at the left
// and leaves at the right.
std::pair<int, int> bandColumns(int width_px, double band_fraction, int step, int length) {
  const int band = int(band_fraction * width_px);
  const double progress = length > 1 ? double(step) / double(length - 1) : 0.5;
  const int left = int(std::lround(-band + progress * (width_px + band)));
  return {std::clamp(left, 0, width_px), std::clamp(left + band, 0, width_px)};
}

GreyImage occluded(const GreyImage& image, Occlusion kind, double band_fraction, int step,
                   int length, const GreyImage* elsewhere) {
  GreyImage out = image;
  if (kind == Occlusion::kFull) {
    std::fill(out.pixels.begin(), out.pixels.end(), std::uint8_t(110));
    return out;
  }
  const auto [u0, u1] = bandColumns(image.width_px, band_fraction, step, length);
  for (int v = 0; v < image.height_px; ++v)
    for (int u = u0; u < u1; ++u)
      out.at(u, v) = kind == Occlusion::kReplaced && elsewhere ? elsewhere->at(u, v) : 110;
  return out;
}

// The frames to map and to localize, and (simulator only) a renderer of query q with a person
// who has crossed `progress` (0 to 1) of the view.
struct Source {
  std::vector<Frame> map, queries;
  std::function<GreyImage(std::size_t query, double progress)> render_person;
};

// The simulated U map: camera poses along a polyline, views every step_m, turning in place at
// corners in steps of at most 30 degrees.
struct PathPose {
  Eigen::Vector2d position;
  double yaw_rad;
};

std::vector<PathPose> pathPoses(const std::vector<Eigen::Vector2d>& waypoints, double step_m,
                                double phase_m, double right_offset_m) {
  std::vector<PathPose> poses;
  double start_m = phase_m;  // distance into the current segment of its first pose
  Eigen::Vector2d previous_right = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Eigen::Vector2d a = waypoints[i], b = waypoints[i + 1];
    const Eigen::Vector2d direction = (b - a).normalized();
    const Eigen::Vector2d right(direction.y(), -direction.x());
    const double yaw = std::atan2(direction.y(), direction.x());
    if (!poses.empty()) {  // turn in place at the corner of the offset path (right angles)
      const double previous_yaw = poses.back().yaw_rad;
      const double turn = std::remainder(yaw - previous_yaw, 2.0 * M_PI);
      const int steps = int(std::ceil(std::abs(turn) / (M_PI / 6.0)));
      const Eigen::Vector2d corner = a + right_offset_m * (right + previous_right);
      for (int k = 1; k < steps; ++k) poses.push_back({corner, previous_yaw + turn * k / steps});
    }
    const double length = (b - a).norm();
    double d = start_m;
    for (; d <= length; d += step_m)
      poses.push_back({a + d * direction + right_offset_m * right, yaw});
    start_m = d - length;
    previous_right = right;
  }
  return poses;
}

Source simulatedSource(double step_m, double offset_m, double phase, std::uint64_t seed) {
  const sim::World world = sim::generateWorld("hobos_u", seed);
  const sim::WorldMesh mesh = sim::meshWithObjects(world);
  // The U's centre line: down the west arm, along the base, up the east arm (HOBOS Fig. 9,
  // 20 m x 20 m, arms 7 m wide).
  const std::vector<Eigen::Vector2d> waypoints{{3.5, 18.5}, {3.5, 3.5}, {16.5, 3.5}, {16.5, 18.5}};
  constexpr double kCameraHeight_m = 1.2;
  sim::ColorCameraConfig config;
  config.pixel_noise_sigma = 2.0;
  auto camera = std::make_shared<sim::ColorCamera>(config);
  auto caster = std::make_shared<sim::RayCaster>(mesh);
  auto pose = [&](const PathPose& p) {
    const Vec3d eye(p.position.x(), p.position.y(), kCameraHeight_m);
    return sim::lookAt(eye, eye + Vec3d(std::cos(p.yaw_rad), std::sin(p.yaw_rad), 0.0));
  };
  auto grey = [](const sim::ColorImage& rgb) {
    return greyFromRgb(rgb.width_px, rgb.height_px, rgb.rgb);
  };
  Source source;
  int number = 0;
  for (const PathPose& p : pathPoses(waypoints, step_m, 0.0, 0.0)) {
    const Transform T = pose(p);
    source.map.push_back({number, grey(camera->render(*caster, T, std::uint64_t(number))), T});
    ++number;
  }
  for (const PathPose& p : pathPoses(waypoints, step_m, phase * step_m, offset_m)) {
    const Transform T = pose(p);
    source.queries.push_back(
        {number, grey(camera->render(*caster, T, 1000003 + std::uint64_t(number))), T});
    ++number;
  }
  source.render_person = [mesh, camera, queries = source.queries](std::size_t q, double progress) {
    // A person 1.3 m ahead, walking from 1 m left to 1 m right of the optical axis.
    const Transform& T_world_camera = queries[q].T_world_camera;
    const double lateral_m = -1.0 + 2.0 * progress;
    const Vec3d feet_camera(lateral_m, 0.0, 1.3);
    Vec3d centre = T_world_camera * feet_camera;
    centre.z() = 0.0;
    sim::WorldMesh with_person = mesh;
    with_person.append(sim::transformed(
        sim::boxMesh(Vec3d(-0.15, -0.3, 0.0), Vec3d(0.15, 0.3, 1.8), "person"),
        Eigen::Translation3d(centre) * Eigen::AngleAxisd(std::atan2(T_world_camera.linear()(1, 2),
                                                                    T_world_camera.linear()(0, 2)),
                                                         Vec3d::UnitZ())));
    const sim::ColorImage rgb =
        camera->render(sim::RayCaster(with_person), T_world_camera, 2000003 + std::uint64_t(q));
    return greyFromRgb(rgb.width_px, rgb.height_px, rgb.rgb);
  };
  return source;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double viewingAngle(const Transform& a, const Transform& b) {
  const Vec3d za = a.linear().col(2), zb = b.linear().col(2);
  return std::atan2(za.cross(zb).norm(), za.dot(zb));
}

struct Accuracy {
  int right = 0, total = 0;
  void add(bool ok) {
    right += ok;
    ++total;
  }
  [[nodiscard]] double percent() const { return total ? 100.0 * right / total : 0.0; }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vision_bench: Markov localization against the naive best-view match (7-Scenes or sim)"};
  std::string dataset = "../shared/data/7scenes-redkitchen";
  int map_first = 0, map_last = 299, map_stride = 2, query_first = 630, query_last = 998;
  int max_features = 400, occlusion_every = 20, occlusion_length = 6;
  double occlusion_width = 0.5, likelihood_floor = 0.0, jump_probability = 0.0;
  bool link_overlaps = false, index = false;
  std::string source_name = "7scenes";
  double sim_step_m = 0.5, sim_offset_m = 0.3, sim_phase = 0.25;
  std::uint64_t sim_seed = 1;
  std::vector<double> fractions{0.04, 0.10, 0.15, 0.20, 0.25, 0.30};
  app.add_option("--source", source_name, "7scenes (real) or sim (the HOBOS U map)")
      ->check(CLI::IsMember({"7scenes", "sim"}));
  app.add_option("--sim-step", sim_step_m, "sim: metres between views");
  app.add_option("--sim-offset", sim_offset_m, "sim: the query run's offset to the right (m)");
  app.add_option("--sim-phase", sim_phase,
                 "sim: the query run's start along the path, fraction of a step (0.5 puts each "
                 "query halfway between two views, where the position judge is a tie)");
  app.add_option("--sim-seed", sim_seed, "sim: world seed");
  app.add_option("--dataset", dataset, "7-Scenes folder (camera-intrinsics.txt, frames/)");
  app.add_option("--map-first", map_first);
  app.add_option("--map-last", map_last);
  app.add_option("--map-stride", map_stride, "every n-th map frame is a view");
  app.add_option("--query-first", query_first);
  app.add_option("--query-last", query_last);
  app.add_option("--max-features", max_features, "SIFT keypoints per image (0: all)");
  app.add_option("--min-fractions", fractions, "the partition's min matched fractions to sweep");
  app.add_option("--occlusion-every", occlusion_every, "frames between occlusion starts");
  app.add_option("--occlusion-length", occlusion_length, "frames per occlusion");
  app.add_option("--occlusion-width", occlusion_width, "band width, fraction of the image");
  app.add_option("--likelihood-floor", likelihood_floor, "0: the paper's Eq. (2)");
  app.add_option("--hmm-jump", jump_probability,
                 "the HMM's probability of moving to any location in a step (0: Eq. 3)")
      ->check(CLI::Range(0.0, 0.999));
  app.add_flag("--link-overlaps", link_overlaps, "also link locations whose views match");
  app.add_flag("--index", index, "compare the view map index with matching every view");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto start = std::chrono::steady_clock::now();
    Source source;
    if (source_name == "sim") {
      source = simulatedSource(sim_step_m, sim_offset_m, sim_phase, sim_seed);
    } else {
      source.map = readFrames(dataset, map_first, map_last, map_stride);
      source.queries = readFrames(dataset, query_first, query_last, 1);
    }
    const std::vector<Frame>& map_frames = source.map;
    const std::vector<Frame>& queries = source.queries;
    if (map_frames.size() < 2 || queries.empty()) {
      std::fprintf(stderr, "vision_bench: no frames in %s\n", dataset.c_str());
      return 1;
    }
    SiftConfig sift;
    sift.max_features = max_features;
    std::vector<ImageFeatures> views;
    for (const Frame& f : map_frames) views.push_back(extractSiftFeatures(f.image, sift));
    std::fprintf(stderr, "%zu views, %zu queries; map features %.1f s\n", views.size(),
                 queries.size(), seconds(start));

    // Consecutive matches of the mapping run (the partition's input) and, if asked, the view
    // pairs that match across (for --link-overlaps).
    std::vector<ConsecutiveMatch> consecutive;
    for (std::size_t k = 1; k < views.size(); ++k)
      consecutive.push_back(
          {int(matchFeatures(views[k], views[k - 1]).size()), int(views[k].size())});
    std::vector<std::vector<int>> cross(views.size(), std::vector<int>(views.size(), 0));
    if (link_overlaps)
      for (std::size_t a = 0; a < views.size(); ++a)
        for (std::size_t b = a + 2; b < views.size(); ++b)
          cross[a][b] = int(matchFeatures(views[a], views[b]).size());

    // The judges: nearest map view by position, and by position and viewing direction.
    std::vector<int> nearest_view(queries.size()), nearest_pose_view(queries.size());
    std::vector<double> nearest_distance(queries.size());
    for (std::size_t q = 0; q < queries.size(); ++q) {
      double best = 1e30, best_pose = 1e30;
      for (std::size_t v = 0; v < map_frames.size(); ++v) {
        const double d =
            (queries[q].T_world_camera.translation() - map_frames[v].T_world_camera.translation())
                .norm();
        const double d_pose =
            d + 0.5 * viewingAngle(queries[q].T_world_camera, map_frames[v].T_world_camera);
        if (d < best) best = d, nearest_view[q] = int(v);
        if (d_pose < best_pose) best_pose = d_pose, nearest_pose_view[q] = int(v);
      }
      nearest_distance[q] = best;
    }

    // Per occlusion: the query features and their matches against every view.
    std::vector<Occlusion> occlusions{Occlusion::kNone, Occlusion::kBlank, Occlusion::kReplaced,
                                      Occlusion::kFull};
    if (source.render_person) occlusions.insert(occlusions.begin() + 1, Occlusion::kPeople);
    std::vector<bool> is_occluded(queries.size());
    std::vector<int> episode_step(queries.size());
    for (std::size_t q = 0; q < queries.size(); ++q) {
      // Episodes end each period, so the run starts unoccluded.
      const int phase = int(q) % occlusion_every - (occlusion_every - occlusion_length);
      is_occluded[q] = phase >= 0;
      episode_step[q] = std::max(phase, 0);
    }
    std::vector<std::vector<std::vector<int>>> view_matches(occlusions.size());
    for (std::size_t o = 0; o < occlusions.size(); ++o) {
      const auto t0 = std::chrono::steady_clock::now();
      view_matches[o].resize(queries.size());
      for (std::size_t q = 0; q < queries.size(); ++q) {
        if (o > 0 && !is_occluded[q]) {  // unoccluded frames are the same in every condition
          view_matches[o][q] = view_matches[0][q];
          continue;
        }
        // The map view farthest from the query shows in a replaced band.
        std::size_t farthest = 0;
        double farthest_m = -1.0;
        for (std::size_t v = 0; v < map_frames.size(); ++v) {
          const double d =
              (queries[q].T_world_camera.translation() - map_frames[v].T_world_camera.translation())
                  .norm();
          if (d > farthest_m) farthest_m = d, farthest = v;
        }
        const double progress =
            occlusion_length > 1 ? double(episode_step[q]) / double(occlusion_length - 1) : 0.5;
        const GreyImage image =
            o == 0 ? queries[q].image
            : occlusions[o] == Occlusion::kPeople
                ? source.render_person(q, progress)
                : occluded(queries[q].image, occlusions[o], occlusion_width, episode_step[q],
                           occlusion_length, &map_frames[farthest].image);
        const ImageFeatures features = extractSiftFeatures(image, sift);
        std::vector<int> counts(views.size());
        for (std::size_t v = 0; v < views.size(); ++v)
          counts[v] = int(matchFeatures(features, views[v]).size());
        view_matches[o][q] = std::move(counts);
      }
      std::fprintf(stderr, "occlusion '%s': matching %.1f s\n", name(occlusions[o]), seconds(t0));
    }

    std::printf(
        "| min fraction | locations | neighbour pairs | views per location (median) | occlusion | "
        "naive: all | HMM: all | naive: occluded | HMM: occluded | naive: all, pose judge | "
        "HMM: all, pose judge | HMM lag (locations) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const double fraction : fractions) {
      LocationPartitionConfig partition;
      partition.min_matched_fraction = fraction;
      const std::vector<int> location_of_view = partitionIntoLocations(consecutive, partition);
      const int location_count = location_of_view.back() + 1;
      LocationGraph graph = LocationGraph::chain(location_count);
      if (link_overlaps)
        for (std::size_t a = 0; a < views.size(); ++a)
          for (std::size_t b = a + 2; b < views.size(); ++b) {
            const int la = location_of_view[a], lb = location_of_view[b];
            if (la != lb && !graph.areNeighbours(la, lb) &&
                sameLocation({cross[a][b], int(views[a].size())}, partition))
              graph.link(la, lb);
          }
      int neighbour_pairs = 0;
      for (int l = 0; l < location_count; ++l) neighbour_pairs += int(graph.neighbours(l).size());
      neighbour_pairs /= 2;
      std::vector<int> sizes(std::size_t(location_count), 0);
      for (const int l : location_of_view) ++sizes[std::size_t(l)];
      std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());

      for (std::size_t o = 0; o < occlusions.size(); ++o) {
        MarkovLocalizerConfig hmm_config;
        hmm_config.likelihood_floor = likelihood_floor;
        hmm_config.jump_probability = jump_probability;
        MarkovLocalizer hmm(graph.transitionMatrix(), hmm_config);
        Accuracy naive_all, hmm_all, naive_occluded, hmm_occluded, naive_pose, hmm_pose;
        double hmm_lag_sum = 0.0;  // truth - estimate, in location indices (mapping order)
        for (std::size_t q = 0; q < queries.size(); ++q) {
          const ViewMapCorrespondences c =
              correspondencesFromViewMatches(view_matches[o][q], location_of_view, location_count);
          const int naive = c.best_location;  // -1 when nothing matched: wrong
          const int markov = hmm.update(c.location_matches).location;
          const int truth = location_of_view[std::size_t(nearest_view[q])];
          const int truth_pose = location_of_view[std::size_t(nearest_pose_view[q])];
          naive_all.add(naive == truth);
          hmm_all.add(markov == truth);
          naive_pose.add(naive == truth_pose);
          hmm_pose.add(markov == truth_pose);
          hmm_lag_sum += double(truth - markov);
          if (o > 0 && is_occluded[q]) {
            naive_occluded.add(naive == truth);
            hmm_occluded.add(markov == truth);
          }
        }
        auto cell = [](const Accuracy& a) {
          char text[32];
          if (a.total == 0) return std::string("-");
          std::snprintf(text, sizeof(text), "%.1f%%", a.percent());
          return std::string(text);
        };
        std::printf("| %.2f | %d | %d | %d | %s | %s | %s | %s | %s | %s | %s | %+.1f |\n",
                    fraction, location_count, neighbour_pairs, sizes[sizes.size() / 2],
                    name(occlusions[o]), cell(naive_all).c_str(), cell(hmm_all).c_str(),
                    cell(naive_occluded).c_str(), cell(hmm_occluded).c_str(),
                    cell(naive_pose).c_str(), cell(hmm_pose).c_str(),
                    hmm_lag_sum / double(queries.size()));
      }
    }
    if (index) {
      LocationPartitionConfig partition;
      partition.min_matched_fraction = fractions.front();
      const std::vector<int> location_of_view = partitionIntoLocations(consecutive, partition);
      const int location_count = location_of_view.back() + 1;
      std::vector<MapView> map_views;
      for (const ImageFeatures& v : views) map_views.push_back({v, std::nullopt});
      const ViewMap map(std::move(map_views), location_of_view,
                        LocationGraph::chain(location_count));
      const auto t_build = std::chrono::steady_clock::now();
      const ViewMapIndex view_index(map);
      const double build_s = seconds(t_build);
      MarkovLocalizer brute_hmm(map.graph().transitionMatrix()),
          index_hmm(map.graph().transitionMatrix());
      std::vector<double> brute_s, index_s;
      double brute_total = 0.0, missed = 0.0, added = 0.0;
      Accuracy brute_right, index_right, same_best;
      for (std::size_t q = 0; q < queries.size(); ++q) {
        const ImageFeatures features = extractSiftFeatures(queries[q].image, sift);
        auto t0 = std::chrono::steady_clock::now();
        const ViewMapCorrespondences exact = matchAgainstViewMap(map, features);
        brute_s.push_back(seconds(t0));
        t0 = std::chrono::steady_clock::now();
        const ViewMapCorrespondences fast = view_index.match(features);
        index_s.push_back(seconds(t0));
        for (std::size_t v = 0; v < views.size(); ++v) {
          brute_total += exact.view_matches[v];
          missed += std::max(0, exact.view_matches[v] - fast.view_matches[v]);
          added += std::max(0, fast.view_matches[v] - exact.view_matches[v]);
        }
        same_best.add(fast.best_view == exact.best_view);
        const int truth = location_of_view[std::size_t(nearest_pose_view[q])];
        brute_right.add(brute_hmm.update(exact.location_matches).location == truth);
        index_right.add(index_hmm.update(fast.location_matches).location == truth);
      }
      const auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        return v[v.size() / 2];
      };
      std::printf(
          "\nview map index (%d views, %d locations at %.2f; built in %.2f s): per query "
          "%.4f s against %.4f s matching every view (median, %.1fx faster); matches missed "
          "%.1f%%, added %.1f%%; same best view %.1f%%; HMM right (pose judge) %.1f%% by the "
          "index, %.1f%% by every view\n",
          map.viewCount(), location_count, fractions.front(), build_s, median(index_s),
          median(brute_s), median(brute_s) / median(index_s), 100.0 * missed / brute_total,
          100.0 * added / brute_total, same_best.percent(), index_right.percent(),
          brute_right.percent());
    }
    std::vector<double> distances = nearest_distance;
    std::sort(distances.begin(), distances.end());
    std::printf(
        "\nqueries: %zu (%zu occluded per condition); query to nearest map view: median "
        "%.2f m, max %.2f m; total %.0f s\n",
        queries.size(), std::size_t(std::count(is_occluded.begin(), is_occluded.end(), true)),
        distances[distances.size() / 2], distances.back(), seconds(start));
  } catch (const InputError& e) {
    std::fprintf(stderr, "vision_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
