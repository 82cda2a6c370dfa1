#pragma once
// Algorithm 1 beside mapping (paper 000, Section IV-C: "the patch alignment procedure ...
// runs in parallel of the mapping process"; Section V-A: "processed in another thread").
//
// Terminated patches are submitted in order and aligned one at a time. The owner of the map
// calls poll() from the thread that writes the map (between depth frames, say): it applies a
// finished alignment and hands the next patch to the worker, which never touches the map and
// so never blocks integration. In kSynchronous mode poll() aligns every submitted patch at
// once, on the caller's thread. Both modes give the same result: each patch is prepared only
// after the previous one was applied, so it sees the same T_corr and the same own patches
// (public patches that arrive meanwhile may of course change what it is aligned to).

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "hobos/align/patch_aligner.h"

namespace hobos::align {

enum class AlignMode : std::uint8_t { kSynchronous, kBackground };

class AlignWorker {
 public:
  explicit AlignWorker(PatchAlignerConfig config = {}, AlignMode mode = AlignMode::kBackground);
  ~AlignWorker();  // finishes the alignment in flight (its result is dropped) and joins
  AlignWorker(const AlignWorker&) = delete;
  AlignWorker& operator=(const AlignWorker&) = delete;

  [[nodiscard]] AlignMode mode() const { return mode_; }
  [[nodiscard]] const Transform& T_corr() const { return aligner_.T_corr(); }
  // Owner thread only, like poll().
  [[nodiscard]] const PatchCorrections& corrections() const { return aligner_.corrections(); }
  [[nodiscard]] const PatchAlignerConfig& config() const { return aligner_.config(); }

  // Queues a terminated patch of the private map, whose pose carries the correction
  // `T_applied` already (PatchAligner::prepare).
  void submit(const PatchKey& candidate, const Transform& T_applied = Transform::Identity()) {
    queue_.push_back({candidate, T_applied});
  }
  // Applies what has finished and starts what is queued; returns the patches done now, in
  // submission order. Rethrows an exception raised by the alignment of a patch.
  [[nodiscard]] std::vector<AlignmentRecord> poll(manifold::ManifoldMap& map);
  // poll() until every submitted patch is done (waiting for the worker).
  [[nodiscard]] std::vector<AlignmentRecord> drain(manifold::ManifoldMap& map);
  // Applies the next `count` submitted patches (fewer if fewer are pending), waiting for the
  // worker, then hands it the next one. Unlike poll(), what it applies and when a patch is
  // prepared depend only on the calls, not on the worker's speed: a mission that calls it at
  // fixed frames replays the same.
  [[nodiscard]] std::vector<AlignmentRecord> finish(manifold::ManifoldMap& map, std::size_t count);
  // Re-expresses the private map and T_corr in another frame (co-localization); finishes the
  // submitted patches first (in the old frame) and returns them.
  [[nodiscard]] std::vector<AlignmentRecord> changeFrame(manifold::ManifoldMap& map,
                                                         const Transform& T_new_old);
  // Submitted patches not yet done (queued or in flight).
  [[nodiscard]] std::size_t pending() const { return queue_.size() + (in_flight_ ? 1 : 0); }

 private:
  void run();
  void startNext(manifold::ManifoldMap& map);
  // Synchronous mode: aligns up to `count` queued patches on the caller's thread.
  std::vector<AlignmentRecord> alignInline(manifold::ManifoldMap& map, std::size_t count);
  // The worker's result (waiting for it if `wait`), rethrowing what the alignment threw.
  std::optional<AlignmentResult> takeResult(bool wait);

  AlignMode mode_;
  PatchAligner aligner_;
  struct Submitted {
    PatchKey key;
    Transform T_applied;
  };
  std::deque<Submitted> queue_;  // owner thread only
  bool in_flight_ = false;       // owner thread only

  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<AlignmentJob> job_;        // guarded by mutex_
  std::optional<AlignmentResult> result_;  // guarded by mutex_
  std::exception_ptr error_;               // guarded by mutex_
  bool stop_ = false;                      // guarded by mutex_
  std::thread thread_;
};

}  // namespace hobos::align
