#pragma once
// The frame budget: while the camera moves, the viewer renders each new picture at a reduced scale of
// the window (a fraction of its width and height) chosen so that new pictures keep arriving at a target
// rate. The cost model is measured, not assumed: a picture at scale s costs about a + b * s^2 seconds
// from one picture to the next, where b (render time per unit area) comes from the renderer's own
// timing of recent frames and a (everything else: waiting for the UI loop, the upload) from the
// intervals between pictures on the clock. Time comes from an injectable clock, so tests are exact.
//
// With more than one flight method (settings.methods: cast in full, refined, reprojected), each method
// has its own measured b, and the budget picks the method whose picture, at the scale its cost allows,
// has the least predicted error against the full-size still, by measured error per millisecond:
//   predicted MSE(method) = kUp * (1 / s_method - 1) + methodMse
// where s_method solves a + b_method s^2 = the budget, methodMse is the method's own error measured on
// its recent pictures (FlightMeasure::methodMse: refinement's checked tiles, reprojection's refreshed
// pixels; 0 for full casting) and kUp the measured cost of upscaling, from each picture against itself
// at half its scale (FlightMeasure::halfScaleMse: the error of halving s is kUp / s). A method not
// shown for exploreEvery pictures per method is chosen once, so its measurements stay current.
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "renderer/image.h"

namespace corridor::ui {

enum class FlightMethod { Full, Refined, Reprojected };
const char* toString(FlightMethod method);
// "full,refined,reprojected" (any non-empty subset, in the order given); false on anything else.
bool parseFlightMethods(const std::string& text, std::vector<FlightMethod>& methods);

struct FrameBudgetSettings {
  double targetPicturesPerS = 30;  // new pictures per second while moving
  double minScale = 0.125;         // never render moving frames smaller than this share of the window
  double maxScale = 1.0;           // nor larger than this (the still's scale)
  // Plan for this much more than the target, so noise in the measured costs does not drop below it.
  double headroom = 1.1;
  // The methods the budget chooses among (the first is tried first); one: always that one.
  std::vector<FlightMethod> methods{FlightMethod::Full};
  int exploreEvery = 12;
  int refineThreshold = 16;  // FlightMethod::Refined's colour threshold
  int reuseMaxAge = 4;       // FlightMethod::Reprojected's age bound (renderer/reprojection.h)
};

struct FlightChoice {
  double scale = 0.25;
  FlightMethod method = FlightMethod::Full;
};

// One flight picture on screen: how it was made and what it cost, and its measured errors (per RGB
// channel, 0..255 levels squared, averaged over the picture's pixels; < 0: not measured).
struct FlightMeasure {
  FlightMethod method = FlightMethod::Full;
  double scale = 1.0;
  double renderMs = 0;
  double methodMse = -1;     // the method's own error against casting the picture in full
  double halfScaleMse = -1;  // the picture against itself halved and upsampled again
};

// FlightMeasure::halfScaleMse of a picture: the mean squared RGB error (levels^2 per channel) of the
// picture against itself box-filtered to half its width and height and upsampled bilinearly again (texel
// centres, clamped), over every rowStep-th row. -1 for pictures under 4 x 4.
double halfScaleMse(const Image& picture, int rowStep = 4);

class FrameBudget {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  // clock defaults to std::chrono::steady_clock.
  explicit FrameBudget(Clock clock = {});

  FrameBudgetSettings settings;

  // Method and scale for the next moving frame (scale in [minScale, maxScale]; a quarter of the maximum
  // before any measurement).
  FlightChoice choice() const;
  double scale() const { return choice().scale; }
  // A new moving picture reached the screen now (clock). Updates the cost and error models and the
  // next choice.
  void notePicture(const FlightMeasure& picture);
  void notePicture(double scale, double renderMs) {
    notePicture(FlightMeasure{FlightMethod::Full, scale, renderMs});
  }
  // The camera stopped: the next picture's interval does not follow a flight picture, so it is not
  // measured (the model itself is kept for the next flight).
  void noteStopped() { lastPictureS_.reset(); }
  // New pictures per second over the recent flight intervals (0 before two pictures).
  double picturesPerS() const;
  // The predicted error of a method at the scale its cost allows now (levels^2; < 0: not yet measured).
  double predictedMse(FlightMethod method) const;

 private:
  struct MethodModel {
    bool haveModel = false;
    double scale = 0.5;
    std::deque<double> areaCostS;  // render seconds per unit scale^2, recent pictures
    std::deque<double> mse;        // methodMse of recent pictures
    long lastPicture = -1;         // index of its last picture
  };
  MethodModel& model(FlightMethod m) { return models_[size_t(m)]; }
  const MethodModel& model(FlightMethod m) const { return models_[size_t(m)]; }
  double wantedScale(const MethodModel& m) const;
  Clock clock_;
  MethodModel models_[3];
  long pictures_ = 0;
  std::optional<double> lastPictureS_;
  std::deque<double> overheadS_;  // interval minus render time, recent pictures
  std::deque<double> intervalS_;  // recent intervals between pictures
  std::deque<double> upscaleK_;   // scale * halfScaleMse, recent pictures
};

}  // namespace corridor::ui
