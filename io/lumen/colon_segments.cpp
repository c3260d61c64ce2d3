#include "io/lumen/colon_segments.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>

namespace corridor {
namespace {

constexpr ColonSegment kAll[] = {
    ColonSegment::Rectum,         ColonSegment::Sigmoid,    ColonSegment::Descending,
    ColonSegment::SplenicFlexure, ColonSegment::Transverse, ColonSegment::HepaticFlexure,
    ColonSegment::Ascending,      ColonSegment::Cecum,      ColonSegment::Undetermined};

std::optional<double> landmarkArc(const std::vector<ColonLandmark>& landmarks, ColonLandmark::Kind kind) {
  for (const ColonLandmark& l : landmarks)
    if (l.kind == kind) return l.arcMm;
  return std::nullopt;
}

}  // namespace

const char* colonSegmentName(ColonSegment segment) {
  switch (segment) {
    case ColonSegment::Rectum:
      return "rectum";
    case ColonSegment::Sigmoid:
      return "sigmoid";
    case ColonSegment::Descending:
      return "descending";
    case ColonSegment::SplenicFlexure:
      return "splenic flexure";
    case ColonSegment::Transverse:
      return "transverse";
    case ColonSegment::HepaticFlexure:
      return "hepatic flexure";
    case ColonSegment::Ascending:
      return "ascending";
    case ColonSegment::Cecum:
      return "cecum";
    case ColonSegment::Undetermined:
      return "undetermined";
  }
  return "undetermined";
}

std::optional<ColonSegment> colonSegmentFromName(const std::string& name) {
  for (ColonSegment s : kAll)
    if (name == colonSegmentName(s)) return s;
  return std::nullopt;
}

std::vector<ColonSegmentSpan> colonSegmentSpans(const std::vector<ColonLandmark>& landmarks, double lengthMm,
                                                const ColonSegmentRules& rules) {
  const double length = std::max(lengthMm, 0.0);
  const double scale = rules.referenceLengthMm > 0 ? std::min(1.0, length / rules.referenceLengthMm) : 1.0;
  const double halfWindow = rules.flexureHalfWindowMm * scale;
  const std::optional<double> splenic = landmarkArc(landmarks, ColonLandmark::Kind::SplenicFlexure);
  const std::optional<double> hepatic = landmarkArc(landmarks, ColonLandmark::Kind::HepaticFlexure);
  double splenicLo = 0, splenicHi = 0, hepaticLo = 0, hepaticHi = 0;
  if (splenic) splenicLo = *splenic - halfWindow, splenicHi = *splenic + halfWindow;
  if (hepatic) hepaticLo = *hepatic - halfWindow, hepaticHi = *hepatic + halfWindow;
  if (splenic && hepatic && splenicHi > hepaticLo) splenicHi = hepaticLo = 0.5 * (*splenic + *hepatic);
  // The first window after the rectum and the last one before the cecum bound those two.
  const double firstWindow = splenic ? splenicLo : hepatic ? hepaticLo : length;
  const double lastWindow = hepatic ? hepaticHi : splenic ? splenicHi : 0.0;
  const double rectumEnd = std::min(rules.rectumMm * scale, firstWindow);
  const double cecumStart = std::max(length - rules.cecumMm * scale, lastWindow);

  std::vector<ColonSegmentSpan> wanted{{ColonSegment::Rectum, 0.0, rectumEnd}};
  if (splenic) {
    const double descendingStart = std::max(rectumEnd, splenicLo - rules.descendingMm * scale);
    wanted.push_back({ColonSegment::Sigmoid, rectumEnd, descendingStart});
    wanted.push_back({ColonSegment::Descending, descendingStart, splenicLo});
    wanted.push_back({ColonSegment::SplenicFlexure, splenicLo, splenicHi});
    if (hepatic) {
      wanted.push_back({ColonSegment::Transverse, splenicHi, hepaticLo});
      wanted.push_back({ColonSegment::HepaticFlexure, hepaticLo, hepaticHi});
      wanted.push_back({ColonSegment::Ascending, hepaticHi, cecumStart});
    } else {
      wanted.push_back({ColonSegment::Undetermined, splenicHi, cecumStart});
    }
  } else if (hepatic) {
    wanted.push_back({ColonSegment::Undetermined, rectumEnd, hepaticLo});
    wanted.push_back({ColonSegment::HepaticFlexure, hepaticLo, hepaticHi});
    wanted.push_back({ColonSegment::Ascending, hepaticHi, cecumStart});
  } else {
    wanted.push_back({ColonSegment::Undetermined, rectumEnd, cecumStart});
  }
  wanted.push_back({ColonSegment::Cecum, cecumStart, length});

  // Clamped to [0, length] and kept in order; empty stretches dropped.
  std::vector<ColonSegmentSpan> spans;
  double at = 0;
  for (ColonSegmentSpan s : wanted) {
    s.fromMm = std::clamp(std::max(s.fromMm, at), 0.0, length);
    s.toMm = std::clamp(std::max(s.toMm, s.fromMm), 0.0, length);
    at = s.toMm;
    if (s.toMm > s.fromMm) spans.push_back(s);
  }
  if (spans.empty()) spans.push_back({ColonSegment::Cecum, 0.0, length});  // a path of length 0
  return spans;
}

ColonSegment segmentAtArc(const std::vector<ColonSegmentSpan>& spans, double arcMm) {
  if (spans.empty()) return ColonSegment::Undetermined;
  for (const ColonSegmentSpan& s : spans)
    if (arcMm < s.toMm) return s.segment;
  return spans.back().segment;
}

PathProjection projectOntoPath(const std::vector<glm::dvec3>& points, const glm::dvec3& p) {
  if (points.size() < 2) throw std::invalid_argument("projectOntoPath: a path needs two points");
  PathProjection best;
  best.offPathMm = std::numeric_limits<double>::infinity();
  double arc = 0;
  for (size_t i = 1; i < points.size(); ++i) {
    const glm::dvec3 a = points[i - 1], ab = points[i] - a;
    const double len2 = glm::dot(ab, ab), len = std::sqrt(len2);
    const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    const glm::dvec3 q = a + t * ab;
    const double d = glm::length(p - q);
    if (d < best.offPathMm) best = {arc + t * len, d, q};
    arc += len;
  }
  return best;
}

ColonLocation locateOnColon(const ColonPath& path, const glm::dvec3& pointMm,
                            const ColonSegmentRules& rules) {
  const PathProjection at = projectOntoPath(path.points, pointMm);
  ColonLocation out;
  out.segment = segmentAtArc(colonSegmentSpans(path.landmarks, path.lengthMm, rules), at.arcMm);
  out.distanceFromRectumMm = at.arcMm;
  out.offPathMm = at.offPathMm;
  return out;
}

}  // namespace corridor
