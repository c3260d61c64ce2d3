#pragma once
// The colon segment at a point of the whole-colon path (io/lumen/colon_path.h), named from the path's
// landmarks, and the distance from the rectum along the path: what a colonography report gives for
// each finding. Plain C++, world mm. docs/reading/findings_report.md states the rules with examples.
//
// The rules, on the arc length a (mm from the path's rectal end) of a path of length L:
//  - Every anatomical length below is scaled by s = min(1, L / 1500 mm) (an adult colon insufflated for
//    colonography is about 1.5 m long), so a short path (the built-in phantom) keeps the proportions.
//  - Flexure windows: within flexureHalfWindowMm * s of a flexure landmark the segment is that flexure.
//  - Rectum: the first rectumMm * s (150 mm: the rectosigmoid junction about 15 cm from the anal verge).
//  - Descending: the last descendingMm * s (250 mm) before the splenic flexure's window; the sigmoid is
//    what lies between the rectum and it (the sigmoid is the segment whose length varies most).
//  - Transverse between the two flexure windows; ascending from the hepatic window to the cecum.
//  - Cecum: the last cecumMm * s (60 mm) of the path, its end.
//  - A flexure that was not found (ColonPath has no such landmark): the stretch it would bound is not
//    named (Undetermined) rather than guessed; without the splenic flexure, the part between the rectum
//    and the hepatic window (or the cecum) is Undetermined; without the hepatic flexure, the part after
//    the splenic window up to the cecum. Rectum and cecum are always named (they are the path's ends).
//  - Windows that would overlap (flexures close together, a very short path) are cut at the midpoint;
//    every boundary is clamped to [0, L] and kept in order.
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/lumen/colon_path.h"

namespace corridor {

enum class ColonSegment {
  Rectum,
  Sigmoid,
  Descending,
  SplenicFlexure,
  Transverse,
  HepaticFlexure,
  Ascending,
  Cecum,
  Undetermined,
};
// "rectum", "sigmoid", "descending", "splenic flexure", "transverse", "hepatic flexure", "ascending",
// "cecum", "undetermined".
const char* colonSegmentName(ColonSegment segment);
std::optional<ColonSegment> colonSegmentFromName(const std::string& name);

struct ColonSegmentRules {
  double referenceLengthMm = 1500;  // a whole adult colon; shorter paths scale every length below
  double rectumMm = 150;
  double descendingMm = 250;
  double flexureHalfWindowMm = 40;
  double cecumMm = 60;
};

// One named stretch of the path, [fromMm, toMm) in arc length from the rectum (the last one closed).
struct ColonSegmentSpan {
  ColonSegment segment = ColonSegment::Undetermined;
  double fromMm = 0, toMm = 0;
};

// The path's stretches in arc order, covering [0, lengthMm] without overlap (empty stretches left
// out). landmarks: as ColonPath holds them (rectum and cecum may be absent, the ends are used).
std::vector<ColonSegmentSpan> colonSegmentSpans(const std::vector<ColonLandmark>& landmarks, double lengthMm,
                                                const ColonSegmentRules& rules = {});
// The segment of the span holding arcMm (clamped to the path).
ColonSegment segmentAtArc(const std::vector<ColonSegmentSpan>& spans, double arcMm);

// The point of a polyline nearest to p: its arc length from points[0] and its distance from p.
struct PathProjection {
  double arcMm = 0;
  double offPathMm = 0;
  glm::dvec3 nearestMm{0.0};
};
// Throws std::invalid_argument for fewer than two points.
PathProjection projectOntoPath(const std::vector<glm::dvec3>& points, const glm::dvec3& p);

// Where a point lies on the colon: the segment, the distance from the rectum along the path (the arc
// length of its projection), and how far the point is from the path (a finding on the wall is about
// the lumen's radius away; much more means the point is not near this path).
struct ColonLocation {
  ColonSegment segment = ColonSegment::Undetermined;
  double distanceFromRectumMm = 0;
  double offPathMm = 0;
};
ColonLocation locateOnColon(const ColonPath& path, const glm::dvec3& pointMm,
                            const ColonSegmentRules& rules = {});

}  // namespace corridor
