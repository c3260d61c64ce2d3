#pragma once
// Two whole-colon paths of one patient (supine and prone, io/lumen/colon_path.h) put in
// correspondence from rectum to cecum: arc length of path A mapped to arc length of path B, stretched
// piecewise-linearly between the landmarks both paths have (rectum, splenic flexure, hepatic
// flexure, cecum), then refined by matching the paths' shape (their local direction in the patient's
// frame, position relative to the path's centroid and curvature: dynamic time warping in a band
// around the landmark map). A point (a finding) is
// carried over by its nearest place on A (arc, offset across the path there), put at the corresponding arc of
// B with the offset turned by the rotation that takes A's direction there to B's.
// docs/reading/supine_prone.md names the method, its measured error and its limits.
// Plain C++; world mm of each scan (the two scans' frames need not agree: only arc lengths and
// local directions are compared, never positions across scans).
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "io/lumen/colon_path.h"

namespace corridor {

struct PathCorrespondenceOptions {
  // Refine the landmark-stretched map by matching the paths' shape from rectum to cecum: dynamic time
  // warping of the paths' samples within warpBandMm of the landmark map, at a cost per matched pair of
  //   (1 - cos of the angle between their directions, in the patient's frame)
  //   + positionWeight x the distance between them (each relative to its path's centroid, patient
  //     frame) / 100 mm: where the colon runs straight, this says where along it a point lies
  //   + curvatureWeightMm x |curvature A - curvature B| (per mm; not compared near gaps),
  // plus stepPenalty for each step that stretches one path against the other (free near gaps).
  // Off: the landmark-stretched map alone.
  bool refineByShape = true;
  PatientAxes frameA, frameB;       // each path's patient directions (directions are compared in them)
  double sampleMm = 2.0;            // arc step of the profiles
  double directionWindowMm = 20.0;  // the local direction: from halfway this far behind to ahead
  double curvatureWeightMm = 5.0;
  double positionWeight = 1.0;
  double warpBandMm = 60.0;   // the refined map keeps within this distance of the landmark map
  double stepPenalty = 0.05;  // cost of a step that stretches one path against the other
  // The paths' gaps (straight jumps across collapsed sections, ColonPath::gaps): their shape is not
  // the colon's, so their curvature, and that within gapMarginMm of their ends, is not compared.
  std::vector<PathGap> gapsA, gapsB;
  double gapMarginMm = 12.0;
};

struct LandmarkMatch {
  ColonLandmark::Kind kind = ColonLandmark::Kind::Rectum;
  double arcA = 0, arcB = 0;  // mm along each path
};

// A monotone piecewise-linear map of arc length A -> B through knots (arcA[k], arcB[k]), the
// first at (0, 0) and the last at (lengthA, lengthB).
struct PathCorrespondence {
  std::vector<LandmarkMatch> landmarks;        // matched, in arc order on both paths
  std::vector<ColonLandmark::Kind> unmatched;  // in one path only, or out of order
  std::vector<double> knotsA, knotsB;
  double lengthA = 0, lengthB = 0;
  std::string method;                 // one line: which map
  std::vector<PathGap> gapsA, gapsB;  // the options' gaps, kept for carryPoint

  double mapArc(double arcA) const;      // A -> B, clamped to the paths' ends
  double mapArcBack(double arcB) const;  // B -> A
};

// Throws std::invalid_argument when either path has fewer than two points or no length.
PathCorrespondence correspondPaths(const std::vector<glm::dvec3>& pathA,
                                   const std::vector<ColonLandmark>& landmarksA,
                                   const std::vector<glm::dvec3>& pathB,
                                   const std::vector<ColonLandmark>& landmarksB,
                                   const PathCorrespondenceOptions& options = {});

// A point's place on a path: the nearest point of the polyline (arc mm) and the offset from it.
struct PathPlace {
  double arcMm = 0;
  glm::dvec3 offsetMm{0.0};  // point - pointAtArc(arc)
  double distanceMm = 0;     // |offset|
};
// Steps of the path inside `gaps` (straight jumps through a collapsed section, where no finding can
// lie on a wall that is seen) are not taken, unless the path has nothing else.
PathPlace placeOnPath(const std::vector<glm::dvec3>& path, const glm::dvec3& point,
                      const std::vector<PathGap>& gaps = {});

// The path with each point the mean of the points within halfMm of it along the path, never across a
// gap (each gas segment is smoothed on its own, so a gap's ends stay where they are). The arc length
// of the result is the path's to within the smoothing of its turns.
std::vector<glm::dvec3> smoothedPath(const std::vector<glm::dvec3>& path, const std::vector<PathGap>& gaps,
                                     double halfMm);
// Landmarks moved onto another version of their path (its smoothed copy): the rectum at its start,
// the cecum at its end, the flexures at their nearest place on it (never on a gap's jump).
std::vector<ColonLandmark> landmarksPlacedOn(const std::vector<glm::dvec3>& path,
                                             const std::vector<ColonLandmark>& landmarks,
                                             const std::vector<PathGap>& gaps);
// The smoothing `corridor pair` applies to both paths before their correspondence, mm (half window).
inline constexpr double kPairSmoothingMm = 10.0;

double pathLength(const std::vector<glm::dvec3>& path);
glm::dvec3 pointAtArc(const std::vector<glm::dvec3>& path, double arcMm);  // clamped to the ends
// Unit direction of the path at arcMm: from the point halfWindowMm behind to the one ahead.
glm::dvec3 directionAtArc(const std::vector<glm::dvec3>& path, double arcMm, double halfWindowMm = 10.0);

// A point of scan A carried to scan B.
struct CarriedPoint {
  glm::dvec3 positionMm{0.0};  // predicted, world mm of scan B
  double arcA = 0, arcB = 0;   // its place on each path
  double acrossMm = 0;         // its distance from path A
};
// fromAToB false carries a point of B to A. The source path's gaps (placeOnPath) are c.gapsA or gapsB.
CarriedPoint carryPoint(const PathCorrespondence& c, const std::vector<glm::dvec3>& pathA,
                        const std::vector<glm::dvec3>& pathB, const glm::dvec3& point, bool fromAToB = true);

}  // namespace corridor
