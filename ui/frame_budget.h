#pragma once
// The frame budget: while the camera moves, the viewer renders each new picture at a reduced scale of
// the window (a fraction of its width and height) chosen so that new pictures keep arriving at a target
// rate. The cost model is measured, not assumed: a picture at scale s costs about a + b * s^2 seconds
// from one picture to the next, where b (render time per unit area) comes from the renderer's own
// timing of recent frames and a (everything else: waiting for the UI loop, the upload) from the
// intervals between pictures on the clock. Time comes from an injectable clock, so tests are exact.
#include <deque>
#include <functional>
#include <optional>

namespace corridor::ui {

struct FrameBudgetSettings {
  double targetPicturesPerS = 30;  // new pictures per second while moving
  double minScale = 0.125;         // never render moving frames smaller than this share of the window
  double maxScale = 1.0;           // nor larger than this (the still's scale)
  // Plan for this much more than the target, so noise in the measured costs does not drop below it.
  double headroom = 1.1;
};

class FrameBudget {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  // clock defaults to std::chrono::steady_clock.
  explicit FrameBudget(Clock clock = {});

  FrameBudgetSettings settings;

  // Scale for the next moving frame, in [minScale, maxScale]; starts at a quarter of the maximum.
  double scale() const;
  // A new moving picture reached the screen now (clock): rendered at `scale` in renderMs. Updates the
  // cost model and the next scale.
  void notePicture(double scale, double renderMs);
  // The camera stopped: the next picture's interval does not follow a flight picture, so it is not
  // measured (the model itself is kept for the next flight).
  void noteStopped() { lastPictureS_.reset(); }
  // New pictures per second over the recent flight intervals (0 before two pictures).
  double picturesPerS() const;

 private:
  Clock clock_;
  double scale_ = 0.5;
  bool haveModel_ = false;
  std::optional<double> lastPictureS_;
  std::deque<double> areaCostS_;  // render seconds per unit scale^2, recent pictures
  std::deque<double> overheadS_;  // interval minus render time, recent pictures
  std::deque<double> intervalS_;  // recent intervals between pictures
};

}  // namespace corridor::ui
