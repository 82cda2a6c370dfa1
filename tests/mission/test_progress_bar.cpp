// The progress line of long commands, on a fake clock into a string: its text, its estimate of
// the time left, redrawing in place on a terminal and plain lines every 10 s elsewhere.

#include <gtest/gtest.h>

#include <string>

#include "hobos/mission/progress_bar.h"

namespace hobos::mission {
namespace {

struct FakeTerminal {
  double now_s = 100.0;  // any origin
  std::string text;
  ProgressBar bar(const std::string& label, bool tty) {
    ProgressBarConfig config;
    config.redraw_in_place = tty;
    config.bar_width = 10;
    return ProgressBar(
        label, config, [this](std::string_view t) { text += t; }, [this] { return now_s; });
  }
};

TEST(ProgressBar, EstimateIsTheRateSoFarAppliedToWhatIsLeft) {
  EXPECT_EQ(estimateSecondsLeft(0.25, 30.0), 90.0);
  EXPECT_EQ(estimateSecondsLeft(0.5, 61.0), 61.0);
  EXPECT_EQ(estimateSecondsLeft(1.0, 61.0), 0.0);
  EXPECT_FALSE(estimateSecondsLeft(0.0, 30.0));    // no rate yet
  EXPECT_FALSE(estimateSecondsLeft(0.005, 30.0));  // too little done to go by
  EXPECT_FALSE(estimateSecondsLeft(0.5, 0.2));     // too little time
  // Whichever ends the mission first: its time limit or its target.
  EXPECT_DOUBLE_EQ(missionFractionDone(90.0, 900.0, 0.45, 0.9), 0.5);
  EXPECT_DOUBLE_EQ(missionFractionDone(600.0, 900.0, 0.3, 0.9), 600.0 / 900.0);
  EXPECT_EQ(missionFractionDone(950.0, 900.0, 0.3, 0.9), 1.0);
  EXPECT_DOUBLE_EQ(missionFractionDone(10.0, 100.0, 0, 0), 0.1);  // no target: time alone
  EXPECT_EQ(missionFractionDone(-1.0, 0.0, 1.0, 0.0), 0.0);
}

TEST(ProgressBar, DurationsReadAsPeopleWriteThem) {
  EXPECT_EQ(formatDuration(0.4), "0 s");
  EXPECT_EQ(formatDuration(42.4), "42 s");
  EXPECT_EQ(formatDuration(59.6), "1:00");
  EXPECT_EQ(formatDuration(185.0), "3:05");
  EXPECT_EQ(formatDuration(3723.0), "1:02:03");
  EXPECT_EQ(formatDuration(-1.0), "?");
}

TEST(ProgressBar, LineShowsBarFiguresWallTimeAndTimeLeft) {
  EXPECT_EQ(formatProgressLine("exploring", 0.25, "sim 41.0 s | coverage 22.5% of 90%", 30.0, 8),
            "exploring [##......]  25% | sim 41.0 s | coverage 22.5% of 90% | wall 30 s | "
            "1:30 left");
  EXPECT_EQ(formatProgressLine("mapping", 0.0, "frame 0/120", 0.0, 0),
            "mapping   0% | frame 0/120 | wall 0 s | ? left");
  EXPECT_EQ(formatProgressLine("x", 1.7, "", 12.0, 4), "x [####] 100% | wall 12 s | 0 s left");
  // Four objects of five found in 4 minutes of a 600 s hunt's first 120 s: the bar shows 80%,
  // the time left is bounded by the time limit (4:00 * (1 - 0.2) / 0.2), not 1:00 from 80%.
  EXPECT_EQ(formatProgressLine("hunt", 0.8, "found 4/5", 240.0, 0, 0.2),
            "hunt  80% | found 4/5 | wall 4:00 | at most 16:00 left");
  EXPECT_EQ(formatProgressLine("hunt", 1.0, "found 5/5", 250.0, 0, 0.21),
            "hunt 100% | found 5/5 | wall 4:10 | 0 s left");  // the target: done
  EXPECT_EQ(formatProgressLine("hunt", 0.0, "found 0/5", 0.4, 0, 0.0),
            "hunt   0% | found 0/5 | wall 0 s | ? left");
}

TEST(ProgressBar, TerminalRedrawsInPlaceAndEndsTheLine) {
  FakeTerminal t;
  {
    ProgressBar bar = t.bar("hunt", true);
    bar.update(0.0, "found 0/2");
    EXPECT_EQ(t.text, "\rhunt [..........]   0% | found 0/2 | wall 0 s | ? left");
    t.now_s += 0.05;
    bar.update(0.1, "found 0/2");  // within the redraw period: not drawn
    EXPECT_EQ(t.text.find("  10%"), std::string::npos);
    t.now_s += 9.95;  // 10 s in, half done
    t.text.clear();
    bar.update(0.5, "found 1/2");
    const std::string half = "hunt [#####.....]  50% | found 1/2 | wall 10 s | 10 s left";
    EXPECT_EQ(t.text, "\r" + half);
    // Before other output: the line is blanked, and the next update draws it at once.
    t.text.clear();
    bar.clear();
    EXPECT_EQ(t.text, "\r" + std::string(half.size(), ' ') + "\r");
    t.text.clear();
    t.now_s += 0.01;
    bar.update(0.5, "1/2");
    const std::string shorter = "hunt [#####.....]  50% | 1/2 | wall 10 s | 10 s left";
    EXPECT_EQ(t.text, "\r" + shorter);
    // A shorter line than the one drawn covers the rest with spaces.
    t.text.clear();
    t.now_s += 20.0;
    bar.finish("all found");
    const std::string last = "hunt done | all found | wall 30 s";
    EXPECT_EQ(t.text, "\r" + last + std::string(shorter.size() - last.size(), ' ') + "\n");
    t.text.clear();
    bar.update(1.0, "late");  // after the end: nothing
  }
  EXPECT_EQ(t.text, "");
}

TEST(ProgressBar, ElsewherePlainLinesAtMostEveryTenSeconds) {
  FakeTerminal t;
  ProgressBar bar = t.bar("exploring", false);
  for (int second = 0; second <= 25; ++second) {
    bar.update(second / 50.0, "sim " + std::to_string(2 * second) + " s");
    t.now_s += 1.0;
  }
  bar.finish("stop coverage reached");
  EXPECT_EQ(t.text,
            "exploring   0% | sim 0 s | wall 0 s | ? left\n"
            "exploring  20% | sim 20 s | wall 10 s | 40 s left\n"
            "exploring  40% | sim 40 s | wall 20 s | 30 s left\n"
            "exploring done | stop coverage reached | wall 26 s\n");
  bar.clear();  // nothing to blank in a log
  EXPECT_EQ(t.text.back(), '\n');
}

TEST(ProgressBar, ABarTimesFromItsFirstUpdate) {
  // The hunt's bar is made with the first runs' and first updated when they end, 10 min on.
  FakeTerminal t;
  ProgressBar hunt = t.bar("hunt", false);
  t.now_s += 600.0;
  hunt.update(0.0, "sim 0 s");
  t.now_s += 10.0;
  hunt.update(0.4, "sim 240 s", 0.4);
  EXPECT_EQ(t.text,
            "hunt   0% | sim 0 s | wall 0 s | ? left\n"
            "hunt  40% | sim 240 s | wall 10 s | at most 15 s left\n");
}

TEST(ProgressBar, ABarNeverUpdatedWritesNothing) {
  FakeTerminal t;
  {
    ProgressBar bar = t.bar("first runs", true);
    bar.finish("");
  }
  EXPECT_EQ(t.text, "");
  // An open line on a terminal is ended when the bar goes.
  {
    ProgressBar bar = t.bar("mapping", true);
    bar.update(0.5, "");
  }
  EXPECT_EQ(t.text.back(), '\n');
}

TEST(ProgressBar, TerminalLinesAreCutToItsWidth) {
  double now_s = 0.0;
  std::string text;
  ProgressBarConfig config;
  config.max_width = 20;
  ProgressBar bar(
      "exploring", config, [&](std::string_view t) { text += t; }, [&] { return now_s; });
  bar.update(0.5, "sim 41.0 s | coverage 45.0% of 90%");
  EXPECT_EQ(text, "\rexploring [########");
}

}  // namespace
}  // namespace hobos::mission
