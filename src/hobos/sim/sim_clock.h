#pragma once
// The simulator's lockstep clock: time is an integer number of ticks of a fixed step, so
// that it never accumulates rounding and a run replays exactly. Periodic tasks (depth at
// 5 Hz, odometry and control at 20 Hz, the exploration grid at 10 Hz, ...) ask a `Rate`
// whether they are due at a tick. Nothing here reads the wall clock.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <string>

namespace hobos::sim {

inline constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

struct SimClockConfig {
  std::int64_t step_ns = 1'000'000;  // one tick: 1 ms

  [[nodiscard]] bool isValid(std::string* error = nullptr) const {
    if (step_ns > 0) return true;
    if (error) *error = "clock step_ns must be positive";
    return false;
  }
};

// A task that runs at `hz`: its k-th run (k = 0, 1, ...) happens at the first tick whose
// time is at or after k / hz, so it runs at tick 0 and exactly floor(t * hz) + 1 times over
// the ticks [0, t * ticks-per-second]. Rates are rounded to 1 mHz and handled as exact
// fractions, so no rounding builds up however long a mission runs. A rate whose period is
// a whole number of ticks fires every periodTicks() ticks.
class Rate {
 public:
  Rate(double hz, std::int64_t step_ns) : step_ns_(step_ns) {
    assert(step_ns > 0 && hz > 0.0 && hz < 1e9);
    millihertz_ = std::max<std::int64_t>(1, std::llround(hz * 1000.0));
    // Runs through tick t: floor(t * step_ns * mHz / 1e12) + 1 = floor(t * a / b) + 1.
    const std::int64_t numerator = step_ns * millihertz_;
    const std::int64_t denominator = kNanosecondsPerSecond * 1000;
    const std::int64_t divisor = std::gcd(numerator, denominator);
    a_ = numerator / divisor;
    b_ = denominator / divisor;
    assert(a_ <= std::numeric_limits<std::int64_t>::max() / b_);  // (t % b) * a fits
  }

  [[nodiscard]] double hz() const { return double(millihertz_) / 1000.0; }
  // Number of runs at the ticks 0..tick (0 for a negative tick).
  [[nodiscard]] std::int64_t runsThrough(std::int64_t tick) const {
    if (tick < 0) return 0;
    return (tick / b_) * a_ + ((tick % b_) * a_) / b_ + 1;
  }
  // Whether the task runs at this tick.
  [[nodiscard]] bool due(std::int64_t tick) const {
    return runsThrough(tick) > runsThrough(tick - 1);
  }
  // The first tick at or after `tick` at which the task runs.
  [[nodiscard]] std::int64_t nextDue(std::int64_t tick) const {
    if (tick <= 0) return 0;
    const std::int64_t k = runsThrough(tick - 1);  // the index of the next run
    // First t with floor(t * a / b) >= k: t = ceil(k * b / a).
    return (k / a_) * b_ + ((k % a_) * b_ + a_ - 1) / a_;
  }
  // True when runs are evenly spaced: the period is a whole number of ticks (a == 1).
  [[nodiscard]] bool isExact() const { return a_ == 1; }
  // The period in ticks when isExact(), else 0.
  [[nodiscard]] std::int64_t periodTicks() const { return a_ == 1 ? b_ : 0; }
  [[nodiscard]] std::int64_t step_ns() const { return step_ns_; }

 private:
  std::int64_t step_ns_;
  std::int64_t millihertz_ = 1;
  std::int64_t a_ = 1;  // runsThrough(t) = floor(t * a_ / b_) + 1
  std::int64_t b_ = 1;
};

class SimClock {
 public:
  explicit SimClock(const SimClockConfig& config = {}) : step_ns_(config.step_ns) {
    assert(config.isValid());
  }

  [[nodiscard]] std::int64_t tick() const { return tick_; }
  [[nodiscard]] std::int64_t step_ns() const { return step_ns_; }
  [[nodiscard]] double step_s() const { return double(step_ns_) * 1e-9; }
  [[nodiscard]] std::int64_t now_ns() const { return tick_ * step_ns_; }
  // Exact to the double nearest tick * step (no accumulated error).
  [[nodiscard]] double now_s() const {
    return double(now_ns() / kNanosecondsPerSecond) +
           double(now_ns() % kNanosecondsPerSecond) * 1e-9;
  }
  void advance(std::int64_t ticks = 1) {
    assert(ticks >= 0);
    tick_ += ticks;
  }
  // A task schedule on this clock's ticks.
  [[nodiscard]] Rate rate(double hz) const { return Rate(hz, step_ns_); }

 private:
  std::int64_t step_ns_;
  std::int64_t tick_ = 0;
};

// The largest clock step (ns) of which every period 1 / hz is a whole multiple, e.g. 50 ms
// for {5, 10, 20} Hz; 0 when a period is not a whole number of nanoseconds (then use a
// small step such as 1 ms: Rate still fires the right number of times).
[[nodiscard]] inline std::int64_t lockstepStep_ns(std::initializer_list<double> rates_hz) {
  std::int64_t step = 0;
  for (const double hz : rates_hz) {
    if (!(hz > 0.0)) return 0;
    const std::int64_t millihertz = std::llround(hz * 1000.0);
    if (millihertz <= 0 || (kNanosecondsPerSecond * 1000) % millihertz != 0) return 0;
    step = std::gcd(step, kNanosecondsPerSecond * 1000 / millihertz);
  }
  return step;
}

}  // namespace hobos::sim
