#pragma once
// The demo room (sim/demo_world.h) seen along its camera loop, written as a 7-Scenes dataset
// into `dir` (created): the input of the map job's tests. Returns the poses written.

#include <filesystem>
#include <vector>

#include "hobos/io/seven_scenes_writer.h"
#include "hobos/sim/demo_world.h"

namespace hobos::test {

inline std::vector<Transform> writeDemoDataset(const std::filesystem::path& dir, int frames) {
  std::filesystem::create_directories(dir);
  const sim::AnalyticScene scene = sim::demoRoom();
  const PinholeIntrinsics K = sim::demoCamera();
  std::vector<Transform> poses = sim::demoTrajectory(frames);
  io::writeSevenScenesIntrinsics(dir, K);
  for (std::size_t i = 0; i < poses.size(); ++i)
    io::writeSevenScenesFrame(dir, i, scene.renderDepth(K, poses[i]), poses[i]);
  return poses;
}

}  // namespace hobos::test
