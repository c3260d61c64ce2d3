#pragma once
// The built-in synthetic colon: a CT-like volume with its known centerline, in one of two layouts:
//  - classic (no spacing given): the paper's 250x150x200 voxels over a 175 x 105 x 200 mm box, a body
//    that nearly fills it;
//  - CT geometry (spacing given): a scanner's field of view, dims * spacing (512x512x430 at
//    0.65x0.65x1.0 mm is 333 x 333 x 430 mm), with an abdomen inside it: skin, subcutaneous fat,
//    the muscle wall, visceral fat, spine, psoas and back muscles, liver, the table, air around the
//    body touching the volume's x/y sides, and the colon winding through the abdomen.
// Both hold a second, separate gas segment (a gas-filled bowel loop, a capsule) unless turned off.
// With tagged fluid (opt-in; the default phantom is unchanged): pools of positive oral contrast at the
// dependent side of the lumen, a polyp submerged in one, and a collapsed section that splits the gas,
// with the truth (fluid volume, pools, lumen segments, landmarks) in the returned ColonPhantom.
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

// How the patient lies on the table; gravity pulls tagged fluid towards the dependent side. The
// phantom's frame is DICOM's LPS (+y posterior, where the spine is), so supine pulls +y, prone -y.
// Prone, the phantom is the supine colon moved by one smooth deformation (proneDeformation), with the
// table on the anterior side and, in the CT geometry, the abdomen flattened antero-posteriorly.
enum class PatientPosition { Supine, Prone };
glm::dvec3 gravityDirection(PatientPosition position);  // unit vector, world frame
const char* positionName(PatientPosition position);     // "supine", "prone"

// The prone deformation of the phantom's colon, on the classic layout's coordinates (mm of the
// 175 x 105 x 200 box; the CT layout maps them affinely into its abdomen): with c = (87.5, 52.5) the
// box's axis, x' = cx + 1.04 (x - cx) (spread across), y' = cy + 0.85 (y - cy) - 3 (flattened
// antero-posteriorly and moved anteriorly, towards the table), and the transverse colon displaced
// caudally by 10 mm and anteriorly by 8 mm under the weight w = smoothstep(125, 160, z) x
// exp(-((x - cx) / 28)^2) (1 in the middle of the transverse colon, near 0 at the flexures). Smooth
// and one to one over the box; every point of the colon's geometry (centerline, wall, folds, polyps,
// the gas pocket) moves with it, so the prone truth is exact.
glm::dvec3 proneDeformation(const glm::dvec3& classicMm);

struct TaggedFluidOptions {
  bool enabled = false;  // off: no pools, no collapsed section, no extra polyp (today's phantom)
  PatientPosition position = PatientPosition::Supine;
  // The collapsed section (collapsedMm long) lies supine in the transverse colon's first half (from
  // 45.5 % of the colon's length); prone in the descending colon (between 20 % and 42 % of it), where
  // it is farthest along the colon from any polyp: a section open in one scan, collapsed in the other.
  double fluidHu[2] = {600.0, 480.0};  // the two pools' contrast, HU (oral contrast: about +400..+700)
  double depthFraction = 0.42;         // fluid depth at a pool's lowest point, fraction of the lumen diameter
  double collapsedMm = 25.0;           // length of the collapsed section (lumen filled with soft tissue)
  double collapsedHu = 30.0;
  bool lumenTruth = false;  // also fill ColonPhantom::lumenTruth (one byte per voxel)
};

struct ColonPhantomOptions {
  glm::ivec3 dims{250, 150, 200};
  // None: the classic layout, extent 175 x 105 x 200 mm, spacing = extent / dims.
  // Set: the CT-geometry layout, spacing in mm per voxel; the field of view must be at least
  // 250 x 200 x 250 mm (the abdomen does not fit in less).
  std::optional<glm::dvec3> spacingMm;
  uint64_t seed = 1;
  double noiseHu = 15.0;  // standard deviation of the CT-like noise
  bool gasPocket = true;  // the second gas segment; off: the classic layout is the one before it existed
  TaggedFluidOptions tagging;
};

struct Polyp {
  glm::dvec3 centre;  // world mm
  double diameterMm;
  bool submerged = false;  // wholly under tagged fluid
  // The published centerline point it sits beside (ColonPhantom::centerline): the same index in the
  // supine and the prone phantom, which are one colon.
  size_t centerlineIndex = 0;
};

// A stretch of the centerline, by arc length from its first point (the rectum), mm, and by index
// into ColonPhantom::centerline (inclusive).
struct PathSpan {
  double fromMm = 0, toMm = 0;
  size_t firstIndex = 0, lastIndex = 0;
};

// A pool of tagged fluid: the lumen below a horizontal level over a stretch of the colon.
struct FluidPool {
  PathSpan span;
  size_t lowestIndex = 0;  // centerline index of its deepest point
  double levelMm = 0;      // the air-fluid level: fluid where dot(world, gravity) > levelMm
  double fluidHu = 0;
  double ml = 0;  // its fluid volume, partial volume included
};

struct PhantomLandmarks {
  size_t rectum = 0, splenicFlexure = 0, hepaticFlexure = 0, caecum = 0;  // centerline indices
};

// A gas-filled capsule not connected to the colon: the points within radiusMm of the segment a-b.
struct GasPocket {
  glm::dvec3 a{0.0}, b{0.0};  // world mm, the ends of its axis
  double radiusMm = 0;
  double volumeMl() const;  // analytic capsule volume (the air below about -800 HU matches it)
  double lengthMm() const;  // end to end along the axis: |b - a| + 2 radius
};

struct ColonPhantom {
  Volume volume;
  // World mm, rectum to caecum, every 2 mm of the supine colon's arc length (prone: the same material
  // points, moved; so index i is one point of the colon in both).
  std::vector<glm::dvec3> centerline;
  std::vector<double> lumenRadiusMm;  // nominal lumen radius at each centerline point (before folds)
  std::vector<Polyp> polyps;
  std::optional<GasPocket> gasPocket;  // the second gas segment, when options.gasPocket
  bool ctGeometry = false;
  PatientPosition position = PatientPosition::Supine;  // prone: the colon moved by proneDeformation
  // With options.tagging.enabled (empty or zero otherwise):
  bool taggedFluid = false;
  glm::dvec3 gravity{0.0};
  double fluidMl = 0;  // all tagged fluid, partial volume included
  std::vector<FluidPool> pools;
  std::vector<PathSpan> lumenSegments;  // the colon's gas + fluid lumen, rectum to caecum, split by...
  std::optional<PathSpan> collapsed;    // ...the collapsed section (no lumen)
  PhantomLandmarks landmarks;
  // With options.tagging.lumenTruth, per voxel: 0 not the colon's lumen, 1 gas, 2 tagged fluid. The
  // lumen is where the noiseless volume with gas in place of the fluid would lie below -800 HU.
  std::vector<uint8_t> lumenTruth;
};

// Deterministic for a given seed, dims and spacing, whatever the thread count. Throws
// std::invalid_argument for dims outside 8..1024 per axis or over 2^28 voxels, and for a CT-geometry
// spacing that is not positive or gives a field of view too small for the abdomen.
ColonPhantom makeColonPhantom(const ColonPhantomOptions& options = {});

}  // namespace corridor
