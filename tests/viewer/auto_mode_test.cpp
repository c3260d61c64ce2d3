// Auto mode's timing on an injected clock: preview while changes keep coming, exact once still.
#include "ui/auto_mode.h"

#include <gtest/gtest.h>

namespace corridor::ui {
namespace {

TEST(AutoMode, PreviewWhileMovingExactAfterTheDelay) {
  AutoModeSwitch s;
  EXPECT_DOUBLE_EQ(s.delayS, 0.020);  // the viewer's default (ViewerConfig and view --delay-ms take it)
  double t = 10.0;
  for (int frame = 0; frame < 30; ++frame, t += 1.0 / 60) {
    s.noteChange(t);
    EXPECT_EQ(s.modeFor(ViewMode::Auto, t), RenderMode::Preview);
  }
  double stopped = t - 1.0 / 60;
  EXPECT_EQ(s.modeFor(ViewMode::Auto, stopped + 0.0199), RenderMode::Preview);
  EXPECT_EQ(s.modeFor(ViewMode::Auto, stopped + 0.0201), RenderMode::Exact);
  s.noteChange(stopped + 0.5);  // moving again
  EXPECT_EQ(s.modeFor(ViewMode::Auto, stopped + 0.5), RenderMode::Preview);
}

TEST(AutoMode, DelayIsAdjustableAndFixedModesIgnoreMotion) {
  AutoModeSwitch s;
  s.delayS = 0.5;
  s.noteChange(1.0);
  EXPECT_EQ(s.modeFor(ViewMode::Auto, 1.4), RenderMode::Preview);
  EXPECT_EQ(s.modeFor(ViewMode::Auto, 1.5), RenderMode::Exact);
  EXPECT_EQ(s.modeFor(ViewMode::Preview, 9.0), RenderMode::Preview);
  EXPECT_EQ(s.modeFor(ViewMode::Exact, 1.0), RenderMode::Exact);
  EXPECT_EQ(s.modeFor(ViewMode::Basic, 1.0), RenderMode::Basic);
  EXPECT_EQ(AutoModeSwitch::stillMode(ViewMode::Auto), RenderMode::Exact);
  EXPECT_EQ(AutoModeSwitch::stillMode(ViewMode::Preview), RenderMode::Preview);
  EXPECT_EQ(AutoModeSwitch::stillMode(ViewMode::Basic), RenderMode::Basic);
}

// When nothing can move the camera without a new event (the autopilot paused, nothing held), the still
// is due at once; while a motion may go on, the delay bridges the gaps between its events.
TEST(AutoMode, NoDelayOnceNoMotionIsPossible) {
  AutoModeSwitch s;
  s.delayS = 0.5;
  s.noteChange(1.0);
  EXPECT_EQ(s.modeFor(ViewMode::Auto, 1.01), RenderMode::Preview);
  s.setMotionPossible(false);
  EXPECT_TRUE(s.stillEnough(1.0));
  EXPECT_EQ(s.modeFor(ViewMode::Auto, 1.0), RenderMode::Exact);
  s.setMotionPossible(true);  // a key went down: the delay counts again from the last change
  EXPECT_EQ(s.modeFor(ViewMode::Auto, 1.01), RenderMode::Preview);
  EXPECT_EQ(s.modeFor(ViewMode::Auto, 1.5), RenderMode::Exact);
}

// The one table of mode names: in ViewMode's order (the panel's list is indexed by it), each word
// naming its own mode and no other, the labels as the panel shows them.
TEST(AutoMode, ModeTableNamesEveryModeOnceInOrder) {
  int index = 0;
  for (const ViewModeName& m : kViewModes) {
    EXPECT_EQ(int(m.mode), index++);
    EXPECT_EQ(viewModeNamed(m.word), m.mode) << m.word;
    EXPECT_STREQ(wordOf(m.mode), m.word);
    EXPECT_STREQ(toString(m.mode), m.label);
  }
  EXPECT_EQ(index, 4);
  EXPECT_STREQ(wordOf(ViewMode::Basic), "basic");
  EXPECT_STREQ(toString(ViewMode::Exact), "Exact");
  EXPECT_FALSE(viewModeNamed("Exact"));  // the label is not a word
  EXPECT_FALSE(viewModeNamed(""));
}

}  // namespace
}  // namespace corridor::ui
