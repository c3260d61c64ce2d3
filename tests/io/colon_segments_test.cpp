// Colon segment naming (io/lumen/colon_segments.h): the documented rules on landmark sets with known
// answers, and on the built-in phantom, where the expected segment of each polyp comes from the
// phantom's own centerline and flexure landmarks (its construction), not from the path search.
#include "io/lumen/colon_segments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>
#include <set>

#include "io/scene/phantom_colon.h"

namespace corridor {
namespace {

std::vector<ColonLandmark> landmarksAt(double length, std::optional<double> splenic,
                                       std::optional<double> hepatic) {
  std::vector<ColonLandmark> out{{ColonLandmark::Kind::Rectum, 0.0, {}}};
  if (splenic) out.push_back({ColonLandmark::Kind::SplenicFlexure, *splenic, {}});
  if (hepatic) out.push_back({ColonLandmark::Kind::HepaticFlexure, *hepatic, {}});
  out.push_back({ColonLandmark::Kind::Cecum, length, {}});
  return out;
}

void expectCovers(const std::vector<ColonSegmentSpan>& spans, double length) {
  ASSERT_FALSE(spans.empty());
  EXPECT_DOUBLE_EQ(spans.front().fromMm, 0.0);
  EXPECT_DOUBLE_EQ(spans.back().toMm, length);
  for (size_t i = 0; i < spans.size(); ++i) {
    EXPECT_LT(spans[i].fromMm, spans[i].toMm);
    if (i > 0) {
      EXPECT_DOUBLE_EQ(spans[i - 1].toMm, spans[i].fromMm);
    }
  }
}

TEST(ColonSegments, AWholeAdultColonGetsTheAnatomicalLengths) {
  // 1500 mm: scale 1; rectum 150, descending the 250 before the splenic window, windows +-40, cecum 60.
  const auto spans = colonSegmentSpans(landmarksAt(1500, 800, 1300), 1500);
  expectCovers(spans, 1500);
  const std::vector<std::pair<double, ColonSegment>> expected = {{0, ColonSegment::Rectum},
                                                                 {149.9, ColonSegment::Rectum},
                                                                 {150, ColonSegment::Sigmoid},
                                                                 {509, ColonSegment::Sigmoid},
                                                                 {511, ColonSegment::Descending},
                                                                 {759, ColonSegment::Descending},
                                                                 {761, ColonSegment::SplenicFlexure},
                                                                 {839, ColonSegment::SplenicFlexure},
                                                                 {841, ColonSegment::Transverse},
                                                                 {1259, ColonSegment::Transverse},
                                                                 {1261, ColonSegment::HepaticFlexure},
                                                                 {1341, ColonSegment::Ascending},
                                                                 {1439, ColonSegment::Ascending},
                                                                 {1441, ColonSegment::Cecum},
                                                                 {1500, ColonSegment::Cecum},
                                                                 {2000, ColonSegment::Cecum},
                                                                 {-5, ColonSegment::Rectum}};
  for (const auto& [arc, segment] : expected)
    EXPECT_EQ(segmentAtArc(spans, arc), segment)
        << arc << " mm: " << colonSegmentName(segmentAtArc(spans, arc));
}

TEST(ColonSegments, AShortPathScalesEveryLength) {
  // 750 mm: scale 0.5, so rectum 75, window +-20, descending 125, cecum 30.
  const auto spans = colonSegmentSpans(landmarksAt(750, 400, 650), 750);
  expectCovers(spans, 750);
  EXPECT_EQ(segmentAtArc(spans, 74), ColonSegment::Rectum);
  EXPECT_EQ(segmentAtArc(spans, 76), ColonSegment::Sigmoid);
  EXPECT_EQ(segmentAtArc(spans, 254), ColonSegment::Sigmoid);
  EXPECT_EQ(segmentAtArc(spans, 256), ColonSegment::Descending);
  EXPECT_EQ(segmentAtArc(spans, 381), ColonSegment::SplenicFlexure);
  EXPECT_EQ(segmentAtArc(spans, 421), ColonSegment::Transverse);
  EXPECT_EQ(segmentAtArc(spans, 640), ColonSegment::HepaticFlexure);
  EXPECT_EQ(segmentAtArc(spans, 700), ColonSegment::Ascending);
  EXPECT_EQ(segmentAtArc(spans, 721), ColonSegment::Cecum);
}

TEST(ColonSegments, AMissingFlexureLeavesItsStretchUndetermined) {
  const auto noSplenic = colonSegmentSpans(landmarksAt(1500, std::nullopt, 1300), 1500);
  expectCovers(noSplenic, 1500);
  EXPECT_EQ(segmentAtArc(noSplenic, 100), ColonSegment::Rectum);
  EXPECT_EQ(segmentAtArc(noSplenic, 600), ColonSegment::Undetermined);
  EXPECT_EQ(segmentAtArc(noSplenic, 1300), ColonSegment::HepaticFlexure);
  EXPECT_EQ(segmentAtArc(noSplenic, 1400), ColonSegment::Ascending);

  const auto noHepatic = colonSegmentSpans(landmarksAt(1500, 800, std::nullopt), 1500);
  EXPECT_EQ(segmentAtArc(noHepatic, 600), ColonSegment::Descending);
  EXPECT_EQ(segmentAtArc(noHepatic, 1000), ColonSegment::Undetermined);
  EXPECT_EQ(segmentAtArc(noHepatic, 1480), ColonSegment::Cecum);

  const auto none = colonSegmentSpans(landmarksAt(1500, std::nullopt, std::nullopt), 1500);
  ASSERT_EQ(none.size(), 3u);
  EXPECT_EQ(none[0].segment, ColonSegment::Rectum);
  EXPECT_EQ(none[1].segment, ColonSegment::Undetermined);
  EXPECT_EQ(none[2].segment, ColonSegment::Cecum);
}

TEST(ColonSegments, OverlappingFlexureWindowsMeetAtTheirMidpoint) {
  const auto spans = colonSegmentSpans(landmarksAt(1500, 800, 850), 1500);
  expectCovers(spans, 1500);
  EXPECT_EQ(segmentAtArc(spans, 824), ColonSegment::SplenicFlexure);
  EXPECT_EQ(segmentAtArc(spans, 826), ColonSegment::HepaticFlexure);
  for (const ColonSegmentSpan& s : spans) EXPECT_NE(s.segment, ColonSegment::Transverse);
}

TEST(ColonSegments, NamesRoundTrip) {
  for (int k = 0; k <= int(ColonSegment::Undetermined); ++k) {
    const auto s = ColonSegment(k);
    EXPECT_EQ(colonSegmentFromName(colonSegmentName(s)), s);
  }
  EXPECT_FALSE(colonSegmentFromName("caecum"));
}

TEST(ColonSegments, ProjectionGivesArcAndDistance) {
  const std::vector<glm::dvec3> path = {{0, 0, 0}, {10, 0, 0}, {10, 20, 0}};
  const PathProjection p = projectOntoPath(path, {13, 5, 0});
  EXPECT_NEAR(p.arcMm, 15.0, 1e-12);
  EXPECT_NEAR(p.offPathMm, 3.0, 1e-12);
  EXPECT_THROW(projectOntoPath({{0, 0, 0}}, {0, 0, 0}), std::invalid_argument);
}

// The phantom's truth: its centerline (rectum to caecum) and the flexures it was built around.
TEST(ColonSegments, EachPhantomPolypIsNamedAsItsConstructionSays) {
  const ColonPhantom ph = makeColonPhantom({});
  std::vector<double> truthArc(ph.centerline.size(), 0.0);
  for (size_t i = 1; i < ph.centerline.size(); ++i)
    truthArc[i] = truthArc[i - 1] + glm::length(ph.centerline[i] - ph.centerline[i - 1]);
  const double truthLength = truthArc.back();
  const std::vector<ColonLandmark> truthLandmarks = {
      {ColonLandmark::Kind::Rectum, 0.0, ph.centerline.front()},
      {ColonLandmark::Kind::SplenicFlexure, truthArc[ph.landmarks.splenicFlexure], {}},
      {ColonLandmark::Kind::HepaticFlexure, truthArc[ph.landmarks.hepaticFlexure], {}},
      {ColonLandmark::Kind::Cecum, truthLength, ph.centerline.back()}};
  const auto truthSpans = colonSegmentSpans(truthLandmarks, truthLength);

  const ColonPath path = findColonPath(ph.volume);
  ASSERT_EQ(path.landmarks.size(), 4u) << "both flexures are found on the phantom";
  // How far the path search put each flexure from the phantom's own (in the truth's arc length):
  // a boundary of the named stretches moves with its landmark, so a polyp that close to a truth
  // boundary may take either neighbour. Printed, so a better landmark search shows here.
  double landmarkShift = 0;
  for (size_t k = 1; k + 1 < path.landmarks.size(); ++k) {
    const double shift = std::abs(projectOntoPath(ph.centerline, path.landmarks[k].positionMm).arcMm -
                                  truthLandmarks[k].arcMm);
    std::cout << landmarkName(path.landmarks[k].kind) << ": found " << shift << " mm from the phantom's\n";
    landmarkShift = std::max(landmarkShift, shift);
  }
  EXPECT_LT(landmarkShift, 0.1 * truthLength);
  const double tolerance = landmarkShift + 10.0;
  std::set<ColonSegment> named;
  int exact = 0;
  for (const Polyp& polyp : ph.polyps) {
    const double arc = projectOntoPath(ph.centerline, polyp.centre).arcMm;
    const ColonSegment expected = segmentAtArc(truthSpans, arc);
    std::set<ColonSegment> accepted;
    for (double d = -tolerance; d <= tolerance; d += 1.0) accepted.insert(segmentAtArc(truthSpans, arc + d));
    const ColonLocation found = locateOnColon(path, polyp.centre);
    EXPECT_TRUE(accepted.count(found.segment))
        << "polyp at " << arc << " mm of the truth: expected " << colonSegmentName(expected) << ", named "
        << colonSegmentName(found.segment);
    exact += found.segment == expected;
    EXPECT_NEAR(found.distanceFromRectumMm, arc, 15.0);
    EXPECT_LT(found.offPathMm, 25.0);  // on the wall, about a lumen radius from the path
    named.insert(expected);
    std::cout << "polyp " << polyp.diameterMm << " mm: " << colonSegmentName(found.segment) << " at "
              << found.distanceFromRectumMm << " mm from the rectum (truth " << colonSegmentName(expected)
              << ", " << arc << " mm)\n";
  }
  std::cout << exact << " of " << ph.polyps.size() << " polyps named exactly as the truth\n";
  EXPECT_GE(named.size(), 4u) << "the phantom's polyps lie in at least four segments";
}

}  // namespace
}  // namespace corridor
