#include "renderer/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "renderer/text_file.h"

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

TransferFunction TransferFunction::parse(const std::string& text) {
  std::vector<ControlPoint> points;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;  // blank or comment-only line
    std::istringstream whole(line);
    ControlPoint p;
    std::string extra;
    if (!(whole >> p.hu >> p.opacity >> p.r >> p.g >> p.b))
      throw std::runtime_error("line " + std::to_string(lineNo) + ": expected 'HU opacity r g b'");
    if (whole >> extra)
      throw std::runtime_error("line " + std::to_string(lineNo) + ": unexpected text '" + extra + "'");
    try {
      TransferFunction check({p});
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("line " + std::to_string(lineNo) + ": " + e.what());
    }
    points.push_back(p);
    if (points.size() > 100000) throw std::runtime_error("more than 100000 control points");
  }
  if (points.empty()) throw std::runtime_error("no control points");
  return TransferFunction(std::move(points));
}

TransferFunction TransferFunction::load(const std::string& path) {
  return parseTextFile(path, "transfer function file", [](const std::string& text) { return parse(text); });
}

std::string TransferFunction::serialize() const {
  std::ostringstream out;
  out << "# HU opacity r g b\n";
  for (const ControlPoint& p : points_)
    out << p.hu << ' ' << p.opacity << ' ' << p.r << ' ' << p.g << ' ' << p.b << '\n';
  return out.str();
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

void TransferLut::build(const TransferFunction& tf, double stepMm) {
  entries.assign(kSize, Entry{});
  nonZeroPrefix.assign(kSize + 1, 0);
  transparentSetHash = 1469598103934665603ull;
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
  }
}

bool TransferLut::transparentOver(int lo, int hi) const {
  lo = std::clamp(lo + kOffset, 0, kSize - 1);
  hi = std::clamp(hi + kOffset, 0, kSize - 1);
  return nonZeroPrefix[hi + 1] == nonZeroPrefix[lo];
}

}  // namespace corridor
