#pragma once
// The mapping job behind `hobos map`: a recorded RGB-D sequence integrated into one robot's
// manifold map, with the figures a user wants to see (frames, patches, memory, time per
// stage), and the outputs written to a folder.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hobos/io/rgbd_dataset.h"
#include "hobos/manifold/manifold_map.h"

namespace hobos::mission {

struct MapJobConfig {
  manifold::PrivateMapConfig map;
  RobotId robot = 0;
  std::size_t max_frames = 0;  // 0: all frames
  std::size_t frame_step = 1;  // integrate every n-th frame
};

struct StageTimes {
  double read_s = 0.0, integrate_s = 0.0, filter_s = 0.0, mesh_s = 0.0, write_s = 0.0;
};

// One integrated frame, for the report's plots.
struct MapFrameSample {
  std::size_t frame = 0;  // index in the sequence
  Vec3d camera_world = Vec3d::Zero();
  double integrate_ms = 0.0;
  std::size_t patch = 0;  // of the patch it went into
};

struct MapJobResult {
  std::size_t frames = 0;
  std::size_t patches = 0;
  std::size_t blocks = 0;
  std::size_t observed_voxels = 0;
  std::size_t memory_bytes = 0;  // TSDF blocks and hash tables
  std::size_t delta_bytes = 0;   // what the terminated patches cost to broadcast
  std::size_t mesh_triangles = 0;
  std::size_t map_file_bytes = 0;
  StageTimes seconds;
  std::vector<MapFrameSample> samples;
};

// Called after each frame with (frames done, frames in all).
using Progress = std::function<void(std::size_t, std::size_t)>;

// Integrates the sequence into `map` (terminating the last patch at the end).
MapJobResult integrateSequence(const io::RgbdSequence& sequence, const MapJobConfig& config,
                               manifold::ManifoldMap& map, const Progress& progress = {});

// Writes into `dir`: map.ply and map.glb (all patches, coloured by robot),
// patches/patch_R_P.ply, map.hmap (the manifold map file), stats.json and stats.csv, and
// report.html (map_report.h). Fills the mesh and write figures.
void writeMapOutputs(const std::filesystem::path& dir, const manifold::ManifoldMap& map,
                     const MapJobConfig& config, MapJobResult& result);

}  // namespace hobos::mission
