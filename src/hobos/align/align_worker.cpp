#include "hobos/align/align_worker.h"

namespace hobos::align {

AlignWorker::AlignWorker(PatchAlignerConfig config, AlignMode mode)
    : mode_(mode), aligner_(std::move(config)) {
  if (mode_ == AlignMode::kBackground) thread_ = std::thread([this] { run(); });
}

AlignWorker::~AlignWorker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void AlignWorker::run() {
  for (;;) {
    std::optional<AlignmentJob> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
      if (stop_) return;
      job = std::move(job_);
      job_.reset();
    }
    std::optional<AlignmentResult> result;
    std::exception_ptr error;
    try {
      result = aligner_.compute(std::move(*job));
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      result_ = std::move(result);
      error_ = error;
    }
    wake_.notify_all();
  }
}

void AlignWorker::startNext(manifold::ManifoldMap& map) {
  while (!in_flight_ && !queue_.empty()) {
    const Submitted next = queue_.front();
    queue_.pop_front();
    const manifold::Patch* patch = map.privateMap().find(next.key);
    if (patch == nullptr || patch->active) continue;  // gone (or never terminated)
    AlignmentJob job = aligner_.prepare(map, next.key, next.T_applied);
    {
      std::lock_guard lock(mutex_);
      job_ = std::move(job);
    }
    in_flight_ = true;
    wake_.notify_all();
  }
}

std::vector<AlignmentRecord> AlignWorker::alignInline(manifold::ManifoldMap& map,
                                                      std::size_t count) {
  std::vector<AlignmentRecord> done;
  while (done.size() < count && !queue_.empty()) {
    const Submitted next = queue_.front();
    queue_.pop_front();
    const manifold::Patch* patch = map.privateMap().find(next.key);
    if (patch != nullptr && !patch->active)
      done.push_back(aligner_.align(map, next.key, next.T_applied));
  }
  return done;
}

std::optional<AlignmentResult> AlignWorker::takeResult(bool wait) {
  std::unique_lock lock(mutex_);
  if (wait) wake_.wait(lock, [this] { return result_.has_value() || error_ != nullptr; });
  std::optional<AlignmentResult> result = std::move(result_);
  result_.reset();
  const std::exception_ptr error = error_;
  error_ = nullptr;
  lock.unlock();
  if (result || error) in_flight_ = false;
  if (error) std::rethrow_exception(error);
  return result;
}

std::vector<AlignmentRecord> AlignWorker::poll(manifold::ManifoldMap& map) {
  if (mode_ == AlignMode::kSynchronous) return alignInline(map, queue_.size());
  std::vector<AlignmentRecord> done;
  if (in_flight_)
    if (std::optional<AlignmentResult> result = takeResult(false))
      done.push_back(aligner_.apply(map, std::move(*result)));
  startNext(map);
  return done;
}

std::vector<AlignmentRecord> AlignWorker::finish(manifold::ManifoldMap& map, std::size_t count) {
  if (mode_ == AlignMode::kSynchronous) return alignInline(map, count);
  std::vector<AlignmentRecord> done;
  startNext(map);
  while (done.size() < count && in_flight_) {
    done.push_back(aligner_.apply(map, std::move(*takeResult(true))));
    startNext(map);
  }
  return done;
}

std::vector<AlignmentRecord> AlignWorker::drain(manifold::ManifoldMap& map) {
  return finish(map, pending());
}

std::vector<AlignmentRecord> AlignWorker::changeFrame(manifold::ManifoldMap& map,
                                                      const Transform& T_new_old) {
  std::vector<AlignmentRecord> done = drain(map);
  map.privateMap().changeFrame(T_new_old);
  aligner_.changeFrame(T_new_old);
  return done;
}

}  // namespace hobos::align
