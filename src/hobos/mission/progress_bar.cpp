#include "hobos/mission/progress_bar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace hobos::mission {

std::optional<double> estimateSecondsLeft(double fraction_done, double elapsed_s) {
  if (!(fraction_done >= 0.01) || !(elapsed_s >= 1.0)) return std::nullopt;
  if (fraction_done >= 1.0) return 0.0;
  return elapsed_s * (1.0 - fraction_done) / fraction_done;
}

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long total = std::lround(seconds);
  char text[32];
  if (total < 60)
    std::snprintf(text, sizeof(text), "%ld s", total);
  else if (total < 3600)
    std::snprintf(text, sizeof(text), "%ld:%02ld", total / 60, total % 60);
  else
    std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  return text;
}

std::string formatProgressLine(std::string_view label, double fraction_done,
                               std::string_view status, double elapsed_s, int bar_width,
                               std::optional<double> limit_fraction) {
  const double f = std::clamp(std::isfinite(fraction_done) ? fraction_done : 0.0, 0.0, 1.0);
  std::string line(label);
  if (bar_width > 0) {
    const int filled = std::clamp(int(std::floor(f * bar_width)), 0, bar_width);
    line += " [" + std::string(std::size_t(filled), '#') +
            std::string(std::size_t(bar_width - filled), '.') + "]";
  }
  char percent[8];
  std::snprintf(percent, sizeof(percent), " %3d%%", int(std::floor(100.0 * f)));
  line += percent;
  if (!status.empty()) line += " | " + std::string(status);
  line += " | wall " + formatDuration(elapsed_s);
  const std::optional<double> left =
      f >= 1.0 ? 0.0
               : estimateSecondsLeft(limit_fraction ? std::clamp(*limit_fraction, 0.0, 1.0) : f,
                                     elapsed_s);
  line += " | ";
  if (limit_fraction && left && *left > 0.0) line += "at most ";
  line += (left ? formatDuration(*left) : std::string("?")) + " left";
  return line;
}

double missionFractionDone(double sim_time_s, double max_time_s, double measure, double target) {
  double f = 0.0;
  if (max_time_s > 0.0) f = std::max(f, sim_time_s / max_time_s);
  if (target > 0.0) f = std::max(f, measure / target);
  return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.0;
}

ProgressBar::ProgressBar(std::string label, ProgressBarConfig config, Sink sink,
                         WallClock wall_clock)
    : label_(std::move(label)),
      config_(config),
      sink_(std::move(sink)),
      wall_clock_(std::move(wall_clock)) {}

ProgressBar::~ProgressBar() {
  if (drawn_width_ > 0 && !finished_) sink_("\n");
}

void ProgressBar::emit(const std::string& line) {
  if (!config_.redraw_in_place) {
    sink_(line + "\n");
    return;
  }
  // A line longer than the terminal would wrap, and "\r" would not return to its start.
  const std::string shown = config_.max_width > 1 && line.size() >= std::size_t(config_.max_width)
                                ? line.substr(0, std::size_t(config_.max_width) - 1)
                                : line;
  // Spaces over what is left of a longer line before.
  std::string text = "\r" + shown;
  if (shown.size() < drawn_width_) text.append(drawn_width_ - shown.size(), ' ');
  sink_(text);
  drawn_width_ = shown.size();
}

void ProgressBar::update(double fraction_done, std::string_view status,
                         std::optional<double> limit_fraction) {
  if (finished_) return;
  const double now_s = wall_clock_();
  if (!start_s_) start_s_ = now_s;
  const double period_s = config_.redraw_in_place ? config_.redraw_period_s : config_.line_period_s;
  if (last_output_s_ && now_s - *last_output_s_ < period_s) return;
  last_output_s_ = now_s;
  emit(formatProgressLine(label_, fraction_done, status, now_s - *start_s_,
                          config_.redraw_in_place ? config_.bar_width : 0, limit_fraction));
}

void ProgressBar::clear() {
  if (!config_.redraw_in_place || drawn_width_ == 0) return;
  std::string blank(drawn_width_ + 2, ' ');  // "\r", spaces over the line, "\r"
  blank.front() = blank.back() = '\r';
  sink_(blank);
  drawn_width_ = 0;
  last_output_s_.reset();
}

void ProgressBar::finish(std::string_view status) {
  if (finished_ || !start_s_) return;
  const double elapsed_s = wall_clock_() - *start_s_;
  std::string line = label_ + " done";
  if (!status.empty()) line += " | " + std::string(status);
  line += " | wall " + formatDuration(elapsed_s);
  emit(line);
  if (config_.redraw_in_place) sink_("\n");
  drawn_width_ = 0;
  finished_ = true;
}

}  // namespace hobos::mission
