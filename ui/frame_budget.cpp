#include "ui/frame_budget.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <vector>

namespace corridor::ui {

namespace {

constexpr size_t kWindow = 8;  // pictures the medians run over

double median(const std::deque<double>& values) {
  std::vector<double> v(values.begin(), values.end());
  auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void pushRecent(std::deque<double>& q, double value) {
  q.push_back(value);
  if (q.size() > kWindow) q.pop_front();
}

}  // namespace

double halfScaleMse(const Image& picture, int rowStep) {
  const int w = picture.width, h = picture.height;
  if (w < 4 || h < 4 || picture.rgba.size() < size_t(w) * size_t(h) * 4) return -1;
  const int hw = w / 2, hh = h / 2;
  std::vector<float> half(size_t(hw) * size_t(hh) * 3);
  for (int y = 0; y < hh; ++y)
    for (int x = 0; x < hw; ++x)
      for (int c = 0; c < 3; ++c) {
        auto at = [&](int px, int py) {
          return float(picture.rgba[(size_t(py) * size_t(w) + size_t(px)) * 4 + size_t(c)]);
        };
        half[(size_t(y) * size_t(hw) + size_t(x)) * 3 + size_t(c)] =
            0.25f *
            (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1));
      }
  double sum = 0;
  uint64_t n = 0;
  const double kx = double(hw) / w, ky = double(hh) / h;
  for (int y = 0; y < h; y += std::max(1, rowStep)) {
    const double sv = (y + 0.5) * ky - 0.5;
    const int y0 = int(std::floor(sv));
    const double b = sv - y0;
    const int ya = std::clamp(y0, 0, hh - 1), yb = std::clamp(y0 + 1, 0, hh - 1);
    for (int x = 0; x < w; ++x) {
      const double su = (x + 0.5) * kx - 0.5;
      const int x0 = int(std::floor(su));
      const double a = su - x0;
      const int xa = std::clamp(x0, 0, hw - 1), xb = std::clamp(x0 + 1, 0, hw - 1);
      for (int c = 0; c < 3; ++c) {
        auto at = [&](int px, int py) {
          return double(half[(size_t(py) * size_t(hw) + size_t(px)) * 3 + size_t(c)]);
        };
        const double v =
            (1 - b) * ((1 - a) * at(xa, ya) + a * at(xb, ya)) + b * ((1 - a) * at(xa, yb) + a * at(xb, yb));
        const double e = v - double(picture.rgba[(size_t(y) * size_t(w) + size_t(x)) * 4 + size_t(c)]);
        sum += e * e;
      }
      ++n;
    }
  }
  return n ? sum / (3.0 * double(n)) : -1;
}

bool parseFlightMethods(const std::string& text, std::vector<FlightMethod>& methods) {
  std::vector<FlightMethod> out;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string name = text.substr(at, comma - at);
    FlightMethod m;
    if (name == "full")
      m = FlightMethod::Full;
    else if (name == "refined")
      m = FlightMethod::Refined;
    else if (name == "reprojected")
      m = FlightMethod::Reprojected;
    else
      return false;
    if (std::find(out.begin(), out.end(), m) != out.end()) return false;
    out.push_back(m);
    at = comma + 1;
  }
  if (out.empty()) return false;
  methods = out;
  return true;
}

const char* toString(FlightMethod method) {
  switch (method) {
    case FlightMethod::Full:
      return "full";
    case FlightMethod::Refined:
      return "refined";
    case FlightMethod::Reprojected:
      return "reprojected";
  }
  return "full";
}

FrameBudget::FrameBudget(Clock clock) : clock_(std::move(clock)) {
  if (!clock_)
    clock_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
}

double FrameBudget::wantedScale(const MethodModel& m) const {
  // Solve a + b s^2 = 1 / (target * headroom) for s with the medians of the recent pictures.
  double budgetS = 1.0 / (std::max(1e-3, settings.targetPicturesPerS) * std::max(1.0, settings.headroom));
  double a = overheadS_.empty() ? 0.0 : median(overheadS_);
  double b = median(m.areaCostS);
  double wanted = b > 0 ? std::sqrt(std::max(0.0, budgetS - a) / b) : settings.maxScale;
  return std::clamp(wanted, settings.minScale, settings.maxScale);
}

double FrameBudget::predictedMse(FlightMethod method) const {
  const MethodModel& m = model(method);
  if (!m.haveModel) return -1;
  const double s = std::clamp(m.scale, settings.minScale, settings.maxScale);
  const double k = upscaleK_.empty() ? 0.0 : median(upscaleK_);
  const double own = method == FlightMethod::Full ? 0.0 : (m.mse.empty() ? -1.0 : median(m.mse));
  if (own < 0) return -1;
  return k * (1.0 / s - 1.0) + own;
}

FlightChoice FrameBudget::choice() const {
  const std::vector<FlightMethod> methods =
      settings.methods.empty() ? std::vector<FlightMethod>{FlightMethod::Full} : settings.methods;
  auto scaleOf = [&](FlightMethod method) {
    const MethodModel& m = model(method);
    // Before any measurement: a quarter of the still's size, so the first picture comes quickly.
    double start = m.haveModel ? m.scale : 0.25 * settings.maxScale;
    return std::clamp(start, settings.minScale, settings.maxScale);
  };
  if (methods.size() == 1) return {scaleOf(methods[0]), methods[0]};
  // A method not measured yet, or not for a while, is shown once.
  for (FlightMethod method : methods) {
    const MethodModel& m = model(method);
    if (predictedMse(method) < 0 ||
        pictures_ - m.lastPicture > long(std::max(1, settings.exploreEvery)) * long(methods.size()))
      return {scaleOf(method), method};
  }
  FlightMethod best = methods[0];
  for (FlightMethod method : methods)
    if (predictedMse(method) < predictedMse(best)) best = method;
  return {scaleOf(best), best};
}

void FrameBudget::notePicture(const FlightMeasure& picture) {
  double now = clock_();
  double renderS = std::max(0.0, picture.renderMs) / 1000.0;
  double area = std::max(1e-6, picture.scale * picture.scale);
  MethodModel& noted = model(picture.method);
  pushRecent(noted.areaCostS, renderS / area);
  if (picture.method != FlightMethod::Full && picture.methodMse >= 0)
    pushRecent(noted.mse, picture.methodMse);
  if (picture.halfScaleMse >= 0) pushRecent(upscaleK_, picture.scale * picture.halfScaleMse);
  noted.lastPicture = pictures_++;
  if (lastPictureS_) {
    double interval = std::max(0.0, now - *lastPictureS_);
    pushRecent(intervalS_, interval);
    pushRecent(overheadS_, std::max(0.0, interval - renderS));
  }
  lastPictureS_ = now;
  // Every measured method moves half way (geometrically) toward its solution each picture: fast, but a
  // single slow frame does not halve the resolution.
  for (MethodModel& m : models_) {
    if (m.areaCostS.empty()) continue;
    const double wanted = wantedScale(m);
    m.scale =
        m.haveModel ? std::sqrt(std::clamp(m.scale, settings.minScale, settings.maxScale) * wanted) : wanted;
    m.haveModel = true;
  }
}

double FrameBudget::picturesPerS() const {
  if (intervalS_.empty()) return 0.0;
  double sum = std::accumulate(intervalS_.begin(), intervalS_.end(), 0.0);
  return sum > 0 ? double(intervalS_.size()) / sum : 0.0;
}

}  // namespace corridor::ui
