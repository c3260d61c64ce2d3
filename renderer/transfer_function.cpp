#include "renderer/transfer_function.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace corridor {

TransferFunction::TransferFunction(std::vector<ControlPoint> points) : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("transfer function needs at least one control point");
  for (const ControlPoint& p : points_) {
    const double values[] = {p.hu, p.opacity, p.r, p.g, p.b};
    for (double v : values)
      if (!std::isfinite(v)) throw std::invalid_argument("transfer function value is not finite");
    if (p.opacity < 0 || p.opacity > 1) throw std::invalid_argument("opacity must lie in [0, 1]");
    if (p.r < 0 || p.r > 1 || p.g < 0 || p.g > 1 || p.b < 0 || p.b > 1)
      throw std::invalid_argument("colour components must lie in [0, 1]");
    if (p.hu < -32768 || p.hu > 32767) throw std::invalid_argument("HU must lie in the int16 range");
  }
  std::stable_sort(points_.begin(), points_.end(),
                   [](const ControlPoint& a, const ControlPoint& b) { return a.hu < b.hu; });
}

TransferFunction TransferFunction::colonoscopyPreset() {
  // Air (-1000 HU) is clear; opacity ramps up across the air/mucosa partial-volume band so that a few
  // samples share the surface (a ramp that saturates within one step shows wood-grain rings).
  return TransferFunction({{-1024, 0.0, 0.0, 0.0, 0.0},
                           {-800, 0.0, 0.78, 0.42, 0.36},
                           {-500, 0.45, 0.86, 0.52, 0.45},
                           {-200, 0.85, 0.92, 0.62, 0.54},
                           {100, 1.0, 0.95, 0.72, 0.62},
                           {400, 1.0, 1.00, 0.95, 0.88}});
}

TransferFunction TransferFunction::presetNamed(const std::string& name) {
  return name == "bronchus" ? bronchoscopyPreset() : colonoscopyPreset();
}

TransferFunction TransferFunction::bronchoscopyPreset() {
  return TransferFunction({{-1024, 0.0, 0.0, 0.0, 0.0},
                           {-850, 0.0, 0.85, 0.55, 0.50},
                           {-600, 0.45, 0.90, 0.62, 0.57},
                           {-300, 0.85, 0.92, 0.68, 0.62},
                           {100, 1.0, 0.95, 0.80, 0.75},
                           {400, 1.0, 1.00, 0.97, 0.92}});
}

TransferFunction TransferFunction::shifted(double shiftHu) const {
  std::vector<ControlPoint> moved = points_;
  for (ControlPoint& p : moved) p.hu = std::clamp(p.hu + shiftHu, -32768.0, 32767.0);
  return TransferFunction(std::move(moved));
}

namespace {
// Index of the segment [i, i+1] containing hu, and the weight of point i+1.
template <class Get>
double interpolate(const std::vector<ControlPoint>& pts, double hu, Get get) {
  if (hu <= pts.front().hu) return get(pts.front());
  if (hu >= pts.back().hu) return get(pts.back());
  auto it =
      std::upper_bound(pts.begin(), pts.end(), hu, [](double v, const ControlPoint& p) { return v < p.hu; });
  const ControlPoint& b = *it;
  const ControlPoint& a = *(it - 1);
  double w = (b.hu > a.hu) ? (hu - a.hu) / (b.hu - a.hu) : 1.0;
  return get(a) + w * (get(b) - get(a));
}
}  // namespace

double TransferFunction::opacityAt(double hu) const {
  if (points_.empty()) return 0;
  return interpolate(points_, hu, [](const ControlPoint& p) { return p.opacity; });
}

std::array<double, 3> TransferFunction::colourAt(double hu) const {
  if (points_.empty()) return {0, 0, 0};
  return {interpolate(points_, hu, [](const ControlPoint& p) { return p.r; }),
          interpolate(points_, hu, [](const ControlPoint& p) { return p.g; }),
          interpolate(points_, hu, [](const ControlPoint& p) { return p.b; })};
}

uint64_t TransferFunction::opacityHash() const {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the (HU, opacity) pairs
  auto mix = [&h](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (const ControlPoint& p : points_) {
    mix(p.hu);
    mix(p.opacity);
  }
  return h;
}

namespace {

// Opacity is capped just below 1 so that its extinction -ln(1 - opacity) stays finite: a segment
// through the cap over 0.35 mm is 0.99 opaque.
constexpr double kMaxOpacity = 1.0 - 1e-6;

// The transfer function as the segment table integrates it: extinction -ln(1 - opacity) per mm and
// colour sampled at whole HU over [lo, hi], linear in between and constant outside.
class SampledFunction {
 public:
  SampledFunction(const TransferFunction& tf, int lo, int hi) : lo_(lo) {
    for (int h = lo; h <= hi; ++h) {
      extinction_.push_back(-std::log1p(-std::min(tf.opacityAt(h), kMaxOpacity)));
      colour_.push_back(tf.colourAt(h));
    }
    depth_.assign(extinction_.size(), 0.0);
    emission_.assign(extinction_.size(), {0, 0, 0});
    for (size_t j = 1; j < depth_.size(); ++j) {
      depth_[j] = depth_[j - 1] + 0.5 * (extinction_[j - 1] + extinction_[j]);
      for (int k = 0; k < 3; ++k) emission_[j][k] = emission_[j - 1][k] + emissionWithin(j - 1, k, 1.0);
    }
  }
  // Extinction (1/mm) at HU h.
  double extinction(double h) const {
    size_t j;
    const double t = locate(h, j);
    return extinction_[j] + t * (extinction_[j + 1] - extinction_[j]);
  }
  std::array<double, 3> colour(double h) const {
    size_t j;
    const double t = locate(h, j);
    std::array<double, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = colour_[j][k] + t * (colour_[j + 1][k] - colour_[j][k]);
    return c;
  }
  // Integral of colour times extinction over HU from lo to h, per channel (exact, as depth).
  std::array<double, 3> emission(double h) const {
    const double x = h - lo_;
    const double last = double(extinction_.size() - 1);
    std::array<double, 3> e;
    for (int k = 0; k < 3; ++k) {
      if (x <= 0)
        e[k] = x * extinction_.front() * colour_.front()[k];
      else if (x >= last)
        e[k] = emission_.back()[k] + (x - last) * extinction_.back() * colour_.back()[k];
      else {
        size_t j;
        const double t = locate(h, j);
        e[k] = emission_[j][k] + emissionWithin(j, k, t);
      }
    }
    return e;
  }
  // Integral of the extinction over HU from lo to h (exact for the piecewise-linear extinction; HU
  // below lo and above hi count at the end values).
  double depth(double h) const {
    const double x = h - lo_;
    const double last = double(extinction_.size() - 1);
    if (x <= 0) return x * extinction_.front();
    if (x >= last) return depth_.back() + (x - last) * extinction_.back();
    size_t j;
    const double t = locate(h, j);
    return depth_[j] + t * extinction_[j] + 0.5 * t * t * (extinction_[j + 1] - extinction_[j]);
  }

 private:
  // Interval [j, j + 1] (whole HU from lo) holding h, clamped to the samples, and the weight of j + 1.
  double locate(double h, size_t& j) const {
    const size_t n = extinction_.size();
    const double x = std::clamp(h - lo_, 0.0, double(n - 1));
    j = std::min(size_t(x), n - 2);
    return x - double(j);
  }
  // Integral over [j, j + t] of the product of the linear colour channel k and linear extinction.
  double emissionWithin(size_t j, int k, double t) const {
    const double c0 = colour_[j][k], dc = colour_[j + 1][k] - c0;
    const double e0 = extinction_[j], de = extinction_[j + 1] - e0;
    return c0 * e0 * t + 0.5 * (c0 * de + e0 * dc) * t * t + dc * de * t * t * t / 3.0;
  }
  int lo_;
  std::vector<double> extinction_, depth_;       // depth_[j]: integral from lo to lo + j
  std::vector<std::array<double, 3>> emission_;  // emission_[j]: colour-weighted integral to lo + j
  std::vector<std::array<double, 3>> colour_;
};

TransferLut::Entry clampedEntry(double opacity, const std::array<double, 3>& weighted) {
  opacity = std::clamp(opacity, 0.0, 1.0);
  auto channel = [opacity](double v) { return float(std::clamp(v, 0.0, opacity)); };
  return {float(opacity), channel(weighted[0]), channel(weighted[1]), channel(weighted[2])};
}

// The reference integral: front-to-back compositing of `pieces` equal pieces of a segment of stepMm
// whose value runs linearly from front to back, each at its midpoint's extinction and colour.
TransferLut::Entry integrateByPieces(const SampledFunction& f, double front, double back, double stepMm,
                                     int pieces) {
  const double piece = stepMm / pieces;
  double transmittance = 1.0;
  std::array<double, 3> sum{0, 0, 0};
  for (int m = 0; m < pieces; ++m) {
    const double h = front + (back - front) * ((m + 0.5) / pieces);
    const double alpha = -std::expm1(-f.extinction(h) * piece);
    const std::array<double, 3> c = f.colour(h);
    for (int k = 0; k < 3; ++k) sum[k] += transmittance * alpha * c[k];
    transmittance *= 1.0 - alpha;
  }
  return clampedEntry(1.0 - transmittance, sum);
}

// The table's integral: the transmittance at the ends of `pieces` equal pieces exactly (from the
// extinction's integral, so the opacity is exact whatever the pieces), each piece's drop in
// transmittance weighting the colour and the position at its midpoint. centre: the centroid of the
// contribution along the segment (0 front, 1 back), 0.5 when there is none.
TransferLut::Entry integrateByTransmittance(const SampledFunction& f, double front, double back,
                                            double stepMm, int pieces, float& centre) {
  // Optical depth from the front to value s: stepMm * (depth(s) - depth(front)) / (back - front), or
  // the constant extinction times the distance when back == front; never negative.
  const double constant = f.extinction(front) * stepMm;
  const double perHu = back == front ? 0.0 : stepMm / (back - front), start = f.depth(front);
  auto opticalDepth = [&](double u) {
    return back == front ? constant * u : perHu * (f.depth(front + (back - front) * u) - start);
  };
  std::array<double, 3> sum{0, 0, 0};
  double before = 1.0, moment = 0.0;
  double d0 = f.depth(front);
  std::array<double, 3> e0 = f.emission(front);
  for (int m = 1; m <= pieces; ++m) {
    const double after = std::exp(-opticalDepth(double(m) / pieces));
    const double mid = (m - 0.5) / pieces;
    // The piece's colour: its extinction-weighted mean, so a window narrower than a piece keeps its own.
    const double h1 = front + (back - front) * (double(m) / pieces), d1 = f.depth(h1);
    const std::array<double, 3> e1 = f.emission(h1);
    std::array<double, 3> c = f.colour(front + (back - front) * mid);
    if (std::fabs(d1 - d0) > 1e-12)
      for (int k = 0; k < 3; ++k) c[k] = (e1[k] - e0[k]) / (d1 - d0);
    for (int k = 0; k < 3; ++k) sum[k] += (before - after) * c[k];
    moment += (before - after) * mid;
    before = after;
    d0 = d1, e0 = e1;
  }
  const double alpha = -std::expm1(-opticalDepth(1.0));
  const double drop = 1.0 - before;
  centre = drop > 0 ? float(std::clamp(moment / drop, 0.0, 1.0)) : 0.5f;
  return clampedEntry(alpha, sum);
}

// Pieces per table entry: at least 16, and one per 16 HU the segment spans (they place the colour and
// the centroid; the opacity does not depend on them). Within 1e-3 of a 20000-piece reference for the
// presets and for windows a few HU wide (segment_table_test).
int tablePieces(double front, double back) {
  return std::max(16, int(std::ceil(std::fabs(back - front) / 16.0)));
}

}  // namespace

TransferLut::Entry TransferLut::integrateSegment(const TransferFunction& tf, double front, double back,
                                                 double stepMm, int substeps) {
  const int lo = int(std::floor(std::min(front, back))), hi = int(std::ceil(std::max(front, back))) + 1;
  return integrateByPieces(SampledFunction(tf, lo, hi), front, back, stepMm, substeps);
}

namespace {
// The nodes the kernels' bilinear lookup (segmentNode and segmentSample in ray_kernels.h) reads for
// value v with a weight that matters, by the same float operations: nodes i and i + 1, only i when the
// weight of i + 1 is exactly 0 (a + 0 * (b - a) is a), only i + 1 when it is exactly 1 (a + (0 - a) is
// 0, so a zero i + 1 makes the result zero whatever i holds). Both grow with v.
struct ReadNodes {
  int low, high;
};
ReadNodes readNodes(const TransferLut& lut, float v) {
  const float x = std::min(std::max(v, lut.segmentLoHu), lut.segmentHiHu);
  const float u = (x - lut.segmentLoHu) * lut.segmentNodesPerHu;
  const int i = std::min(int(u), TransferLut::kSegmentNodes - 2);
  const float f = u - float(i);
  return {f == 1.f ? i + 1 : i, f == 0.f ? i : i + 1};
}

// TransferLut::spaceRanges and segmentClearBelowHu from the built tables, and their share of the
// transparent-set hash.
void placeSpaceRanges(TransferLut& lut) {
  using Entry = TransferLut::Entry;
  constexpr int kOffset = TransferLut::kOffset, kLastHu = 32767;  // voxels are int16
  constexpr int n = TransferLut::kSegmentNodes;
  auto zero = [&lut](int a, int b) {
    const Entry& e = lut.segments[size_t(a) * n + size_t(b)];
    return e.alpha == 0.f && e.red == 0.f && e.green == 0.f && e.blue == 0.f;
  };
  // Maximal node intervals [p, q] whose every pair (front, back) is all zero, left to right.
  std::vector<int> intervalOf(n, -1);
  int intervals = 0;
  for (int p = 0; p < n;) {
    if (!zero(p, p)) {
      ++p;
      continue;
    }
    int q = p;
    for (;;) {
      const int next = q + 1;
      if (next >= n) break;
      bool square = true;
      for (int i = p; i <= next && square; ++i) square = zero(i, next) && zero(next, i);
      if (!square) break;
      q = next;
    }
    for (int i = p; i <= q; ++i) intervalOf[size_t(i)] = intervals;
    ++intervals;
    p = q + 1;
  }
  // A value lies in interval r when the nodes it reads do; they only grow with the value, so every
  // value between two such whole HU of one interval lies in it too. Runs of
  // consecutive whole HU in one interval, with zero per-value alpha, are the space ranges.
  std::vector<std::pair<int, int>>& ranges = lut.spaceRanges;
  ranges.clear();
  int runInterval = -1;
  for (int h = -kOffset; h <= kLastHu; ++h) {
    const ReadNodes nodes = readNodes(lut, float(h));
    const int r = intervalOf[size_t(nodes.low)];
    const bool inside =
        r >= 0 && intervalOf[size_t(nodes.high)] == r && !(lut.entries[size_t(h + kOffset)].alpha > 0.f);
    const int here = inside ? r : -1;
    if (here >= 0 && here == runInterval)
      ranges.back().second = h;
    else if (here >= 0)
      ranges.emplace_back(h, h);
    runInterval = here;
  }
  for (const auto& [first, last] : ranges) {
    lut.transparentSetHash = (lut.transparentSetHash ^ uint64_t(uint32_t(first))) * 1099511628211ull;
    lut.transparentSetHash = (lut.transparentSetHash ^ uint64_t(uint32_t(last))) * 1099511628211ull;
  }
  // When the lowest values (clamped to node 0) read nodes of one interval, every value up to the last
  // whole HU whose nodes lie in it reads only its zero nodes.
  lut.segmentClearBelowHu = -std::numeric_limits<float>::infinity();
  const int first = intervalOf[0];
  if (first >= 0 && intervalOf[size_t(readNodes(lut, float(-kOffset)).high)] == first) {
    int last = -kOffset;
    while (last < kLastHu) {
      const ReadNodes nodes = readNodes(lut, float(last + 1));
      if (intervalOf[size_t(nodes.low)] != first || intervalOf[size_t(nodes.high)] != first) break;
      ++last;
    }
    if (last < kLastHu)  // a table of zeros throughout has nothing to skip lookups for
      lut.segmentClearBelowHu = std::nextafter(float(last), std::numeric_limits<float>::infinity());
  }
}

}  // namespace

void TransferLut::build(const TransferFunction& tf, double stepMm, int threads) {
  builtStepMm = stepMm;
  entries.assign(kSize, Entry{});
  nonZeroPrefix.assign(kSize + 1, 0);
  transparentSetHash = 1469598103934665603ull;
  transparentRuns = 0;
  for (int i = 0; i < kSize; ++i) {
    double hu = double(std::min(i - kOffset, 32767));
    double op = tf.opacityAt(hu);
    // Opacity is defined per mm; -expm1(s*log1p(-op)) = 1-(1-op)^s stays accurate for tiny steps.
    double a = op >= 1.0 ? 1.0 : -std::expm1(stepMm * std::log1p(-op));
    auto c = tf.colourAt(hu);
    entries[i] = Entry{float(std::clamp(a, 0.0, 1.0)), float(c[0]), float(c[1]), float(c[2])};
    const bool visible = entries[i].alpha > 0.f;
    nonZeroPrefix[i + 1] = nonZeroPrefix[i] + (visible ? 1u : 0u);
    transparentSetHash = (transparentSetHash ^ (visible ? 1u : 0u)) * 1099511628211ull;  // FNV-1a
    if (!visible && (i == 0 || entries[i - 1].alpha > 0.f)) ++transparentRuns;
  }

  // The span outside which the function is constant: leading and trailing equal control points dropped.
  const std::vector<ControlPoint>& pts = tf.points();
  auto same = [](const ControlPoint& a, const ControlPoint& b) {
    return a.opacity == b.opacity && a.r == b.r && a.g == b.g && a.b == b.b;
  };
  size_t first = 0, last = pts.empty() ? 0 : pts.size() - 1;
  while (first < last && same(pts[first], pts[first + 1])) ++first;
  while (last > first && same(pts[last], pts[last - 1])) --last;
  const int lo = pts.empty() ? 0 : int(std::clamp(std::floor(pts[first].hu), -32768.0, 32766.0));
  const int hi = pts.empty() ? 1 : int(std::clamp(std::ceil(pts[last].hu), double(lo + 1), 32767.0));
  constexpr int n = kSegmentNodes;
  segmentLoHu = float(lo);
  segmentHiHu = float(hi);
  float scale = float(double(n - 1) / double(hi - lo));
  while ((segmentHiHu - segmentLoHu) * scale > float(n - 1)) scale = std::nextafter(scale, 0.f);
  segmentNodesPerHu = scale;
  const double spacing = double(hi - lo) / double(n - 1);
  classifyMarginHu = int(std::ceil(spacing)) + 1;
  const SampledFunction f(tf, lo, hi);
  segments.assign(size_t(n) * size_t(n), Entry{});
  segmentCentres.assign(size_t(n) * size_t(n), 0.5f);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 8), [&](const tbb::blocked_range<int>& rows) {
      for (int i = rows.begin(); i != rows.end(); ++i)
        for (int j = 0; j < n; ++j)
          segments[size_t(i) * n + size_t(j)] = integrateByTransmittance(
              f, lo + i * spacing, lo + j * spacing, stepMm, tablePieces(i * spacing, j * spacing),
              segmentCentres[size_t(i) * n + size_t(j)]);
    });
  });
  placeSpaceRanges(*this);
}

bool TransferLut::spaceOver(int lo, int hi) const {
  auto it = std::upper_bound(spaceRanges.begin(), spaceRanges.end(), lo,
                             [](int v, const std::pair<int, int>& r) { return v < r.first; });
  if (it == spaceRanges.begin()) return false;
  --it;
  return lo >= it->first && hi <= it->second;
}

bool TransferLut::transparentOver(int lo, int hi) const {
  lo = std::clamp(lo + kOffset, 0, kSize - 1);
  hi = std::clamp(hi + kOffset, 0, kSize - 1);
  return nonZeroPrefix[hi + 1] == nonZeroPrefix[lo];
}

}  // namespace corridor
