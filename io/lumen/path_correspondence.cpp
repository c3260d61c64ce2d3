#include "io/lumen/path_correspondence.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>

namespace corridor {
namespace {

// Piecewise-linear interpolation through increasing xs (ys non-decreasing), clamped at the ends.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const size_t k = size_t(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const double x0 = xs[k - 1], x1 = xs[k];
  const double t = x1 > x0 ? (x - x0) / (x1 - x0) : 0.0;
  return ys[k - 1] + t * (ys[k] - ys[k - 1]);
}

// The path's local shape every step mm: its direction in the patient's frame (left, posterior,
// superior) and its curvature (turning angle per mm between the directions behind and ahead).
struct ShapeSample {
  glm::dvec3 direction{0.0};
  glm::dvec3 position{0.0};  // patient frame, mm, relative to the path's centroid
  double curvature = 0;
  bool nearGap = false;  // within the margin of a gap: its curvature is not the colon's
};

std::vector<ShapeSample> shapeProfile(const std::vector<glm::dvec3>& path, double length,
                                      const PatientAxes& frame, const std::vector<PathGap>& gaps,
                                      const PathCorrespondenceOptions& o) {
  std::vector<ShapeSample> out;
  const double half = 0.5 * o.directionWindowMm;
  for (double s = 0; s <= length + 1e-9; s += o.sampleMm) {
    const glm::dvec3 d = directionAtArc(path, s, half);
    ShapeSample sample;
    sample.direction = {glm::dot(d, frame.left), glm::dot(d, frame.posterior), glm::dot(d, frame.superior)};
    const glm::dvec3 p = pointAtArc(path, s);
    sample.position = {glm::dot(p, frame.left), glm::dot(p, frame.posterior), glm::dot(p, frame.superior)};
    const glm::dvec3 back = directionAtArc(path, s - half, half),
                     ahead = directionAtArc(path, s + half, half);
    sample.curvature = std::acos(std::clamp(glm::dot(back, ahead), -1.0, 1.0)) / o.directionWindowMm;
    for (const PathGap& g : gaps)
      sample.nearGap |= s > g.fromMm - o.gapMarginMm && s < g.toMm + o.gapMarginMm;
    out.push_back(sample);
  }
  glm::dvec3 centroid(0.0);
  for (const ShapeSample& x : out) centroid += x.position / double(out.size());
  for (ShapeSample& x : out) x.position -= centroid;
  return out;
}

// Dynamic time warping of A's shape against B's from end to end, within the band around the
// landmark map; the knots (arc A, arc B) every 5 samples, increasing in both, ends excluded.
void warpByShape(const std::vector<glm::dvec3>& pathA, const std::vector<glm::dvec3>& pathB,
                 PathCorrespondence& c, const PathCorrespondenceOptions& o) {
  const double step = o.sampleMm;
  const std::vector<ShapeSample> a = shapeProfile(pathA, c.lengthA, o.frameA, o.gapsA, o);
  const std::vector<ShapeSample> b = shapeProfile(pathB, c.lengthB, o.frameB, o.gapsB, o);
  const size_t n = a.size(), m = b.size();
  if (n < 3 || m < 3) return;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(n * m, inf);
  // Stretching one path against the other costs, except at a gap: a straight jump's length is not the
  // length of colon it hides (its ends are where the gas ended, often off the axis).
  const auto stretch = [&](size_t i, size_t j) { return a[i].nearGap || b[j].nearGap ? 0.0 : o.stepPenalty; };
  for (size_t i = 0; i < n; ++i) {
    const double linear = c.mapArc(double(i) * step);
    for (size_t j = 0; j < m; ++j) {
      const bool end = (i == 0 && j == 0) || (i == n - 1 && j == m - 1);
      if (!end && std::fabs(double(j) * step - linear) > o.warpBandMm) continue;
      const bool curvatureKnown = !a[i].nearGap && !b[j].nearGap;
      const double local =
          (1.0 - glm::dot(a[i].direction, b[j].direction)) +
          o.positionWeight * glm::length(a[i].position - b[j].position) / 100.0 +
          (curvatureKnown ? o.curvatureWeightMm * std::fabs(a[i].curvature - b[j].curvature) : 0.0);
      double best = (i == 0 && j == 0) ? 0.0 : inf;
      if (i > 0) best = std::min(best, cost[(i - 1) * m + j] + stretch(i, j));
      if (j > 0) best = std::min(best, cost[i * m + j - 1] + stretch(i, j));
      if (i > 0 && j > 0) best = std::min(best, cost[(i - 1) * m + j - 1]);
      cost[i * m + j] = best + local;
    }
  }
  if (!std::isfinite(cost[n * m - 1])) return;
  // Back-track; each sample of A takes the mean of the samples of B it is matched with.
  std::vector<double> sumJ(n, 0.0), countJ(n, 0.0);
  size_t i = n - 1, j = m - 1;
  while (true) {
    sumJ[i] += double(j);
    countJ[i] += 1;
    if (i == 0 && j == 0) break;
    double best = inf;
    size_t bi = i, bj = j;
    if (i > 0 && j > 0 && cost[(i - 1) * m + j - 1] <= best)
      best = cost[(i - 1) * m + j - 1], bi = i - 1, bj = j - 1;
    if (i > 0 && cost[(i - 1) * m + j] + stretch(i, j) < best)
      best = cost[(i - 1) * m + j] + stretch(i, j), bi = i - 1, bj = j;
    if (j > 0 && cost[i * m + j - 1] + stretch(i, j) < best) bi = i, bj = j - 1;
    i = bi;
    j = bj;
  }
  std::vector<double> knotsA{0.0}, knotsB{0.0};
  for (size_t k = 5; k + 5 < n; k += 5) {
    const double arcA = double(k) * step, arcB = sumJ[k] / countJ[k] * step;
    if (arcA > knotsA.back() + 1e-6 && arcB > knotsB.back() + 1e-6 && arcB < c.lengthB - 1e-6) {
      knotsA.push_back(arcA);
      knotsB.push_back(arcB);
    }
  }
  knotsA.push_back(c.lengthA);
  knotsB.push_back(c.lengthB);
  c.knotsA = std::move(knotsA);
  c.knotsB = std::move(knotsB);
}

}  // namespace

std::vector<glm::dvec3> smoothedPath(const std::vector<glm::dvec3>& path, const std::vector<PathGap>& gaps,
                                     double halfMm) {
  if (!(halfMm > 0) || path.size() < 3) return path;
  std::vector<double> arc(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + glm::length(path[i] - path[i - 1]);
  // Which gas segment each point is on: the number of gaps that end at or before it.
  std::vector<int> piece(path.size(), 0);
  for (size_t i = 0; i < path.size(); ++i)
    for (const PathGap& g : gaps) piece[i] += arc[i] >= g.toMm - 1e-6 ? 1 : 0;
  std::vector<glm::dvec3> out(path.size());
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < path.size(); ++i) {
    while (arc[i] - arc[lo] > halfMm) ++lo;
    while (hi + 1 < path.size() && arc[hi + 1] - arc[i] <= halfMm) ++hi;
    glm::dvec3 sum(0.0);
    double n = 0;
    for (size_t j = lo; j <= hi; ++j)
      if (piece[j] == piece[i]) sum += path[j], n += 1;
    out[i] = sum / n;
  }
  return out;
}

std::vector<ColonLandmark> landmarksPlacedOn(const std::vector<glm::dvec3>& path,
                                             const std::vector<ColonLandmark>& landmarks,
                                             const std::vector<PathGap>& gaps) {
  std::vector<ColonLandmark> out = landmarks;
  for (ColonLandmark& l : out) {
    if (l.kind == ColonLandmark::Kind::Rectum)
      l.arcMm = 0.0;
    else if (l.kind == ColonLandmark::Kind::Cecum)
      l.arcMm = pathLength(path);
    else
      l.arcMm = placeOnPath(path, l.positionMm, gaps).arcMm;
    l.positionMm = pointAtArc(path, l.arcMm);
  }
  return out;
}

double pathLength(const std::vector<glm::dvec3>& path) {
  double length = 0;
  for (size_t i = 1; i < path.size(); ++i) length += glm::length(path[i] - path[i - 1]);
  return length;
}

glm::dvec3 pointAtArc(const std::vector<glm::dvec3>& path, double arcMm) {
  if (path.empty()) return glm::dvec3(0.0);
  double at = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    const double len = glm::length(path[i] - path[i - 1]);
    if (at + len >= arcMm) {
      const double t = len > 0 ? std::clamp((arcMm - at) / len, 0.0, 1.0) : 0.0;
      return path[i - 1] + t * (path[i] - path[i - 1]);
    }
    at += len;
  }
  return path.back();
}

glm::dvec3 directionAtArc(const std::vector<glm::dvec3>& path, double arcMm, double halfWindowMm) {
  const double length = pathLength(path);
  const double s0 = std::clamp(arcMm - halfWindowMm, 0.0, length);
  const double s1 = std::clamp(arcMm + halfWindowMm, 0.0, length);
  glm::dvec3 d = pointAtArc(path, s1) - pointAtArc(path, s0);
  if (glm::length(d) < 1e-9 && path.size() >= 2) d = path.back() - path.front();
  return glm::length(d) > 1e-9 ? glm::normalize(d) : glm::dvec3(0, 0, 1);
}

PathPlace placeOnPath(const std::vector<glm::dvec3>& path, const glm::dvec3& point,
                      const std::vector<PathGap>& gaps) {
  PathPlace best;
  best.distanceMm = std::numeric_limits<double>::infinity();
  if (path.empty()) return best;
  double at = 0;
  if (path.size() == 1) {
    best.offsetMm = point - path[0];
    best.distanceMm = glm::length(best.offsetMm);
    return best;
  }
  bool found = false;
  for (int pass = 0; pass < 2 && !found; ++pass) {
    at = 0;
    for (size_t i = 1; i < path.size(); ++i) {
      const glm::dvec3 a = path[i - 1], ab = path[i] - path[i - 1];
      const double len2 = glm::dot(ab, ab);
      const double len = std::sqrt(len2);
      bool inGap = false;
      for (const PathGap& g : gaps) inGap |= at >= g.fromMm - 1e-6 && at + len <= g.toMm + 1e-6 && len > 0;
      if (inGap && pass == 0) {
        at += len;
        continue;
      }
      found = true;
      const double t = len2 > 0 ? std::clamp(glm::dot(point - a, ab) / len2, 0.0, 1.0) : 0.0;
      const glm::dvec3 q = a + t * ab;
      const double d = glm::length(point - q);
      if (d < best.distanceMm) {
        best.distanceMm = d;
        best.arcMm = at + t * std::sqrt(len2);
        best.offsetMm = point - q;
      }
      at += len;
    }
  }
  return best;
}

double PathCorrespondence::mapArc(double arcA) const {
  return interpolate(knotsA, knotsB, arcA);
}

double PathCorrespondence::mapArcBack(double arcB) const {
  return interpolate(knotsB, knotsA, arcB);
}

PathCorrespondence correspondPaths(const std::vector<glm::dvec3>& pathA,
                                   const std::vector<ColonLandmark>& landmarksA,
                                   const std::vector<glm::dvec3>& pathB,
                                   const std::vector<ColonLandmark>& landmarksB,
                                   const PathCorrespondenceOptions& options) {
  PathCorrespondence c;
  c.lengthA = pathLength(pathA);
  c.lengthB = pathLength(pathB);
  if (pathA.size() < 2 || pathB.size() < 2 || !(c.lengthA > 0) || !(c.lengthB > 0))
    throw std::invalid_argument("path correspondence needs two paths of at least two points and some length");
  // Landmarks of the same kind on both, kept only while they stay in order on both paths. Rectum and
  // cecum are the paths' ends (io/lumen/colon_path.h), so the map always runs end to end.
  c.landmarks.push_back({ColonLandmark::Kind::Rectum, 0.0, 0.0});
  bool rectumA = false, rectumB = false, cecumA = false, cecumB = false;
  for (const ColonLandmark& l : landmarksA)
    rectumA |= l.kind == ColonLandmark::Kind::Rectum, cecumA |= l.kind == ColonLandmark::Kind::Cecum;
  for (const ColonLandmark& l : landmarksB)
    rectumB |= l.kind == ColonLandmark::Kind::Rectum, cecumB |= l.kind == ColonLandmark::Kind::Cecum;
  if (!(rectumA && rectumB)) c.unmatched.push_back(ColonLandmark::Kind::Rectum);
  for (const ColonLandmark& a : landmarksA) {
    if (a.kind == ColonLandmark::Kind::Rectum || a.kind == ColonLandmark::Kind::Cecum) continue;
    const ColonLandmark* b = nullptr;
    for (const ColonLandmark& x : landmarksB)
      if (x.kind == a.kind) b = &x;
    const LandmarkMatch& last = c.landmarks.back();
    if (b && a.arcMm > last.arcA && b->arcMm > last.arcB && a.arcMm < c.lengthA && b->arcMm < c.lengthB)
      c.landmarks.push_back({a.kind, a.arcMm, b->arcMm});
    else
      c.unmatched.push_back(a.kind);
  }
  for (const ColonLandmark& b : landmarksB) {
    if (b.kind == ColonLandmark::Kind::Rectum || b.kind == ColonLandmark::Kind::Cecum) continue;
    bool inA = false;
    for (const ColonLandmark& a : landmarksA) inA |= a.kind == b.kind;
    if (!inA) c.unmatched.push_back(b.kind);
  }
  c.landmarks.push_back({ColonLandmark::Kind::Cecum, c.lengthA, c.lengthB});
  if (!(cecumA && cecumB)) c.unmatched.push_back(ColonLandmark::Kind::Cecum);
  for (const LandmarkMatch& m : c.landmarks) {
    c.knotsA.push_back(m.arcA);
    c.knotsB.push_back(m.arcB);
  }
  if (options.refineByShape) warpByShape(pathA, pathB, c, options);
  c.gapsA = options.gapsA;
  c.gapsB = options.gapsB;
  c.method =
      std::string("arc length stretched piecewise-linearly between ") + std::to_string(c.landmarks.size()) +
      " shared landmarks" +
      (options.refineByShape ? ", refined by dynamic time warping of direction, position and curvature" : "");
  return c;
}

CarriedPoint carryPoint(const PathCorrespondence& c, const std::vector<glm::dvec3>& pathA,
                        const std::vector<glm::dvec3>& pathB, const glm::dvec3& point, bool fromAToB) {
  const std::vector<glm::dvec3>& from = fromAToB ? pathA : pathB;
  const std::vector<glm::dvec3>& to = fromAToB ? pathB : pathA;
  const PathPlace place = placeOnPath(from, point, fromAToB ? c.gapsA : c.gapsB);
  CarriedPoint out;
  const double arcFrom = place.arcMm;
  const double arcTo = fromAToB ? c.mapArc(arcFrom) : c.mapArcBack(arcFrom);
  out.arcA = fromAToB ? arcFrom : arcTo;
  out.arcB = fromAToB ? arcTo : arcFrom;
  out.acrossMm = place.distanceMm;
  // The offset turned by the smallest rotation taking the source direction to the target's
  // (Rodrigues' formula; a half turn, which a colon does not make, keeps the offset as it is).
  const glm::dvec3 u = directionAtArc(from, arcFrom), v = directionAtArc(to, arcTo);
  const glm::dvec3 axis = glm::cross(u, v);
  const double sinA = glm::length(axis), cosA = glm::dot(u, v);
  glm::dvec3 offset = place.offsetMm;
  if (sinA > 1e-9) {
    const glm::dvec3 k = axis / sinA;
    offset = offset * cosA + glm::cross(k, offset) * sinA + k * glm::dot(k, offset) * (1.0 - cosA);
  }
  out.positionMm = pointAtArc(to, arcTo) + offset;
  return out;
}

}  // namespace corridor
