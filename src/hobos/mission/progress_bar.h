#pragma once
// A progress line for long commands: what is done (a bar and a percentage), the command's own
// figures (simulated time, coverage, objects found, frames), the wall time since its first
// update and an estimate of the time left, from the fraction done (or, as a bound, from the
// fraction of a time limit) and the wall time it took:
//
//   mapping [#########...............]  38% | frame 46/120 | wall 52 s | 1:25 left
//   exploring [###.....]  38% | sim 41.0 s of 900 s | coverage 34.5% of 90% | wall 52 s |
//   at most 18:09 left
//
// On a terminal the line is redrawn in place ("\r", at most `redraw_period_s` apart); elsewhere
// (a log, a pipe) plain lines are written, at most one per `line_period_s`, and one at the end.
// The text goes to a sink and the wall time comes from a clock, both given: the bar does no I/O
// and reads no clock itself.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace hobos::mission {

struct ProgressBarConfig {
  bool redraw_in_place = true;   // a terminal: "\r" and redraws; else plain lines
  double line_period_s = 10.0;   // plain lines: at most one per this much wall time
  double redraw_period_s = 0.1;  // a terminal: at most one redraw per this much wall time
  int bar_width = 24;            // characters between the brackets
  int max_width = 0;             // a terminal: lines cut to this many characters (0: no limit)
};

class ProgressBar {
 public:
  using Sink = std::function<void(std::string_view text)>;
  using WallClock = std::function<double()>;  // seconds, from any origin

  ProgressBar(std::string label, ProgressBarConfig config, Sink sink, WallClock wall_clock);
  ~ProgressBar();  // ends an open line
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // `fraction_done` in [0, 1] (clamped); `status` the command's figures ("sim 41.0 s | ...").
  // `limit_fraction`, if given, is how far the command is towards the limit that ends it at
  // the latest (a mission's simulated time limit); see formatProgressLine.
  void update(double fraction_done, std::string_view status,
              std::optional<double> limit_fraction = std::nullopt);
  // Before other output goes to the same terminal: blanks the bar's line, so that the output
  // starts at its beginning; the next update draws the bar again.
  void clear();
  // The last line, whatever the time since the one before: "label done | status | wall 1:17";
  // nothing for a bar that was never updated. Later updates are ignored.
  void finish(std::string_view status);

 private:
  void emit(const std::string& line);

  std::string label_;
  ProgressBarConfig config_;
  Sink sink_;
  WallClock wall_clock_;
  std::optional<double> start_s_;  // the first update: the work it shows starts there
  std::optional<double> last_output_s_;
  std::size_t drawn_width_ = 0;  // of the line now on the terminal (0: none)
  bool finished_ = false;
};

// The wall time still needed at the rate so far: elapsed * (1 - f) / f; nullopt before there
// is a rate to go by (f below 1% or under a second elapsed).
[[nodiscard]] std::optional<double> estimateSecondsLeft(double fraction_done, double elapsed_s);

// A duration for people: "42 s", "3:05", "1:02:03".
[[nodiscard]] std::string formatDuration(double seconds);

// The line the bar shows (without "\r" or "\n"). With `limit_fraction` the time left is a
// bound, "at most 3:05 left", from that fraction alone: a mission that ends at its target or
// its time limit may reach the target at any time (the last of five objects found after four
// in a minute can take twenty more), while its simulated time runs at a steady rate.
[[nodiscard]] std::string formatProgressLine(std::string_view label, double fraction_done,
                                             std::string_view status, double elapsed_s,
                                             int bar_width,
                                             std::optional<double> limit_fraction = std::nullopt);

// How far a mission is that ends at whichever comes first, its time limit or its target (a
// coverage, a count of objects): the larger of time / max_time and measure / target, in
// [0, 1]. A limit or target that is not positive is left out.
[[nodiscard]] double missionFractionDone(double sim_time_s, double max_time_s, double measure,
                                         double target);

}  // namespace hobos::mission
