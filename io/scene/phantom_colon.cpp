#include "io/scene/phantom_colon.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <limits>
#include <stdexcept>
#include <string>

namespace corridor {
namespace {

// CT-colonography-like voxels at the default 250x150x200: 0.7 x 0.7 x 1.0 mm.
constexpr double kExtentMm[3] = {175.0, 105.0, 200.0};
constexpr double kAirHu = -1000, kWallHu = 40, kFatHu = -100, kMuscleHu = 50, kBoneHu = 650;
constexpr double kWallMm = 3.0;
constexpr double kPvHalfMm = 1.0;  // partial-volume half width, mm: about a CT point-spread function

// Rectum -> sigmoid -> descending -> flexure -> ascending -> caecum, in mm of the 175x105x200 box.
const glm::dvec3 kPathControl[] = {{88, 55, 22},  {88, 50, 42},   {115, 38, 58},  {95, 66, 78},
                                   {125, 55, 96}, {135, 50, 128}, {128, 45, 156}, {98, 40, 172},
                                   {60, 48, 164}, {42, 58, 135},  {46, 62, 100},  {44, 55, 64}};

// The second gas segment in the classic box: a capsule along y between the ascending and descending
// colon, below the transverse colon and above the sigmoid loop.
const glm::dvec3 kPocketA{87, 28, 122}, kPocketB{87, 64, 122};
constexpr double kPocketRadiusClassicMm = 13.0, kPocketRadiusCtMm = 16.0;

// CT geometry: a fixed adult abdomen (300 x 220 mm across) in the scanner's field of view.
constexpr double kBodyHalfWidthMm = 150.0, kBodyHalfDepthMm = 110.0;
constexpr double kMinFieldOfViewMm[3] = {310.0, 260.0, 250.0};

glm::dvec3 catmullRom(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2, const glm::dvec3& p3,
                      double t) {
  double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3);
}

// Dense spline through the control points, resampled at `spacing` mm of arc length.
std::vector<glm::dvec3> resampledPath(const std::vector<glm::dvec3>& control, double spacing) {
  const int n = int(control.size());
  std::vector<glm::dvec3> dense;
  for (int i = 0; i + 1 < n; ++i) {
    const glm::dvec3& p0 = control[size_t(std::max(i - 1, 0))];
    const glm::dvec3& p3 = control[size_t(std::min(i + 2, n - 1))];
    for (int s = 0; s < 200; ++s)
      dense.push_back(catmullRom(p0, control[size_t(i)], control[size_t(i + 1)], p3, s / 200.0));
  }
  dense.push_back(control.back());
  std::vector<glm::dvec3> out{dense.front()};
  double carried = 0;
  for (size_t i = 1; i < dense.size(); ++i) {
    glm::dvec3 a = dense[i - 1], b = dense[i];
    double len = glm::length(b - a);
    while (carried + len >= spacing) {
      double f = (spacing - carried) / len;
      a = a + f * (b - a);
      len = glm::length(b - a);
      carried = 0;
      out.push_back(a);
    }
    carried += len;
  }
  return out;
}

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double gaussian(uint64_t seed, uint64_t index) {
  uint64_t a = splitmix(seed * 0x100000001b3ull ^ index), b = splitmix(a);
  double u1 = (double(a >> 11) + 0.5) / 9007199254740992.0, u2 = double(b >> 11) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double smoothstep(double e0, double e1, double x) {
  double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// 1 well inside a shape with signed distance `sd` (mm, < 0 inside), 0 well outside, blurred by the
// partial-volume width.
double insideOf(double sd) {
  return 1.0 - smoothstep(-kPvHalfMm, kPvHalfMm, sd);
}

double mix(double a, double b, double t) {
  return a + (b - a) * t;
}

// sqrt(a^2 + b^2) without std::hypot's overflow care (a quarter of the CT phantom's time): the
// arguments here are millimetres.
double planarLength(double a, double b) {
  return std::sqrt(a * a + b * b);
}

// Signed distance (mm) to an axis-aligned ellipse (x/y) or ellipsoid, to first order in the
// normalised radius: exact on circles and spheres, close to the surface otherwise.
double ellipseDistance(double dx, double dy, double rx, double ry) {
  const double u = dx / rx, v = dy / ry, r = planarLength(u, v);
  if (r < 1e-9) return -std::min(rx, ry);
  return (r - 1.0) * r / planarLength(u / rx, v / ry);
}

double ellipsoidDistance(const glm::dvec3& d, const glm::dvec3& radii) {
  const glm::dvec3 u = d / radii;
  const double r = glm::length(u);
  if (r < 1e-9) return -std::min({radii.x, radii.y, radii.z});
  return (r - 1.0) * r / glm::length(u / radii);
}

double capsuleDistance(const glm::dvec3& p, const GasPocket& c) {
  const glm::dvec3 ab = c.b - c.a;
  const double t = std::clamp(glm::dot(p - c.a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (c.a + t * ab)) - c.radiusMm;
}

// Tissue at a world point before the colon is carved in, and whether it lies in the air around the body.
struct Tissue {
  double hu = kFatHu;
  bool outside = false;       // the outside-air blend applies
  double outsideBlend = 0.0;  // 0: body, 1: air
};

// The classic layout: an elliptical abdomen of fat with a muscle rim and a spine; air outside.
Tissue classicTissue(const glm::dvec3& w) {
  Tissue t;
  double ex = (w.x - 87.5) / 86.0, ey = (w.y - 52.5) / 51.5;
  double body = std::sqrt(ex * ex + ey * ey);
  double hu = kFatHu;
  hu += (kMuscleHu - kFatHu) * smoothstep(0.88, 0.9, body);
  double spine = std::hypot(w.x - 87.5, w.y - 96.0) - 7.0;
  hu += (kBoneHu - hu) * (1.0 - smoothstep(-kPvHalfMm, kPvHalfMm, spine));
  t.hu = hu;
  if (body > 1.0) {
    t.outside = true;
    t.outsideBlend = smoothstep(1.0, 1.01, body);
  }
  return t;
}

// The CT-geometry abdomen, centred (cx, cy) in x/y; the patient lies on the table (posterior = +y,
// as in DICOM's LPS frame; +x is the patient's left).
struct CtAbdomen {
  double cx = 0, cy = 0, heightMm = 0;
  double halfWidthMm = kBodyHalfWidthMm, halfDepthMm = kBodyHalfDepthMm;
  double tableSide = 1.0;  // +1: the table under the back (supine); -1: under the belly (prone)

  Tissue at(const glm::dvec3& w) const {
    constexpr double kSkinHu = 30, kSubcutaneousFatHu = -105, kVisceralFatHu = -90, kAbdominalMuscleHu = 45;
    constexpr double kBackMuscleHu = 55, kPsoasHu = 50, kLiverHu = 60, kCorticalHu = 750, kTrabecularHu = 220;
    constexpr double kDiscHu = 80, kCsfHu = 15;
    const double dx = w.x - cx, dy = w.y - cy;
    Tissue t;
    const double skin = ellipseDistance(dx, dy, halfWidthMm, halfDepthMm);  // < 0 inside
    if (skin >= kPvHalfMm) {
      // Clear of the body: all air (the outside blend is 1, so the body's tissue would not count).
      t.hu = kAirHu;
      t.outside = true;
      t.outsideBlend = 1.0;
      addTable(dx, dy, t);
      return t;
    }
    const double depth = -skin;
    // Subcutaneous fat thicker at the flanks, then the muscle wall, then visceral fat.
    const double u = dx / halfWidthMm, v = dy / halfDepthMm;
    const double flank = (u * u) / (u * u + v * v + 1e-12);
    const double fatMm = 12.0 + 10.0 * flank;
    double hu = kSkinHu;
    hu = mix(hu, kSubcutaneousFatHu, smoothstep(-kPvHalfMm, kPvHalfMm, depth - 2.0));
    hu = mix(hu, kAbdominalMuscleHu, smoothstep(-kPvHalfMm, kPvHalfMm, depth - 2.0 - fatMm));
    hu = mix(hu, kVisceralFatHu, smoothstep(-kPvHalfMm, kPvHalfMm, depth - 11.0 - fatMm));
    // Back muscles either side of the spinous process, psoas muscles widening towards the pelvis.
    for (double side : {-1.0, 1.0}) {
      hu = mix(hu, kBackMuscleHu, insideOf(ellipseDistance(dx - side * 32.0, dy - 78.0, 24.0, 15.0)));
      const double psoasMm = 6.0 + 14.0 * (1.0 - std::clamp(w.z / heightMm, 0.0, 1.0));
      hu = mix(hu, kPsoasHu, insideOf(planarLength(dx - side * 38.0, dy - 40.0) - psoasMm));
    }
    // Liver under the right diaphragm, at the top of the scan.
    hu = mix(hu, kLiverHu,
             insideOf(ellipsoidDistance(glm::dvec3(dx + 75.0, dy + 5.0, w.z - heightMm - 10.0),
                                        glm::dvec3(65.0, 70.0, 75.0))));
    // Spine: vertebral bodies (cortical shell, trabecular core, discs every 34 mm), the spinal canal
    // in its neural arch, and the spinous process.
    const double vertebra = ellipseDistance(dx, dy - 46.0, 21.0, 17.0);
    const double discPhase = std::fmod(std::fabs(w.z), 34.0) - 17.0;
    const double core = std::fabs(discPhase) < 4.0 ? kDiscHu : kTrabecularHu;
    hu = mix(hu, kCorticalHu, insideOf(vertebra));
    hu = mix(hu, core, insideOf(vertebra + 2.0));
    const double canal = planarLength(dx, dy - 70.0);
    hu = mix(hu, kCorticalHu, insideOf(canal - 11.0));
    hu = mix(hu, kCsfHu, insideOf(canal - 7.0));
    hu = mix(hu, kCorticalHu, insideOf(ellipseDistance(dx, dy - 84.0, 4.0, 9.0)));
    t.hu = hu;
    if (skin > -kPvHalfMm) {
      t.outside = true;
      t.outsideBlend = smoothstep(-kPvHalfMm, kPvHalfMm, skin);
      addTable(dx, dy, t);
    }
    return t;
  }

  // The table under the patient, narrower than the field of view.
  void addTable(double dx, double dy, Tissue& t) const {
    constexpr double kTableHu = 150;
    const double table =
        std::max(std::fabs(dy - tableSide * (halfDepthMm + 10.0)) - 4.0, std::fabs(dx) - 140.0);
    if (table < kPvHalfMm) {
      t.hu = mix(kAirHu + (t.hu - kAirHu) * (1.0 - t.outsideBlend), kTableHu, insideOf(table));
      t.outsideBlend = 0.0;
    }
  }
};

// Where the colon and the pocket lie: the classic box as it is, or mapped into the CT abdomen.
struct Layout {
  bool ct = false;
  glm::dvec3 scale{1.0}, offset{0.0};  // CT: world = offset + (classic - (87.5, 52.5, 22)) * scale
  std::vector<glm::dvec3> control;
  GasPocket pocket;
  CtAbdomen abdomen;

  glm::dvec3 map(const glm::dvec3& classic) const {
    return ct ? offset + (classic - glm::dvec3(87.5, 52.5, 22.0)) * scale : classic;
  }
  glm::dvec3 unmap(const glm::dvec3& world) const {
    return ct ? (world - offset) / scale + glm::dvec3(87.5, 52.5, 22.0) : world;
  }
  // The prone deformation in world mm (identity supine), and its Jacobian by central differences.
  bool prone = false;
  glm::dvec3 deform(const glm::dvec3& world) const {
    return prone ? map(proneDeformation(unmap(world))) : world;
  }
  glm::dmat3 jacobian(const glm::dvec3& world) const {
    glm::dmat3 j(1.0);
    if (!prone) return j;
    constexpr double h = 0.01;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 e(0.0);
      e[a] = h;
      j[a] = (deform(world + e) - deform(world - e)) / (2.0 * h);
    }
    return j;
  }
};

Layout makeLayout(const Volume& vol, bool ct, bool prone) {
  Layout l;
  l.ct = ct;
  l.prone = prone;
  if (ct) {
    const glm::dvec3 extent = glm::dvec3(vol.dims) * vol.spacing;
    l.abdomen.cx = 0.5 * extent.x;
    l.abdomen.cy = 0.5 * extent.y - 5.0;
    l.abdomen.heightMm = extent.z;
    if (prone) {
      // Lying on the belly: the abdomen flattened antero-posteriorly, the table on the anterior side.
      l.abdomen.halfDepthMm = kBodyHalfDepthMm - 10.0;
      l.abdomen.halfWidthMm = kBodyHalfWidthMm + 5.0;
      l.abdomen.tableSide = -1.0;
    }
    // Spread the colon over the abdomen: across to 65 mm inside the skin, in front of the spine,
    // from 35 mm above the bottom of the scan to 105 mm below its top.
    l.scale = glm::dvec3((kBodyHalfWidthMm - 65.0) / 47.5, 1.5, (extent.z - 140.0) / 150.0);
    l.offset = glm::dvec3(l.abdomen.cx, l.abdomen.cy - 15.0, 35.0);
  }
  for (const glm::dvec3& p : kPathControl) l.control.push_back(l.map(p));
  l.pocket.a = l.map(prone ? proneDeformation(kPocketA) : kPocketA);
  l.pocket.b = l.map(prone ? proneDeformation(kPocketB) : kPocketB);
  l.pocket.radiusMm = ct ? kPocketRadiusCtMm : kPocketRadiusClassicMm;
  return l;
}

// Tagged fluid along the 1 mm path: which pool each path point belongs to (-1 none), and how
// collapsed the lumen is there (0 open .. 1 filled with soft tissue).
struct TaggedLayout {
  glm::dvec3 gravity{0.0};
  std::vector<int> poolOf;
  std::vector<double> collapse;
  struct Pool {
    size_t first = 0, last = 0, lowest = 0;
    double level = 0, hu = 0;
  };
  std::vector<Pool> pools;
  double collapseFrom = 0, collapseTo = 0;  // arc mm
};

constexpr double kCollapseRampMm = 3.0;

// Pools collect at the path's dependent low points (local maxima of depth along gravity, away from the
// ends and the collapsed section); each fills its stretch up to a level `depthFraction` of the lumen
// diameter above its lowest wall, and reaches along the path as far as the lumen dips below that level.
TaggedLayout makeTaggedLayout(const TaggedFluidOptions& opt, const std::vector<glm::dvec3>& path,
                              const std::vector<double>& arc, const std::vector<double>& radius,
                              const std::vector<size_t>& polypIndex = {}) {
  TaggedLayout t;
  const size_t np = path.size();
  t.gravity = gravityDirection(opt.position);
  t.poolOf.assign(np, -1);
  t.collapse.assign(np, 0.0);
  // The collapsed section: supine in the transverse colon's first half, prone in the descending
  // colon, clear of polyps and pools.
  const double total = arc.back();
  t.collapseFrom = 0.455 * total;
  if (opt.position == PatientPosition::Prone) {
    // In the descending colon, as far along the colon from every polyp as it can be.
    double bestClearance = -1;
    for (double from = 0.2 * total; from + opt.collapsedMm <= 0.42 * total; from += 1.0) {
      double clearance = std::numeric_limits<double>::infinity();
      for (size_t i : polypIndex)
        clearance = std::min(clearance, std::max({from - arc[i], arc[i] - from - opt.collapsedMm, 0.0}));
      if (clearance > bestClearance) bestClearance = clearance, t.collapseFrom = from;
    }
  }
  t.collapseTo = t.collapseFrom + opt.collapsedMm;
  for (size_t i = 0; i < np; ++i)
    t.collapse[i] =
        smoothstep(t.collapseFrom - kCollapseRampMm, t.collapseFrom + kCollapseRampMm, arc[i]) *
        (1.0 - smoothstep(t.collapseTo - kCollapseRampMm, t.collapseTo + kCollapseRampMm, arc[i]));
  std::vector<double> depth(np);
  for (size_t i = 0; i < np; ++i) depth[i] = glm::dot(t.gravity, path[i]);
  constexpr double kWindowMm = 40.0, kFoldPeriod = 22.0;
  for (size_t i = 0; i < np && t.pools.size() < 2; ++i) {
    if (arc[i] < kWindowMm || arc[i] > total - 20.0 || t.collapse[i] > 0) continue;
    bool lowest = true;
    for (size_t j = 0; j < np && lowest; ++j)
      if (std::fabs(arc[j] - arc[i]) <= kWindowMm && j != i && depth[j] >= depth[i]) lowest = false;
    if (!lowest) continue;
    // Centre the pool's lowest point between two folds, where its polyp sits.
    const double want = (std::floor(arc[i] / kFoldPeriod) + 0.5) * kFoldPeriod;
    const size_t m = std::min(size_t(std::lower_bound(arc.begin(), arc.end(), want) - arc.begin()), np - 1);
    TaggedLayout::Pool pool;
    pool.lowest = m;
    pool.level = depth[m] + radius[m] - opt.depthFraction * 2.0 * radius[m];
    pool.hu = opt.fluidHu[t.pools.size()];
    auto wet = [&](size_t c) { return t.collapse[c] == 0 && depth[c] + radius[c] + 1.0 > pool.level; };
    pool.first = pool.last = m;
    while (pool.first > 0 && wet(pool.first - 1)) --pool.first;
    while (pool.last + 1 < np && wet(pool.last + 1)) ++pool.last;
    for (size_t c = pool.first; c <= pool.last; ++c) t.poolOf[c] = int(t.pools.size());
    t.pools.push_back(pool);
    i = pool.last;
  }
  return t;
}

size_t nearestIndex(const std::vector<glm::dvec3>& points, const glm::dvec3& p) {
  size_t best = 0;
  for (size_t i = 1; i < points.size(); ++i)
    if (glm::length(points[i] - p) < glm::length(points[best] - p)) best = i;
  return best;
}

}  // namespace

glm::dvec3 gravityDirection(PatientPosition position) {
  switch (position) {
    case PatientPosition::Supine:
      return {0.0, 1.0, 0.0};
    case PatientPosition::Prone:
      return {0.0, -1.0, 0.0};
  }
  return {0.0, 1.0, 0.0};
}

const char* positionName(PatientPosition position) {
  return position == PatientPosition::Prone ? "prone" : "supine";
}

glm::dvec3 proneDeformation(const glm::dvec3& p) {
  constexpr double cx = 87.5, cy = 52.5;
  const double w = smoothstep(125.0, 160.0, p.z) * std::exp(-((p.x - cx) / 28.0) * ((p.x - cx) / 28.0));
  return {cx + 1.04 * (p.x - cx), cy + 0.85 * (p.y - cy) - 3.0 - 8.0 * w, p.z - 10.0 * w};
}

double GasPocket::volumeMl() const {
  const double r = radiusMm;
  return (M_PI * r * r * glm::length(b - a) + 4.0 / 3.0 * M_PI * r * r * r) / 1000.0;
}

double GasPocket::lengthMm() const {
  return glm::length(b - a) + 2.0 * radiusMm;
}

ColonPhantom makeColonPhantom(const ColonPhantomOptions& opt) {
  const glm::ivec3 d = opt.dims;
  // The generator holds 10 bytes per voxel while it works: 1024^3 would need 10 GiB, so cap the total.
  if (d.x < 8 || d.y < 8 || d.z < 8 || d.x > 1024 || d.y > 1024 || d.z > 1024 ||
      double(d.x) * d.y * d.z > double(1u << 28))
    throw std::invalid_argument("phantom dims must each lie in 8..1024, at most 2^28 voxels in all");
  ColonPhantom ph;
  Volume& vol = ph.volume;
  vol.dims = d;
  if (opt.spacingMm) {
    const glm::dvec3 s = *opt.spacingMm;
    if (!(s.x > 0 && s.y > 0 && s.z > 0) || !std::isfinite(s.x + s.y + s.z))
      throw std::invalid_argument("phantom spacing must be positive");
    const glm::dvec3 extent = glm::dvec3(d) * s;
    for (int a = 0; a < 3; ++a)
      if (extent[a] < kMinFieldOfViewMm[a])
        throw std::invalid_argument(
            "the CT-geometry phantom needs a field of view of at least 310 x 260 x 250 mm; " +
            std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) +
            " voxels at this spacing give " + std::to_string(int(extent.x)) + " x " +
            std::to_string(int(extent.y)) + " x " + std::to_string(int(extent.z)) + " mm");
    vol.spacing = s;
  } else {
    vol.spacing = glm::dvec3(kExtentMm[0] / d.x, kExtentMm[1] / d.y, kExtentMm[2] / d.z);
  }
  vol.origin = glm::dvec3(0.0);
  vol.hu.assign(vol.voxelCount(), int16_t(kAirHu));
  ph.ctGeometry = bool(opt.spacingMm);
  const bool tagged = opt.tagging.enabled;
  const bool prone = tagged && opt.tagging.position == PatientPosition::Prone;
  ph.position = prone ? PatientPosition::Prone : PatientPosition::Supine;
  const Layout layout = makeLayout(vol, ph.ctGeometry, prone);
  if (opt.gasPocket) ph.gasPocket = layout.pocket;

  // Centerline at 1 mm with a rotation-minimising frame for the fold and polyp angles. Everything is
  // placed on the supine colon first; prone, it is then moved by the deformation (below).
  std::vector<glm::dvec3> path = resampledPath(layout.control, 1.0);
  const std::vector<glm::dvec3> supinePath = path;
  const size_t np = path.size();
  std::vector<glm::dvec3> tangent(np), normal(np), binormal(np);
  std::vector<double> radius(np), arc(np, 0.0);
  for (size_t i = 0; i < np; ++i) {
    glm::dvec3 a = path[i > 0 ? i - 1 : 0], b = path[std::min(i + 1, np - 1)];
    tangent[i] = glm::normalize(b - a);
    if (i > 0) arc[i] = arc[i - 1] + glm::length(path[i] - path[i - 1]);
  }
  normal[0] = glm::normalize(glm::cross(tangent[0], glm::dvec3(1, 0, 0)));
  for (size_t i = 0; i < np; ++i) {
    if (i > 0) normal[i] = glm::normalize(normal[i - 1] - glm::dot(normal[i - 1], tangent[i]) * tangent[i]);
    binormal[i] = glm::cross(tangent[i], normal[i]);
    // Lumen 27..36 mm wide, narrower in the rectum-sigmoid and widest in the caecum.
    double s = arc[i] / arc.back();
    radius[i] = 13.5 + 2.5 * (0.5 + 0.5 * std::sin(2.0 * M_PI * 3.0 * s + 1.0)) + 2.0 * s;
  }
  const double totalArc = arc.back();

  // Polyps of 5-10 mm on the wall, away from folds (half way between two of them).
  const double polypAt[] = {0.18, 0.37, 0.55, 0.72, 0.9};
  const double polypDiam[] = {6, 8, 10, 5, 7};
  const double polypAngle[] = {0.3, 2.2, 4.1, 1.2, 5.3};
  constexpr double kFoldPeriod = 22.0;
  std::vector<size_t> polypIndex;
  for (int p = 0; p < 5; ++p) {
    double want = polypAt[p] * totalArc;
    want = (std::floor(want / kFoldPeriod) + 0.5) * kFoldPeriod;  // centred between folds
    size_t i = size_t(std::lower_bound(arc.begin(), arc.end(), want) - arc.begin());
    i = std::min(i, np - 1);
    glm::dvec3 dir = std::cos(polypAngle[p]) * normal[i] + std::sin(polypAngle[p]) * binormal[i];
    ph.polyps.push_back({path[i] + (radius[i] - 0.3 * polypDiam[p]) * dir, polypDiam[p]});
    polypIndex.push_back(i);
  }

  TaggedLayout tl;
  if (tagged) {
    // The submerged polyps are placed by the supine pools, prone too: one colon, one set of polyps.
    TaggedFluidOptions supine = opt.tagging;
    supine.position = PatientPosition::Supine;
    const TaggedLayout supineLayout = makeTaggedLayout(supine, path, arc, radius);
    ph.taggedFluid = true;
    // One polyp on the dependent wall at each pool's lowest point, wholly under the fluid.
    const double submergedDiam[] = {8.0, 7.0};
    for (size_t k = 0; k < supineLayout.pools.size(); ++k) {
      const TaggedLayout::Pool& pool = supineLayout.pools[k];
      // At the pool's lowest point, or a fold period along it when another polyp is close.
      size_t i = pool.lowest;
      for (const double shift : {0.0, -kFoldPeriod, kFoldPeriod}) {
        const double at = double(pool.lowest) + shift;
        if (at < double(pool.first) || at > double(pool.last)) continue;
        bool clear = true;
        for (const Polyp& p : ph.polyps) clear = clear && glm::length(p.centre - path[size_t(at)]) > 25.0;
        if (clear) {
          i = size_t(at);
          break;
        }
      }
      const glm::dvec3 g = supineLayout.gravity;
      const glm::dvec3 down = glm::normalize(g - glm::dot(g, tangent[i]) * tangent[i]);
      ph.polyps.push_back({path[i] + (radius[i] - 0.3 * submergedDiam[k]) * down, submergedDiam[k]});
      polypIndex.push_back(i);
    }
  }
  if (prone) {
    // The same colon, moved: each centerline point by the deformation, each direction across the
    // lumen (the frame, a polyp's offset) by its Jacobian, kept across the moved centerline and at its
    // length, so a polyp stays at its distance from the axis and at its place among the folds.
    std::vector<glm::dmat3> jac(np);
    for (size_t i = 0; i < np; ++i) jac[i] = layout.jacobian(path[i]);
    const auto across = [&](size_t i, const glm::dvec3& v, const glm::dvec3& t) {
      glm::dvec3 m = jac[i] * v;
      m -= glm::dot(m, t) * t;
      return glm::normalize(m) * glm::length(v);
    };
    for (size_t i = 0; i < np; ++i) path[i] = layout.deform(supinePath[i]);
    for (size_t i = 0; i < np; ++i) {
      glm::dvec3 a = path[i > 0 ? i - 1 : 0], b = path[std::min(i + 1, np - 1)];
      tangent[i] = glm::normalize(b - a);
      normal[i] = across(i, normal[i], tangent[i]);
      binormal[i] = glm::cross(tangent[i], normal[i]);
    }
    for (size_t p = 0; p < ph.polyps.size(); ++p) {
      const size_t i = polypIndex[p];
      ph.polyps[p].centre = path[i] + across(i, ph.polyps[p].centre - supinePath[i], tangent[i]);
    }
  }
  for (size_t p = 0; p < ph.polyps.size(); ++p) ph.polyps[p].centerlineIndex = polypIndex[p] / 2;
  if (tagged) {
    tl = makeTaggedLayout(opt.tagging, path, arc, radius, polypIndex);
    ph.gravity = tl.gravity;
    for (size_t p = 0; p < ph.polyps.size(); ++p) {
      const int pool = tl.poolOf[polypIndex[p]];
      const double top = glm::dot(tl.gravity, ph.polyps[p].centre) - 0.5 * ph.polyps[p].diameterMm;
      ph.polyps[p].submerged = pool >= 0 && top > tl.pools[size_t(pool)].level + kPvHalfMm;
    }
  }
  const bool lumenTruth = tagged && opt.tagging.lumenTruth;
  if (lumenTruth) ph.lumenTruth.assign(vol.voxelCount(), 0);
  // Tagged fluid per pool and z-slice, mm^3, summed in a fixed order afterwards.
  std::vector<double> fluidPerSlice(tagged ? tl.pools.size() * size_t(d.z) : 0, 0.0);

  // Nearest centerline point per voxel within reach of the wall: splat each point's neighbourhood,
  // each task owning whole z-slices so the result does not depend on scheduling.
  const double reach = 30.0;
  std::vector<float> bestDist(vol.voxelCount(), std::numeric_limits<float>::infinity());
  std::vector<int32_t> bestIndex(vol.voxelCount(), -1);
  tbb::parallel_for(tbb::blocked_range<int>(0, d.z, 4), [&](const tbb::blocked_range<int>& r) {
    for (size_t i = 0; i < np; ++i) {
      glm::dvec3 lo = glm::floor(vol.voxelOf(path[i] - reach)), hi = glm::ceil(vol.voxelOf(path[i] + reach));
      int z0 = std::max(int(lo.z), r.begin()), z1 = std::min(int(hi.z), r.end() - 1);
      int y0 = std::max(int(lo.y), 0), y1 = std::min(int(hi.y), d.y - 1);
      int x0 = std::max(int(lo.x), 0), x1 = std::min(int(hi.x), d.x - 1);
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            glm::dvec3 w = vol.worldOf(glm::dvec3(x, y, z));
            float dist = float(glm::length(w - path[i]));
            size_t v = vol.index(x, y, z);
            if (dist < bestDist[v]) {
              bestDist[v] = dist;
              bestIndex[v] = int32_t(i);
            }
          }
    }
  });

  const double pvHalf = kPvHalfMm;
  tbb::parallel_for(tbb::blocked_range<int>(0, d.z), [&](const tbb::blocked_range<int>& r) {
    for (int z = r.begin(); z != r.end(); ++z)
      for (int y = 0; y < d.y; ++y)
        for (int x = 0; x < d.x; ++x) {
          const size_t v = vol.index(x, y, z);
          const glm::dvec3 w = vol.worldOf(glm::dvec3(x, y, z));
          const Tissue tissue = layout.ct ? layout.abdomen.at(w) : classicTissue(w);
          double hu = tissue.hu;
          if (ph.gasPocket) {
            // The pocket: gas inside a wall like the colon's, carved into the tissue.
            const double sd = capsuleDistance(w, *ph.gasPocket);
            if (sd < kWallMm + pvHalf) {
              double wall = kAirHu + (kWallHu - kAirHu) * smoothstep(-pvHalf, pvHalf, sd);
              double outer = smoothstep(kWallMm - pvHalf, kWallMm + pvHalf, sd);
              hu = wall * (1.0 - outer) + hu * outer;
            }
          }
          if (int32_t i = bestIndex[v]; i >= 0) {
            const size_t c = size_t(i);
            glm::dvec3 rel = w - path[c];
            double theta = std::atan2(glm::dot(rel, binormal[c]), glm::dot(rel, normal[c]));
            // Haustral folds: semilunar ridges every 22 mm, three sectors, staggered; none in the rectum.
            double phase = std::fmod(arc[c], kFoldPeriod) - 0.5 * kFoldPeriod;
            int foldNo = int(std::floor(arc[c] / kFoldPeriod));
            double sector = std::cos(3.0 * theta + 1.7 * foldNo);
            double fold = arc[c] < 45.0 ? 0.0
                                        : 0.42 * radius[c] * std::exp(-phase * phase / (2.0 * 1.6 * 1.6)) *
                                              smoothstep(-0.3, 0.5, sector);
            double sd = bestDist[v] - (radius[c] - fold);  // < 0 inside the lumen
            // What fills the lumen: gas; with tagging, fluid below a pool's level (blurred by the
            // partial volume, so a thin soft-tissue-HU layer lies between them) and soft tissue
            // where the colon is collapsed.
            double content = kAirHu;
            double fluid = 0, collapse = 0;
            if (tagged) {
              if (const int pool = tl.poolOf[c]; pool >= 0) {
                const TaggedLayout::Pool& pl = tl.pools[size_t(pool)];
                fluid = smoothstep(-pvHalf, pvHalf, glm::dot(tl.gravity, w) - pl.level);
                content = mix(kAirHu, pl.hu, fluid);
              }
              collapse = tl.collapse[c];
              content = mix(content, opt.tagging.collapsedHu, collapse);
            }
            const double s = smoothstep(-pvHalf, pvHalf, sd);
            double wall = content + (kWallHu - content) * s;
            double outer = smoothstep(kWallMm - pvHalf, kWallMm + pvHalf, sd);
            hu = wall * (1.0 - outer) + hu * outer;
            if (tagged) {
              double fluidFraction = fluid * (1.0 - collapse) * (1.0 - s);
              // The truth lumen: the noiseless volume with gas in place of the fluid, below -800 HU.
              const double open = mix(kAirHu, opt.tagging.collapsedHu, collapse);
              double clean = (open + (kWallHu - open) * s) * (1.0 - outer) + tissue.hu * outer;
              for (const Polyp& p : ph.polyps) {
                double in = 1.0 - smoothstep(-pvHalf, pvHalf, glm::length(w - p.centre) - 0.5 * p.diameterMm);
                fluidFraction *= 1.0 - in;
                clean += (kWallHu - clean) * in;
              }
              if (fluidFraction > 0)
                fluidPerSlice[size_t(tl.poolOf[c]) * size_t(d.z) + size_t(z)] += fluidFraction;
              if (lumenTruth && sd < kPvHalfMm && clean < -800)
                ph.lumenTruth[v] = fluidFraction > 0.5 * (1.0 - s) ? 2 : 1;
            }
          }
          for (const Polyp& p : ph.polyps) {
            double dp = glm::length(w - p.centre) - 0.5 * p.diameterMm;
            double in = 1.0 - smoothstep(-pvHalf, pvHalf, dp);
            if (in > 0) hu = hu + (kWallHu - hu) * in;
          }
          if (tissue.outside) hu = kAirHu + (hu - kAirHu) * (1.0 - tissue.outsideBlend);
          hu += opt.noiseHu * gaussian(opt.seed, v);
          vol.hu[v] = int16_t(std::lround(std::clamp(hu, -1024.0, 3071.0)));
        }
  });

  // Published centerline: every 2 mm, trimmed to the lumen's interior.
  for (size_t i = 0; i < np; i += 2) {
    ph.centerline.push_back(path[i]);
    ph.lumenRadiusMm.push_back(radius[i]);
  }
  const size_t last = ph.centerline.size() - 1;
  ph.landmarks.rectum = 0;
  ph.landmarks.caecum = last;
  // The flexures by the supine colon's control points; prone they are the same material points.
  std::vector<glm::dvec3> supineCenterline;
  for (size_t i = 0; i < np; i += 2) supineCenterline.push_back(supinePath[i]);
  ph.landmarks.splenicFlexure = nearestIndex(supineCenterline, layout.control[6]);
  ph.landmarks.hepaticFlexure = nearestIndex(supineCenterline, layout.control[8]);
  if (tagged) {
    // Path indices (1 mm) to the published centerline's (every second one), inside the span.
    auto span = [&](size_t first, size_t last1mm) {
      PathSpan out;
      out.firstIndex = std::min((first + 1) / 2, last);
      out.lastIndex = std::min(last1mm / 2, last);
      out.fromMm = arc[2 * out.firstIndex];
      out.toMm = arc[2 * out.lastIndex];
      return out;
    };
    const double voxelMm3 = vol.spacing.x * vol.spacing.y * vol.spacing.z;
    for (size_t k = 0; k < tl.pools.size(); ++k) {
      const TaggedLayout::Pool& pl = tl.pools[k];
      FluidPool pool;
      pool.span = span(pl.first, pl.last);
      pool.lowestIndex = std::min(pl.lowest / 2, last);
      pool.levelMm = pl.level;
      pool.fluidHu = pl.hu;
      for (int z = 0; z < d.z; ++z) pool.ml += fluidPerSlice[k * size_t(d.z) + size_t(z)];
      pool.ml *= voxelMm3 / 1000.0;
      ph.fluidMl += pool.ml;
      ph.pools.push_back(pool);
    }
    // The gap: where the lumen is more than half filled with tissue.
    size_t g0 = np, g1 = 0;
    for (size_t i = 0; i < np; ++i)
      if (tl.collapse[i] >= 0.5) g0 = std::min(g0, i), g1 = std::max(g1, i);
    if (g0 <= g1) {
      ph.collapsed = span(g0, g1);
      ph.collapsed->firstIndex = g0 / 2;
      ph.collapsed->lastIndex = std::min((g1 + 1) / 2, last);
      ph.collapsed->fromMm = arc[2 * ph.collapsed->firstIndex];
      ph.collapsed->toMm = arc[2 * ph.collapsed->lastIndex];
      ph.lumenSegments.push_back(span(0, g0 > 0 ? g0 - 1 : 0));
      ph.lumenSegments.push_back(span(g1 + 1, np - 1));
    } else {
      ph.lumenSegments.push_back(span(0, np - 1));
    }
  }
  return ph;
}

}  // namespace corridor
