#include "hobos/mission/map_job.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "hobos/io/gltf_writer.h"
#include "hobos/io/map_file.h"
#include "hobos/io/metrics_csv.h"
#include "hobos/io/ply_writer.h"
#include "hobos/mission/map_report.h"

namespace hobos::mission {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

MapJobResult integrateSequence(const io::RgbdSequence& sequence, const MapJobConfig& config,
                               manifold::ManifoldMap& map, const Progress& progress) {
  MapJobResult result;
  const std::size_t step = std::max<std::size_t>(config.frame_step, 1);
  std::size_t total = (sequence.size() + step - 1) / step;
  if (config.max_frames > 0) total = std::min(total, config.max_frames);
  const PinholeIntrinsics K = sequence.intrinsics();

  auto terminated = [&](const manifold::TerminatedPatch& event, double filter_s) {
    result.seconds.filter_s += filter_s;
    const manifold::Patch& patch = *map.privateMap().find(event.key);
    result.delta_bytes += manifold::encodePatchUpdate(manifold::makePatchUpdate(patch, 0)).size();
  };
  for (std::size_t n = 0; n < total; ++n) {
    auto start = Clock::now();
    const io::RgbdFrame frame = sequence.frame(n * step);
    result.seconds.read_s += secondsSince(start);
    start = Clock::now();
    const manifold::FrameResult r = map.privateMap().integrate(
        manifold::DepthFrame{frame.depth, K, frame.T_world_camera, frame.timestamp_s});
    const double integrate_s = secondsSince(start);
    result.seconds.integrate_s += integrate_s;
    result.samples.push_back(
        {n * step, frame.T_world_camera.translation(), 1000.0 * integrate_s, r.patch.patch});
    if (r.terminated) terminated(*r.terminated, 0.0);
    ++result.frames;
    if (progress) progress(n + 1, total);
  }
  const auto start = Clock::now();
  if (const auto last = map.privateMap().terminateActive()) terminated(*last, secondsSince(start));

  for (const manifold::Patch* patch : map.allPatches()) {
    ++result.patches;
    result.blocks += patch->tsdf.numBlocks();
    result.observed_voxels += patch->tsdf.numObservedVoxels();
    result.memory_bytes += patch->tsdf.memoryBytes();
  }
  return result;
}

void writeMapOutputs(const std::filesystem::path& dir, const manifold::ManifoldMap& map,
                     const MapJobConfig& config, MapJobResult& result) {
  std::filesystem::create_directories(dir / "patches");
  auto start = Clock::now();
  TriangleMesh merged;
  std::vector<std::pair<std::string, TriangleMesh>> patch_meshes;
  for (const manifold::Patch* patch : map.allPatches()) {
    TriangleMesh mesh = manifold::worldMesh(*patch);
    manifold::appendMesh(merged, mesh);
    patch_meshes.emplace_back("patch_" + std::to_string(patch->key.robot) + "_" +
                                  std::to_string(patch->key.patch) + ".ply",
                              std::move(mesh));
  }
  result.mesh_triangles = merged.triangles.size();
  result.seconds.mesh_s = secondsSince(start);

  start = Clock::now();
  for (const auto& [name, mesh] : patch_meshes) io::writePly(dir / "patches" / name, mesh);
  io::writePly(dir / "map.ply", merged);
  io::writeGlb(dir / "map.glb", merged);
  io::saveMap(dir / "map.hmap", map);
  result.map_file_bytes = std::filesystem::file_size(dir / "map.hmap");
  result.seconds.write_s = secondsSince(start);

  const manifold::PrivateMapConfig& m = config.map;
  nlohmann::json stats = {
      {"frames", result.frames},
      {"patches", result.patches},
      {"blocks", result.blocks},
      {"observed_voxels", result.observed_voxels},
      {"bytes",
       {{"tsdf_memory", result.memory_bytes},
        {"patch_updates", result.delta_bytes},
        {"map_file", result.map_file_bytes}}},
      {"mesh_triangles", result.mesh_triangles},
      {"seconds",
       {{"read", result.seconds.read_s},
        {"integrate", result.seconds.integrate_s},
        {"filter", result.seconds.filter_s},
        {"mesh", result.seconds.mesh_s},
        {"write", result.seconds.write_s}}},
      {"ms_per_frame_integrate",
       result.frames ? 1000.0 * result.seconds.integrate_s / double(result.frames) : 0.0},
      {"config",
       {{"voxel_size_m", m.voxel_size_m},
        {"truncation_m", m.integrator.truncation_m},
        {"min_range_m", m.integrator.min_range_m},
        {"max_range_m", m.integrator.max_range_m},
        {"patch_max_translation_m", m.lifetime.max_translation_m},
        {"patch_max_rotation_rad", m.lifetime.max_rotation_rad},
        {"patch_max_frames", m.lifetime.max_frames},
        {"filter_min_weight", m.filter_min_weight}}},
  };
  io::writeMetricsFiles(dir / "stats.json", stats);
  writeReportPage(dir / "report.html", mapReportPage(map, merged, result, stats));
}

}  // namespace hobos::mission
