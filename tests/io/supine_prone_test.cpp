// Supine and prone: the prone phantom (the same colon, deformed, fluid on the other side, the collapsed
// section elsewhere) and the correspondence of two whole-colon paths (io/lumen/path_correspondence.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "io/lumen/colon_path.h"
#include "io/lumen/electronic_cleansing.h"
#include "io/lumen/path_correspondence.h"
#include "io/scene/flight_path.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/phantom_truth.h"

namespace corridor {
namespace {

int16_t huAt(const Volume& v, const glm::dvec3& world) {
  const glm::ivec3 p = glm::clamp(glm::ivec3(glm::round(v.voxelOf(world))), glm::ivec3(0), v.dims - 1);
  return v.at(p.x, p.y, p.z);
}

ColonPhantom phantom(PatientPosition position, bool ct = false) {
  ColonPhantomOptions o;
  o.tagging.enabled = true;
  o.tagging.position = position;
  if (ct) {
    o.dims = {128, 128, 108};
    o.spacingMm = glm::dvec3(2.6, 2.6, 4.0);
  } else {
    o.dims = {125, 75, 100};
  }
  return makeColonPhantom(o);
}

// Distance from a point to the polyline.
double distanceToPath(const std::vector<glm::dvec3>& path, const glm::dvec3& p) {
  return placeOnPath(path, p).distanceMm;
}

TEST(PronePhantom, IsTheSameColonMovedWithItsPolypsAndLandmarks) {
  for (const bool ct : {false, true}) {
    const ColonPhantom sup = phantom(PatientPosition::Supine, ct), pro = phantom(PatientPosition::Prone, ct);
    EXPECT_EQ(sup.position, PatientPosition::Supine);
    EXPECT_EQ(pro.position, PatientPosition::Prone);
    ASSERT_EQ(sup.centerline.size(), pro.centerline.size());
    ASSERT_EQ(sup.polyps.size(), pro.polyps.size());
    ASSERT_EQ(sup.polyps.size(), 7u);
    EXPECT_EQ(sup.landmarks.splenicFlexure, pro.landmarks.splenicFlexure);
    EXPECT_EQ(sup.landmarks.hepaticFlexure, pro.landmarks.hepaticFlexure);
    // Moved: the prone centerline is not the supine one, most of all in the transverse colon.
    const size_t mid = (sup.landmarks.splenicFlexure + sup.landmarks.hepaticFlexure) / 2;
    EXPECT_GT(glm::distance(sup.centerline[mid], pro.centerline[mid]), 8.0);
    EXPECT_LT(pro.centerline[mid].z, sup.centerline[mid].z - 5.0);  // the transverse colon sags caudally
    for (size_t i = 0; i < sup.polyps.size(); ++i) {
      const Polyp &a = sup.polyps[i], &b = pro.polyps[i];
      EXPECT_EQ(a.centerlineIndex, b.centerlineIndex);
      EXPECT_EQ(a.diameterMm, b.diameterMm);
      // The same distance from the colon's axis in both: the polyp moved with its wall.
      EXPECT_NEAR(distanceToPath(sup.centerline, a.centre), distanceToPath(pro.centerline, b.centre), 1.5);
      // And it is polyp tissue in both volumes.
      EXPECT_GT(huAt(sup.volume, a.centre), -100) << "supine polyp " << i;
      EXPECT_GT(huAt(pro.volume, b.centre), -100) << "prone polyp " << i;
    }
  }
}

TEST(PronePhantom, FluidPoolsAnteriorlyAndTheCollapsedSectionMoves) {
  const ColonPhantom sup = phantom(PatientPosition::Supine), pro = phantom(PatientPosition::Prone);
  EXPECT_EQ(sup.gravity, glm::dvec3(0, 1, 0));
  EXPECT_EQ(pro.gravity, glm::dvec3(0, -1, 0));
  ASSERT_FALSE(pro.pools.empty());
  EXPECT_GT(pro.fluidMl, 5.0);
  ASSERT_TRUE(sup.collapsed && pro.collapsed);
  EXPECT_GT(std::fabs(sup.collapsed->fromMm - pro.collapsed->fromMm), 60.0);
  // In each pool the fluid lies on the anterior (prone) side: a point just below the centerline on
  // the gravity side is fluid, the one the other side is gas.
  for (const FluidPool& pool : pro.pools) {
    const glm::dvec3 c = pro.centerline[pool.lowestIndex];
    const double r = pro.lumenRadiusMm[pool.lowestIndex];
    EXPECT_GT(huAt(pro.volume, c + 0.55 * r * pro.gravity), 250) << "pool at index " << pool.lowestIndex;
    EXPECT_LT(huAt(pro.volume, c - 0.6 * r * pro.gravity), -800) << "pool at index " << pool.lowestIndex;
  }
  // The supine collapsed section is open lumen prone (gas or fluid), and the other way round.
  const size_t s = (sup.collapsed->firstIndex + sup.collapsed->lastIndex) / 2;
  const size_t p = (pro.collapsed->firstIndex + pro.collapsed->lastIndex) / 2;
  EXPECT_GT(huAt(sup.volume, sup.centerline[s]), -200);
  EXPECT_LT(huAt(pro.volume, pro.centerline[s]), -800);
  EXPECT_GT(huAt(pro.volume, pro.centerline[p]), -200);
  EXPECT_LT(huAt(sup.volume, sup.centerline[p]), -800);
}

TEST(PronePhantom, APolypUnderFluidSupineIsInGasProne) {
  const ColonPhantom sup = phantom(PatientPosition::Supine), pro = phantom(PatientPosition::Prone);
  size_t hiddenThenSeen = 0;
  for (size_t i = 0; i < sup.polyps.size(); ++i) {
    if (!sup.polyps[i].submerged) continue;
    EXPECT_FALSE(pro.polyps[i].submerged) << "polyp " << i;
    // Just beyond the polyp's surface towards the lumen's axis: fluid supine, gas prone.
    const auto beyond = [](const ColonPhantom& ph, const Polyp& polyp) {
      const glm::dvec3 axis = ph.centerline[polyp.centerlineIndex];
      return polyp.centre + (0.5 * polyp.diameterMm + 2.5) * glm::normalize(axis - polyp.centre);
    };
    EXPECT_GT(huAt(sup.volume, beyond(sup, sup.polyps[i])), 250) << "polyp " << i;
    EXPECT_LT(huAt(pro.volume, beyond(pro, pro.polyps[i])), -700) << "polyp " << i;
    ++hiddenThenSeen;
  }
  EXPECT_GE(hiddenThenSeen, 2u);
}

TEST(PronePhantom, TruthNamesThePositionAndEveryLandmark) {
  const ColonPhantom pro = phantom(PatientPosition::Prone);
  const nlohmann::json j = nlohmann::json::parse(phantomTruthJson(pro));
  EXPECT_EQ(j.at("position"), "prone");
  EXPECT_TRUE(j.contains("deformation"));
  for (const char* name : {"rectum", "splenic_flexure", "hepatic_flexure", "caecum"}) {
    const nlohmann::json& l = j.at("landmarks").at(name);
    const size_t i = l.at("index");
    EXPECT_NEAR(l.at("point").at(2).get<double>(), pro.centerline.at(i).z, 1e-9);
    EXPECT_GE(l.at("arc_mm").get<double>(), 0.0);
  }
  EXPECT_EQ(j.at("polyps").size(), pro.polyps.size());
  EXPECT_EQ(j.at("polyps").at(6).at("id"), 6);
  EXPECT_EQ(nlohmann::json::parse(phantomTruthJson(phantom(PatientPosition::Supine))).at("position"),
            "supine");
}

// A curve in 3-D (a wave along x with a bend), `n` points.
std::vector<glm::dvec3> wavyPath(double stretch, const glm::dvec3& shift, int n = 400) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / (n - 1);
    // Non-uniform stretch: the second half of the curve is longer by `stretch` (in parameter).
    const double u = t < 0.5 ? t : 0.5 + (t - 0.5) * stretch;
    p.push_back(shift + glm::dvec3(300.0 * u, 40.0 * std::sin(6.0 * u), 30.0 * std::cos(4.0 * u)));
  }
  return p;
}

std::vector<ColonLandmark> landmarksAt(const std::vector<glm::dvec3>& path, std::vector<double> fractions) {
  std::vector<ColonLandmark> out;
  const ColonLandmark::Kind kinds[] = {ColonLandmark::Kind::Rectum, ColonLandmark::Kind::SplenicFlexure,
                                       ColonLandmark::Kind::HepaticFlexure, ColonLandmark::Kind::Cecum};
  const double length = pathLength(path);
  for (size_t k = 0; k < fractions.size(); ++k) {
    ColonLandmark l;
    l.kind = kinds[k];
    const size_t i = size_t(std::lround(fractions[k] * double(path.size() - 1)));
    double arc = 0;
    for (size_t j = 1; j <= i; ++j) arc += glm::length(path[j] - path[j - 1]);
    l.arcMm = fractions[k] == 1.0 ? length : arc;
    l.positionMm = path[i];
    out.push_back(l);
  }
  return out;
}

TEST(PathCorrespondence, LandmarksPinTheMapAndPointsFollowTheirPlaceOnThePath) {
  // B is A's curve moved and with its second half stretched: the landmarks at the same parameter
  // fractions are the same material points.
  const std::vector<glm::dvec3> a = wavyPath(1.0, glm::dvec3(0.0)), b = wavyPath(1.3, glm::dvec3(5, -20, 12));
  const std::vector<double> at = {0.0, 0.3, 0.7, 1.0};
  PathCorrespondenceOptions landmarksOnly;
  landmarksOnly.refineByShape = false;
  const PathCorrespondence c = correspondPaths(a, landmarksAt(a, at), b, landmarksAt(b, at), landmarksOnly);
  ASSERT_EQ(c.landmarks.size(), 4u);
  EXPECT_TRUE(c.unmatched.empty());
  for (const LandmarkMatch& m : c.landmarks) EXPECT_NEAR(c.mapArc(m.arcA), m.arcB, 1e-6);
  EXPECT_NEAR(c.mapArc(c.lengthA), c.lengthB, 1e-9);
  EXPECT_NEAR(c.mapArcBack(c.mapArc(123.0)), 123.0, 1e-6);
  // A point 10 mm off A at a landmark is carried to 10 mm off B there, turned with the path.
  const ColonLandmark la = landmarksAt(a, at)[1], lb = landmarksAt(b, at)[1];
  const glm::dvec3 dirA = directionAtArc(a, la.arcMm);
  glm::dvec3 side = glm::normalize(glm::cross(dirA, glm::dvec3(0, 0, 1)));
  const CarriedPoint carried = carryPoint(c, a, b, la.positionMm + 10.0 * side);
  EXPECT_NEAR(carried.acrossMm, 10.0, 0.2);
  EXPECT_NEAR(carried.arcB, lb.arcMm, 1.0);
  EXPECT_NEAR(glm::distance(carried.positionMm, lb.positionMm), 10.0, 0.5);
  EXPECT_NEAR(placeOnPath(b, carried.positionMm).distanceMm, 10.0, 0.5);
  // Carried back, it returns where it was.
  const CarriedPoint back = carryPoint(c, a, b, carried.positionMm, false);
  EXPECT_LT(glm::distance(back.positionMm, la.positionMm + 10.0 * side), 0.5);
}

TEST(PathCorrespondence, AMissingOrDisorderedLandmarkIsLeftOutAndTheMapStillRunsEndToEnd) {
  const std::vector<glm::dvec3> a = wavyPath(1.0, glm::dvec3(0.0)), b = wavyPath(1.2, glm::dvec3(0.0));
  std::vector<ColonLandmark> la = landmarksAt(a, {0.0, 0.3, 0.7, 1.0}),
                             lb = landmarksAt(b, {0.0, 0.3, 0.7, 1.0});
  lb.erase(lb.begin() + 2);  // B has no hepatic flexure
  PathCorrespondence c = correspondPaths(a, la, b, lb);
  EXPECT_EQ(c.landmarks.size(), 3u);
  ASSERT_EQ(c.unmatched.size(), 1u);
  EXPECT_EQ(c.unmatched[0], ColonLandmark::Kind::HepaticFlexure);
  EXPECT_NEAR(c.mapArc(c.lengthA), c.lengthB, 1e-9);
  // B's flexures the other way round (hepatic before splenic along the path): the second is out of
  // order and left out.
  lb = landmarksAt(b, {0.0, 0.7, 0.3, 1.0});
  c = correspondPaths(a, la, b, lb);
  EXPECT_EQ(c.landmarks.size(), 3u);
  EXPECT_EQ(c.unmatched.size(), 1u);
  for (double s = 0; s < c.lengthA; s += 5) EXPECT_LE(c.mapArc(s), c.mapArc(s + 5) + 1e-9);
  EXPECT_THROW(correspondPaths({glm::dvec3(0.0)}, {}, b, lb), std::invalid_argument);
}

TEST(PathCorrespondence, ShapeRefinementFindsAStretchTheLandmarksMiss) {
  // B's curve is A's with its second half stretched, and only the ends as landmarks: matching the
  // shape moves the map towards the truth; the landmarks alone put it linearly.
  const std::vector<glm::dvec3> a = wavyPath(1.0, glm::dvec3(0.0)), b = wavyPath(1.4, glm::dvec3(0.0));
  const std::vector<ColonLandmark> la = landmarksAt(a, {0.0, 1.0}), lb = landmarksAt(b, {0.0, 1.0});
  PathCorrespondenceOptions landmarksOnly;
  landmarksOnly.refineByShape = false;
  const PathCorrespondence linear = correspondPaths(a, la, b, lb, landmarksOnly),
                           warped = correspondPaths(a, la, b, lb);
  EXPECT_GT(warped.knotsA.size(), linear.knotsA.size());
  double linearError = 0, warpedError = 0;
  for (int i = 40; i < 360; i += 20) {
    // The same parameter on both curves is the same material point.
    const double arcA = placeOnPath(a, a[size_t(i)]).arcMm, arcB = placeOnPath(b, b[size_t(i)]).arcMm;
    linearError += std::fabs(linear.mapArc(arcA) - arcB);
    warpedError += std::fabs(warped.mapArc(arcA) - arcB);
  }
  EXPECT_LT(warpedError, 0.8 * linearError) << "linear " << linearError << ", warped " << warpedError;
}

// The classic phantom pair end to end, as `corridor pair` runs it: cleansed, both whole-colon paths
// smoothed, every landmark on both, and each polyp carried to the other scan within 15 mm of its truth.
TEST(SupineProne, ClassicPhantomPairCarriesEveryPolypNearItsTruth) {
  ColonPhantomOptions o;
  o.tagging.enabled = true;
  const ColonPhantom sup = makeColonPhantom(o);
  o.tagging.position = PatientPosition::Prone;
  const ColonPhantom pro = makeColonPhantom(o);
  const CleansingResult cs = cleanseTaggedFluid(sup.volume), cp = cleanseTaggedFluid(pro.volume);
  ASSERT_TRUE(cs.report.detected && cp.report.detected);
  // The path as every flight finds it (io/scene/flight_path.h): ends trimmed at the flight's clearance.
  ColonPathOptions pathOptions;
  pathOptions.endClearanceMm = kFlightWallClearanceMm;
  const ColonPath ps = findColonPath(*cs.cleansed, pathOptions),
                  pp = findColonPath(*cp.cleansed, pathOptions);
  ASSERT_EQ(ps.landmarks.size(), 4u);
  ASSERT_EQ(pp.landmarks.size(), 4u);
  PathCorrespondenceOptions options;
  options.gapsA = ps.gaps;
  options.gapsB = pp.gaps;
  const std::vector<glm::dvec3> a = smoothedPath(ps.points, ps.gaps, kPairSmoothingMm),
                                b = smoothedPath(pp.points, pp.gaps, kPairSmoothingMm);
  EXPECT_NEAR(pathLength(a), pathLength(ps.points), 0.1 * pathLength(ps.points));
  const std::vector<ColonLandmark> la = landmarksPlacedOn(a, ps.landmarks, ps.gaps),
                                   lb = landmarksPlacedOn(b, pp.landmarks, pp.gaps);
  const PathCorrespondence c = correspondPaths(a, la, b, lb, options);
  EXPECT_EQ(c.landmarks.size(), 4u);
  EXPECT_TRUE(c.unmatched.empty());
  std::vector<double> errors;
  for (size_t i = 0; i < sup.polyps.size(); ++i) {
    const double ab =
        glm::distance(carryPoint(c, a, b, sup.polyps[i].centre).positionMm, pro.polyps[i].centre);
    const double ba =
        glm::distance(carryPoint(c, a, b, pro.polyps[i].centre, false).positionMm, sup.polyps[i].centre);
    EXPECT_LT(ab, 15.0) << "polyp " << i << " supine to prone";
    EXPECT_LT(ba, 15.0) << "polyp " << i << " prone to supine";
    errors.push_back(ab);
    errors.push_back(ba);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 10.0);
  // Without the shape refinement (the landmark-stretched map alone) the worst is clearly worse.
  options.refineByShape = false;
  const PathCorrespondence linear = correspondPaths(a, la, b, lb, options);
  double linearWorst = 0;
  for (size_t i = 0; i < sup.polyps.size(); ++i)
    linearWorst = std::max(
        linearWorst,
        glm::distance(carryPoint(linear, a, b, sup.polyps[i].centre).positionMm, pro.polyps[i].centre));
  std::cout << "classic phantom pair: median " << errors[errors.size() / 2] << " mm, worst " << errors.back()
            << " mm; landmarks only: worst " << linearWorst << " mm\n";
  EXPECT_GT(linearWorst, errors.back());
}

}  // namespace
}  // namespace corridor
