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

FrameBudget::FrameBudget(Clock clock) : clock_(std::move(clock)) {
  if (!clock_)
    clock_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
}

double FrameBudget::scale() const {
  // Before any measurement: a quarter of the still's size, so the first picture comes quickly.
  double start = haveModel_ ? scale_ : 0.25 * settings.maxScale;
  return std::clamp(start, settings.minScale, settings.maxScale);
}

void FrameBudget::notePicture(double scale, double renderMs) {
  double now = clock_();
  double renderS = std::max(0.0, renderMs) / 1000.0;
  double area = std::max(1e-6, scale * scale);
  pushRecent(areaCostS_, renderS / area);
  if (lastPictureS_) {
    double interval = std::max(0.0, now - *lastPictureS_);
    pushRecent(intervalS_, interval);
    pushRecent(overheadS_, std::max(0.0, interval - renderS));
  }
  lastPictureS_ = now;

  // Solve a + b s^2 = 1 / (target * headroom) for s with the medians of the recent pictures.
  double budgetS = 1.0 / (std::max(1e-3, settings.targetPicturesPerS) * std::max(1.0, settings.headroom));
  double a = overheadS_.empty() ? 0.0 : median(overheadS_);
  double b = median(areaCostS_);
  double wanted = b > 0 ? std::sqrt(std::max(0.0, budgetS - a) / b) : settings.maxScale;
  wanted = std::clamp(wanted, settings.minScale, settings.maxScale);
  // Move half way (geometrically) toward the solution each picture: fast, but a single slow frame does
  // not halve the resolution.
  scale_ = haveModel_ ? std::sqrt(std::clamp(scale_, settings.minScale, settings.maxScale) * wanted) : wanted;
  haveModel_ = true;
}

double FrameBudget::picturesPerS() const {
  if (intervalS_.empty()) return 0.0;
  double sum = std::accumulate(intervalS_.begin(), intervalS_.end(), 0.0);
  return sum > 0 ? double(intervalS_.size()) / sum : 0.0;
}

}  // namespace corridor::ui
