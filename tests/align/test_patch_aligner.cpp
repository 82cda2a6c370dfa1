// Algorithm 1 on synthetic revisits: patches filled with the exact SDF of a furnished room at
// their true poses, then given drifted poses, as odometry drift would; the aligner must bring
// them back to the truth (patch_aligner.h, align_worker.h).

#include <gtest/gtest.h>

#include <random>

#include "align/align_scenes.h"
#include "hobos/align/align_worker.h"
#include "hobos/align/trajectory_correction.h"

namespace hobos::align {
namespace {

using test::box;

constexpr float kVoxel = 0.05f;
constexpr float kTruncation = 0.3f;

Transform rigid(double yaw_rad, double pitch_rad, const Vec3d& translation) {
  Transform T = Transform::Identity();
  T.linear() =
      (Eigen::AngleAxisd(yaw_rad, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3d::UnitY()))
          .toRotationMatrix();
  T.translation() = translation;
  return T;
}

double translationError(const Transform& a, const Transform& b) {
  return (a.translation() - b.translation()).norm();
}

// The room's left half and right half overlap over x in [-0.6, 0.6].
Aabb leftPart() { return box(Vec3d(-2.15, -1.65, -0.15), Vec3d(0.6, 1.65, 2.65)); }
Aabb rightPart() { return box(Vec3d(-0.6, -1.65, -0.15), Vec3d(2.15, 1.65, 2.65)); }

manifold::ManifoldMap emptyMap() {
  manifold::PrivateMapConfig config;
  config.voxel_size_m = kVoxel;
  config.integrator.truncation_m = kTruncation;
  return manifold::ManifoldMap(1, config);
}

// Adds an own patch with the scene's data at T_true, given the pose T_drift T_true.
void addPatch(manifold::ManifoldMap& map, const sim::AnalyticScene& scene, PatchKey key,
              const Transform& T_world_patch_true, const Aabb& region_world,
              const Transform& T_drift = Transform::Identity(), bool own = true) {
  auto patch =
      test::analyticPatch(scene, key, T_world_patch_true, region_world, kVoxel, kTruncation);
  patch->T_world_patch = T_drift * T_world_patch_true;
  if (own) {
    map.privateMap().insert(std::move(patch));
  } else {
    map.publicMap().insert(std::move(patch));
  }
}

// Mean |d - SDF| over the observed voxels within 0.25 m of a surface.
double meanSdfErrorNearSurfaces(const manifold::Patch& patch, const sim::AnalyticScene& scene) {
  double sum = 0.0;
  std::size_t count = 0;
  for (const auto& [index, block] : patch.tsdf.blocks())
    for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
      const tsdf::Voxel& voxel = block->voxels[i];
      if (!(voxel.weight > 0.0f)) continue;
      const double sdf = scene.signedDistance(
          patch.T_world_patch * patch.tsdf.voxelCenter(tsdf::globalVoxelIndex(index, i)));
      if (std::abs(sdf) > 0.25) continue;
      sum += std::abs(voxel.distance_m - sdf);
      ++count;
    }
  return count ? sum / double(count) : 1e9;
}

const Transform kDrift = rigid(0.05, 0.02, Vec3d(0.12, -0.08, 0.03));  // 12 cm, 3 degrees

class PatchAlignerTest : public ::testing::Test {
 protected:
  sim::AnalyticScene room = test::furnishedRoom();
  Transform T_true = rigid(0.7, 0.0, Vec3d(0.3, 0.2, 0.4));
};

TEST_F(PatchAlignerTest, RecoversTheDriftOfARevisitAndFusesIntoTheOlderPatch) {
  manifold::ManifoldMap map = emptyMap();
  addPatch(map, room, {1, 0}, Transform::Identity(), test::roomRegion());
  addPatch(map, room, {1, 5}, T_true, rightPart(), kDrift);
  const std::size_t reference_voxels = map.privateMap().find({1, 0})->tsdf.numObservedVoxels();

  PatchAligner aligner;
  const AlignmentRecord record = aligner.align(map, {1, 5});

  ASSERT_TRUE(record.reference.has_value());
  EXPECT_EQ(record.reference->key, (PatchKey{1, 0}));
  EXPECT_TRUE(record.reference->own);
  EXPECT_EQ(record.outcome, AlignmentOutcome::kFused) << record.icp.failure;
  EXPECT_LT(translationError(record.T_world_patch_after, T_true), 0.01);
  EXPECT_LT(test::rotationErrorRad(record.T_world_patch_after, T_true), 0.5 * M_PI / 180.0);
  // T_corr <- T_W<-W' T_corr: the inverse of the drift.
  EXPECT_LT(translationError(aligner.T_corr(), kDrift.inverse()), 0.01);
  EXPECT_TRUE(record.T_corr.isApprox(aligner.T_corr()));
  // Fused and deleted. The reference held the whole room already: it grows only by the rim
  // of the turned candidate's voxels, within a voxel of the room's box, and its distances stay
  // those of the room.
  EXPECT_EQ(map.privateMap().find({1, 5}), nullptr);
  const manifold::Patch* reference = map.privateMap().find({1, 0});
  ASSERT_NE(reference, nullptr);
  EXPECT_GT(record.fusion.voxels_fused, 100000u);
  EXPECT_LT(reference->tsdf.numObservedVoxels(), 1.05 * double(reference_voxels));
  EXPECT_LT(meanSdfErrorNearSurfaces(*reference, room), 0.005);
}

TEST_F(PatchAlignerTest, TheAccumulatedCorrectionPreCorrectsTheNextPatch) {
  manifold::ManifoldMap map = emptyMap();
  addPatch(map, room, {1, 0}, Transform::Identity(), test::roomRegion());
  addPatch(map, room, {1, 5}, T_true, rightPart(), kDrift);
  const Transform T_true_2 = rigid(-0.4, 0.0, Vec3d(-0.2, 0.1, 0.3));
  addPatch(map, room, {1, 6}, T_true_2, leftPart(), kDrift);
  PatchAlignerConfig config;
  config.fuse = false;
  PatchAligner aligner(config);
  ASSERT_EQ(aligner.align(map, {1, 5}).outcome, AlignmentOutcome::kCorrected);

  // Before its own ICP, the second patch is already within a centimetre of the truth.
  AlignmentJob job = aligner.prepare(map, {1, 6});
  EXPECT_LT(translationError(job.candidate->T_world_patch, T_true_2), 0.01);
  EXPECT_LT(translationError(map.privateMap().find({1, 6})->T_world_patch, T_true_2), 0.01);
  const AlignmentRecord record = aligner.apply(map, aligner.compute(std::move(job)));
  EXPECT_EQ(record.outcome, AlignmentOutcome::kCorrected);
  EXPECT_LT(translationError(record.T_world_patch_after, T_true_2), 0.01);
  EXPECT_LT(translationError(record.T_correction, Transform::Identity()), 0.01);
}

TEST_F(PatchAlignerTest, APublicReferenceCorrectsButIsNeverFusedInto) {
  manifold::ManifoldMap map = emptyMap();
  addPatch(map, room, {2, 3}, Transform::Identity(), test::roomRegion(), Transform::Identity(),
           /*own=*/false);
  addPatch(map, room, {1, 0}, T_true, rightPart(), kDrift);
  const std::uint64_t public_generation = map.publicMap().find({2, 3})->tsdf.generation();

  PatchAligner aligner;
  const AlignmentRecord record = aligner.align(map, {1, 0});

  ASSERT_TRUE(record.reference.has_value());
  EXPECT_EQ(record.reference->key, (PatchKey{2, 3}));
  EXPECT_FALSE(record.reference->own);
  EXPECT_EQ(record.outcome, AlignmentOutcome::kCorrected);
  const manifold::Patch* candidate = map.privateMap().find({1, 0});
  ASSERT_NE(candidate, nullptr);
  EXPECT_LT(translationError(candidate->T_world_patch, T_true), 0.01);
  EXPECT_EQ(map.publicMap().find({2, 3})->tsdf.generation(), public_generation);
}

TEST_F(PatchAlignerTest, APlaneIsNotCorrected) {
  const sim::AnalyticScene plane = test::singlePlane();
  const Aabb region = box(Vec3d(-2.0, -2.0, -0.3), Vec3d(2.0, 2.0, 0.3));
  manifold::ManifoldMap map = emptyMap();
  addPatch(map, plane, {1, 0}, Transform::Identity(), region);
  addPatch(map, plane, {1, 5}, Transform::Identity(), region, kDrift);

  PatchAligner aligner;
  const AlignmentRecord record = aligner.align(map, {1, 5});

  EXPECT_EQ(record.outcome, AlignmentOutcome::kIcpFailed);
  EXPECT_EQ(record.icp.status, IcpStatus::kDegenerate);
  EXPECT_TRUE(map.privateMap().find({1, 5})->T_world_patch.isApprox(kDrift));
  EXPECT_TRUE(aligner.T_corr().isApprox(Transform::Identity()));
}

TEST_F(PatchAlignerTest, PatchesThatDoNotOverlapOrAreTooRecentHaveNoReference) {
  manifold::ManifoldMap map = emptyMap();
  addPatch(map, room, {1, 0}, Transform::Identity(), leftPart());
  Transform far = Transform::Identity();
  far.translation() = Vec3d(10.0, 0.0, 0.0);
  addPatch(map, room, {1, 5}, Transform::Identity(), leftPart(), far);
  addPatch(map, room, {1, 2}, Transform::Identity(), leftPart());  // overlaps, but 2 ids after

  PatchAligner aligner;
  EXPECT_EQ(aligner.align(map, {1, 5}).outcome, AlignmentOutcome::kNoReference);
  const AlignmentRecord recent = aligner.align(map, {1, 2});
  EXPECT_EQ(recent.outcome, AlignmentOutcome::kNoReference);
  EXPECT_TRUE(map.privateMap().find({1, 5})->T_world_patch.isApprox(far));

  // With a gap of 2 allowed, {1, 2} finds {1, 0}.
  PatchAlignerConfig config;
  config.reference.min_own_patch_gap = 2;
  PatchAligner lenient(config);
  const AlignmentRecord found = lenient.align(map, {1, 2});
  ASSERT_TRUE(found.reference.has_value());
  EXPECT_EQ(found.reference->key, (PatchKey{1, 0}));
}

TEST_F(PatchAlignerTest, ActiveOrUnknownCandidatesAreRejected) {
  manifold::ManifoldMap map = emptyMap();
  addPatch(map, room, {1, 0}, Transform::Identity(), leftPart());
  map.privateMap().find({1, 0})->active = true;
  PatchAligner aligner;
  EXPECT_THROW((void)aligner.prepare(map, {1, 0}), std::invalid_argument);
  EXPECT_THROW((void)aligner.prepare(map, {1, 9}), std::invalid_argument);
}

TEST(PatchAlignerConfigTest, InvalidConfigsAreRejected) {
  PatchAlignerConfig config;
  std::string error;
  EXPECT_TRUE(config.isValid(&error)) << error;
  config.fuse_min_overlap_fraction = 1.5;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("fuse_min_overlap_fraction"), std::string::npos);
  config = {};
  config.icp.max_iterations = 0;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_THROW(PatchAligner{config}, std::invalid_argument);
}

// A drive through the room and back: patch i at a true pose along the way, its pose drifting
// more and more; every patch after the third can be aligned to an older one.
Transform drivenTruth(PatchId i) {
  const double s = double(i);
  return rigid(0.3 * s, 0.0, Vec3d(0.1 * s, -0.05 * s, 0.2));
}
Transform drivenDrift(PatchId i) {
  const double s = double(i);
  return rigid(0.01 * s, 0.004 * s, Vec3d(0.03 * s, 0.02 * s, -0.01 * s));
}
manifold::ManifoldMap drivenMap(const sim::AnalyticScene& room, std::vector<PatchKey>* keys) {
  manifold::ManifoldMap map = emptyMap();
  const Aabb parts[] = {leftPart(), rightPart()};
  for (PatchId i = 0; i < 6; ++i) {
    addPatch(map, room, {1, i}, drivenTruth(i), parts[i % 2], drivenDrift(i));
    keys->push_back({1, i});
  }
  return map;
}

TEST(AlignWorkerTest, ThePoseGraphAlsoCorrectsThePatchesBeforeARevisit) {
  const sim::AnalyticScene room = test::furnishedRoom();
  // Mean distance of each patch's corrected pose to its true pose, and how many patches the
  // graph moved after their own alignment.
  auto run = [&](bool pose_graph) {
    std::vector<PatchKey> keys;
    manifold::ManifoldMap map = drivenMap(room, &keys);
    PatchAlignerConfig config;
    config.pose_graph = pose_graph;
    // This drive's odometry errs by about 4 cm and 0.6 degree a step, whatever its length.
    config.graph.odometry_sigma_m = 0.05;
    config.graph.odometry_sigma_per_m = 0.0;
    config.graph.odometry_sigma_rad = 0.015;
    config.graph.odometry_sigma_rad_per_sqrt_m = 0.0;
    AlignWorker worker(config, AlignMode::kSynchronous);
    for (const PatchKey& key : keys) worker.submit(key);
    std::size_t moved = 0;
    for (const AlignmentRecord& r : worker.poll(map)) moved += r.moved_patches.size();
    double error = 0.0;
    for (const PatchKey& key : keys) {
      const Transform T_raw = drivenDrift(key.patch) * drivenTruth(key.patch);
      error += translationError(worker.corrections().of(key, worker.T_corr()) * T_raw,
                                drivenTruth(key.patch));
    }
    return std::pair{error / double(keys.size()), moved};
  };
  const auto [error_algorithm1, moved_algorithm1] = run(false);
  const auto [error_graph, moved_graph] = run(true);
  EXPECT_EQ(moved_algorithm1, 0u);
  EXPECT_GT(moved_graph, 0u);
  // Patches 1 and 2 have no reference of their own; Algorithm 1 leaves them drifted.
  EXPECT_LT(error_graph, 0.6 * error_algorithm1) << error_graph << " vs " << error_algorithm1;
}

TEST(AlignWorkerTest, BackgroundAndSynchronousModesAgree) {
  const sim::AnalyticScene room = test::furnishedRoom();
  std::vector<PatchKey> keys_sync, keys_async;
  manifold::ManifoldMap map_sync = drivenMap(room, &keys_sync);
  manifold::ManifoldMap map_async = drivenMap(room, &keys_async);

  AlignWorker sync({}, AlignMode::kSynchronous);
  AlignWorker background({}, AlignMode::kBackground);
  for (const PatchKey& key : keys_sync) sync.submit(key);
  for (const PatchKey& key : keys_async) background.submit(key);
  EXPECT_EQ(background.pending(), keys_async.size());
  const std::vector<AlignmentRecord> done_sync = sync.poll(map_sync);
  const std::vector<AlignmentRecord> done_async = background.drain(map_async);
  EXPECT_EQ(background.pending(), 0u);

  ASSERT_EQ(done_sync.size(), keys_sync.size());
  ASSERT_EQ(done_async.size(), keys_async.size());
  int aligned = 0;
  for (std::size_t i = 0; i < done_sync.size(); ++i) {
    EXPECT_EQ(done_sync[i].candidate, done_async[i].candidate);
    EXPECT_EQ(done_sync[i].outcome, done_async[i].outcome);
    EXPECT_EQ(done_sync[i].T_world_patch_after.matrix(),
              done_async[i].T_world_patch_after.matrix());
    aligned += done_sync[i].outcome == AlignmentOutcome::kFused ||
               done_sync[i].outcome == AlignmentOutcome::kCorrected;
  }
  EXPECT_GE(aligned, 3);  // patches 3, 4 and 5 revisit 0, 1 and 2
  EXPECT_EQ(sync.T_corr().matrix(), background.T_corr().matrix());
  ASSERT_EQ(map_sync.privateMap().size(), map_async.privateMap().size());
  for (const auto& [key, patch] : map_sync.privateMap().patches()) {
    const manifold::Patch* other = map_async.privateMap().find(key);
    ASSERT_NE(other, nullptr);
    EXPECT_EQ(patch->T_world_patch.matrix(), other->T_world_patch.matrix());
    EXPECT_EQ(patch->tsdf.numObservedVoxels(), other->tsdf.numObservedVoxels());
  }
}

TEST(AlignWorkerTest, FinishAppliesExactlyTheGivenNumberInOrder) {
  const sim::AnalyticScene room = test::furnishedRoom();
  std::vector<PatchKey> keys, keys_sync;
  manifold::ManifoldMap map = drivenMap(room, &keys);
  manifold::ManifoldMap map_sync = drivenMap(room, &keys_sync);
  AlignWorker background({}, AlignMode::kBackground), sync({}, AlignMode::kSynchronous);
  for (const PatchKey& key : keys) background.submit(key);
  for (const PatchKey& key : keys_sync) sync.submit(key);
  EXPECT_TRUE(background.finish(map, 0).empty());  // starts the first, applies nothing
  std::vector<AlignmentRecord> done = background.finish(map, 2);
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(background.pending(), keys.size() - 2);
  for (AlignmentRecord& r : background.finish(map, 100)) done.push_back(std::move(r));
  const std::vector<AlignmentRecord> done_sync = sync.finish(map_sync, keys_sync.size());
  ASSERT_EQ(done.size(), keys.size());
  ASSERT_EQ(done_sync.size(), keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(done[i].candidate, keys[i]);
    EXPECT_EQ(done[i].T_world_patch_after.matrix(), done_sync[i].T_world_patch_after.matrix());
  }
}

TEST(AlignWorkerTest, TheBackgroundWorkerKeepsThePatchesAlignedWhileMappingGoesOn) {
  const sim::AnalyticScene room = test::furnishedRoom();
  std::vector<PatchKey> keys;
  manifold::ManifoldMap map = drivenMap(room, &keys);
  AlignWorker background({}, AlignMode::kBackground);
  std::vector<AlignmentRecord> done;
  for (const PatchKey& key : keys) {
    background.submit(key);
    for (AlignmentRecord& r : background.poll(map)) done.push_back(std::move(r));
  }
  for (AlignmentRecord& r : background.drain(map)) done.push_back(std::move(r));
  ASSERT_EQ(done.size(), keys.size());
  for (std::size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i].candidate, keys[i]);
}

TEST(AlignWorkerTest, ChangingTheFrameMovesThePatchesAndConjugatesTCorr) {
  const sim::AnalyticScene room = test::furnishedRoom();
  std::vector<PatchKey> keys;
  manifold::ManifoldMap map = drivenMap(room, &keys);
  AlignWorker worker({}, AlignMode::kBackground);
  for (const PatchKey& key : keys) worker.submit(key);
  // The same alignments without the change of frame.
  std::vector<PatchKey> keys_old;
  manifold::ManifoldMap map_old = drivenMap(room, &keys_old);
  AlignWorker sync({}, AlignMode::kSynchronous);
  for (const PatchKey& key : keys_old) sync.submit(key);
  (void)sync.poll(map_old);

  const Transform T_new_old = rigid(1.0, 0.0, Vec3d(5.0, -2.0, 0.0));
  const std::vector<AlignmentRecord> done = worker.changeFrame(map, T_new_old);
  EXPECT_EQ(done.size(), keys.size());  // the submitted ones finished first
  EXPECT_TRUE(worker.T_corr().isApprox(T_new_old * sync.T_corr() * T_new_old.inverse(), 1e-9));
  ASSERT_EQ(map.privateMap().size(), map_old.privateMap().size());
  for (const auto& [key, patch] : map_old.privateMap().patches()) {
    const manifold::Patch* moved = map.privateMap().find(key);
    ASSERT_NE(moved, nullptr);
    EXPECT_TRUE(moved->T_world_patch.isApprox(T_new_old * patch->T_world_patch, 1e-9));
    EXPECT_TRUE(worker.corrections()
                    .of(key, Transform::Identity())
                    .isApprox(T_new_old * sync.corrections().of(key, Transform::Identity()) *
                                  T_new_old.inverse(),
                              1e-9));
  }
}

TEST(PatchCorrectionsTest, APoseMovesWithThePatchItWasMappedInto) {
  const Transform T_before = rigid(0.3, 0.0, Vec3d(1, 2, 0));
  const Transform T_after = rigid(0.32, 0.0, Vec3d(1.1, 1.9, 0));
  PatchCorrections corrections;
  corrections.set({1, 4}, T_after * T_before.inverse());
  const Transform T_world_robot = rigid(0.5, 0.0, Vec3d(1.5, 2.5, 0.2));
  const Transform fallback = rigid(0.0, 0.0, Vec3d(0, 0, 1));
  // The robot keeps its pose relative to the patch.
  const Transform corrected = corrections.of({1, 4}, fallback) * T_world_robot;
  EXPECT_TRUE((T_after.inverse() * corrected).isApprox(T_before.inverse() * T_world_robot, 1e-12));
  EXPECT_TRUE(corrections.of({1, 5}, fallback).isApprox(fallback));
  // In another frame, the correction of the re-expressed pose is the re-expressed corrected
  // pose.
  const Transform T_new_old = rigid(-1.1, 0.0, Vec3d(4, -3, 0));
  corrections.changeFrame(T_new_old);
  EXPECT_TRUE((corrections.of({1, 4}, fallback) * T_new_old * T_world_robot)
                  .isApprox(T_new_old * corrected, 1e-12));
}

}  // namespace
}  // namespace hobos::align
