#pragma once
// Private to the renderer: the per-sample code every mode shares. Basic and the skipping modes call
// the same locate/trilinear/composite functions on the same sample positions, which (with
// -ffp-contract=off) is what makes exact mode bit-identical to basic casting.
//
// Compositing is by segments (pre-integrated classification): the stretch from sample k to sample
// k + 1 contributes the segment table's opacity and colour for the pair of values (v_k, v_k+1),
// shaded with the gradient at the segment's centroid (TransferLut::segmentCentres); a ray integrated
// from k0 composites the segments that start at k0 or later.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "renderer/cell_grid.h"
#include "renderer/gradient_bricks.h"
#include "renderer/sample_bricks.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"
#if defined(__SSE4_1__)
#include <smmintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace corridor::kernels {

// Raw pointers and sizes for the hot loops.
struct Grid {
  // The HU samples, x-fastest (Volume::hu) or in SampleBricks (bricked). The sample read as corner
  // (0, 0, 0) of cell (ix, iy, iz) is hu[sampleIndex(g, ix, iy, iz)]; its x, y and z neighbours (the
  // cell's other corners) lie sx, sy and sz samples further on.
  const int16_t* hu = nullptr;
  size_t sampleCount = 0;  // samples hu holds
  bool bricked = false;
  size_t rowStride = 0, sliceStride = 0;                        // linear: nx, nx*ny
  size_t brickStrideX = 0, brickStrideY = 0, brickStrideZ = 0;  // bricked: samples from one brick to the next
  size_t sx = 0, sy = 0, sz = 0;       // neighbour offsets; 0 on one-voxel axes of the linear layout
  float maxX = 0, maxY = 0, maxZ = 0;  // dims - 1
  int cnx = 1, cny = 1, cnz = 1;       // cell dims
  int bnx = 1, bny = 1;                // brick dims (x, y)
  const uint8_t* codes = nullptr;
  const uint8_t* brickDistance = nullptr;     // CellGrid::brickDistance
  const GradientBricks* gradients = nullptr;  // shading directions, built lazily per brick; shading only
  // TransferLut::segments (alpha, opacity-weighted red, green, blue per node pair) and its node mapping.
  const float* segments = nullptr;
  const float* segmentCentres = nullptr;  // TransferLut::segmentCentres
  int segmentNodes = 2;
  float segmentLo = 0, segmentHi = 1, segmentScale = 1;
  float segmentClearBelow = -std::numeric_limits<float>::infinity();  // TransferLut::segmentClearBelowHu
  // False when a segment between two space cells may be visible (several transparent runs and a step
  // longer than a voxel): then the skipping kernel composites every segment, as basic does.
  bool spaceSegmentsVanish = true;
  // The skipping kernel's check policy: after trustChecks cell checks in a row found non-space, a ray
  // takes its next uncheckedSamples samples without a check, sampling and compositing each as basic
  // does (0: check every sample). Any policy keeps exact equal to basic: only checked space samples
  // are ever skipped. It saves the checks where rays run long through tissue (few space cells).
  int trustChecks = 4;
  int uncheckedSamples = 16;
};

// The kernels' view of a classified volume; gradient may be null (no shading). With `bricks` (built
// from vol) the kernels read the bricked copy of the same samples, else vol.hu.
inline Grid makeGrid(const Volume& vol, const CellGrid& cells, const TransferLut& lut,
                     const GradientBricks* gradients, const SampleBricks* bricks = nullptr) {
  Grid g;
  if (bricks && !bricks->empty()) {
    g.hu = bricks->data();
    g.sampleCount = bricks->brickCount() * SampleBricks::kBrickSamples;
    g.bricked = true;
    g.brickStrideX = SampleBricks::kBrickSamples;
    g.brickStrideY = g.brickStrideX * size_t(bricks->brickDims().x);
    g.brickStrideZ = g.brickStrideY * size_t(bricks->brickDims().y);
    // The apron clamps past the last voxel, so the upper corner on a one-voxel axis is the voxel itself.
    g.sx = SampleBricks::kStepX, g.sy = SampleBricks::kStepY, g.sz = SampleBricks::kStepZ;
  } else {
    g.hu = vol.hu.data();
    g.sampleCount = vol.hu.size();
    g.rowStride = size_t(vol.dims.x);
    g.sliceStride = size_t(vol.dims.x) * size_t(vol.dims.y);
    g.sx = vol.dims.x > 1 ? 1 : 0;
    g.sy = vol.dims.y > 1 ? g.rowStride : 0;
    g.sz = vol.dims.z > 1 ? g.sliceStride : 0;
  }
  g.maxX = float(vol.dims.x - 1), g.maxY = float(vol.dims.y - 1), g.maxZ = float(vol.dims.z - 1);
  g.cnx = cells.cellDims().x, g.cny = cells.cellDims().y, g.cnz = cells.cellDims().z;
  g.bnx = cells.brickDims().x, g.bny = cells.brickDims().y;
  g.codes = cells.codes();
  g.brickDistance = cells.brickDistances();
  g.gradients = gradients;
  g.segments = &lut.segments.data()->alpha;
  g.segmentCentres = lut.segmentCentres.data();
  g.segmentNodes = TransferLut::kSegmentNodes;
  g.segmentLo = lut.segmentLoHu, g.segmentHi = lut.segmentHiHu, g.segmentScale = lut.segmentNodesPerHu;
  g.segmentClearBelow = lut.segmentClearBelowHu;
  // Two consecutive samples lie in cells that share a voxel when the step is under a voxel on every
  // axis; then two space cells in a row belong to one space range, whose segments are all zero.
  const double voxelMm = std::min({vol.spacing.x, vol.spacing.y, vol.spacing.z});
  g.spaceSegmentsVanish = lut.spaceRanges.size() <= 1 || lut.builtStepMm < 0.99 * voxelMm;
  return g;
}

// Four floats in one register (GCC/Clang vector extension). Every operation below acts lane by lane
// with the same IEEE operations as the scalar code it replaced, so images do not change with it.
using F4 = float __attribute__((vector_size(16)));
using I8x4 = int8_t __attribute__((vector_size(4)));

inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline F4 lerp4(F4 a, F4 b, float t) {
  return a + t * (b - a);
}

// Four int8 at p as floats. The generic conversion compiles to a scalar loop; SSE4.1 widens in one
// instruction, SSE2 by unpacking and an arithmetic shift.
inline F4 bytesToFloats(const int8_t* p) {
  int32_t word;
  std::memcpy(&word, p, sizeof word);
#if defined(__SSE4_1__)
  return F4(_mm_cvtepi32_ps(_mm_cvtepi8_epi32(_mm_cvtsi32_si128(word))));
#elif defined(__SSE2__)
  __m128i b = _mm_cvtsi32_si128(word);
  b = _mm_unpacklo_epi8(b, b);
  b = _mm_srai_epi32(_mm_unpacklo_epi16(b, b), 24);
  return F4(_mm_cvtepi32_ps(b));
#else
  I8x4 b;
  std::memcpy(&b, &word, sizeof b);
  return __builtin_convertvector(b, F4);
#endif
}

struct Loc {
  int ix, iy, iz;
  float fx, fy, fz;
};

inline Loc locate(const Grid& g, float x, float y, float z) {
  x = std::min(std::max(x, 0.f), g.maxX);
  y = std::min(std::max(y, 0.f), g.maxY);
  z = std::min(std::max(z, 0.f), g.maxZ);
  Loc l;
  l.ix = std::min(int(x), g.cnx - 1);
  l.iy = std::min(int(y), g.cny - 1);
  l.iz = std::min(int(z), g.cnz - 1);
  l.fx = x - float(l.ix);
  l.fy = y - float(l.iy);
  l.fz = z - float(l.iz);
  return l;
}

inline size_t cellOf(const Grid& g, const Loc& l) {
  return size_t(l.ix) + size_t(g.cnx) * (size_t(l.iy) + size_t(g.cny) * size_t(l.iz));
}

inline float lerp(float a, float b, float t) {
  return a + t * (b - a);
}

// Index into g.hu of the sample read as corner (0, 0, 0) of cell (ix, iy, iz).
inline size_t sampleIndex(const Grid& g, int ix, int iy, int iz) {
  if (!g.bricked) return size_t(ix) + g.rowStride * size_t(iy) + g.sliceStride * size_t(iz);
  constexpr int shift = SampleBricks::kCellShift, mask = SampleBricks::kCellMask;
  return size_t(ix >> shift) * g.brickStrideX + size_t(iy >> shift) * g.brickStrideY +
         size_t(iz >> shift) * g.brickStrideZ + size_t(ix & mask) * SampleBricks::kStepX +
         size_t(iy & mask) * SampleBricks::kStepY + size_t(iz & mask) * SampleBricks::kStepZ;
}

inline float trilinear(const Grid& g, const Loc& l) {
  const int16_t* p = g.hu + sampleIndex(g, l.ix, l.iy, l.iz);
  float c00 = lerp(float(p[0]), float(p[g.sx]), l.fx);
  float c10 = lerp(float(p[g.sy]), float(p[g.sy + g.sx]), l.fx);
  float c01 = lerp(float(p[g.sz]), float(p[g.sz + g.sx]), l.fx);
  float c11 = lerp(float(p[g.sz + g.sy]), float(p[g.sz + g.sy + g.sx]), l.fx);
  return lerp(lerp(c00, c10, l.fy), lerp(c01, c11, l.fy), l.fz);
}

// One ray in voxel coordinates, clipped to the volume; sample k lies at entry + (k * step) * dir.
struct Ray {
  float ox, oy, oz;     // voxel position at sample 0
  float dx, dy, dz;     // voxels per mm of ray
  float idx, idy, idz;  // 1 / (dx, dy, dz): mm of ray per voxel, infinite on axes it does not move along
  float step;           // mm
  float invStep;        // 1 / step
  float lx, ly, lz;     // world unit vector towards the eye (headlight)
  double tEnter;        // mm from the eye (or image plane) to sample 0
  int64_t count;        // samples on the clipped segment
};

struct Accum {
  F4 argb{0.f, 0.f, 0.f, 0.f};  // lanes in the LUT's order: alpha, red, green, blue
  double depth = std::numeric_limits<double>::infinity();  // mm from the eye to the first visible sample
  // Skipping kernels: mm from the eye to the first sample in a non-space cell (reused as a start hint).
  double entry = std::numeric_limits<double>::infinity();
};

struct Counters {
  uint64_t samples = 0, shaded = 0, composited = 0, cellChecks = 0, leaps = 0;
  // Samples basic integration would take over the same rays: from each ray's start to the sample it
  // stopped at (or its end), whichever kernel integrated it.
  uint64_t spanned = 0;
};

struct Shading {
  float cutoff = 0.98f;
  static constexpr float ka = 0.25f, kd = 0.75f, ks = 0.3f;
};

inline float pow24(float x) {
  float x2 = x * x, x4 = x2 * x2, x8 = x4 * x4, x16 = x8 * x8;
  return x16 * x8;
}

// Shading normal at a sample: the voxels' central-difference directions, interpolated with the
// sample's own trilinear weights (unnormalised; composite normalises). The eight corners lie in the
// gradient brick of the sample's cell; each is one 4-byte load of x, y, z and the next voxel's x
// (lane 3, ignored).
inline F4 interpolatedGradient(const Grid& g, const Loc& l) {
  const int8_t* p =
      g.gradients->brick(l.ix >> CellGrid::kBrickShift, l.iy >> CellGrid::kBrickShift,
                         l.iz >> CellGrid::kBrickShift) +
      GradientBricks::kStepX * size_t((l.ix & CellGrid::kBrickMask) +
                                      GradientBricks::kVoxelsPerAxis *
                                          ((l.iy & CellGrid::kBrickMask) +
                                           GradientBricks::kVoxelsPerAxis * (l.iz & CellGrid::kBrickMask)));
  constexpr size_t sx = GradientBricks::kStepX, sy = GradientBricks::kStepY, sz = GradientBricks::kStepZ;
  auto corner = [p](size_t offset) { return bytesToFloats(p + offset); };
  F4 c00 = lerp4(corner(0), corner(sx), l.fx);
  F4 c10 = lerp4(corner(sy), corner(sy + sx), l.fx);
  F4 c01 = lerp4(corner(sz), corner(sz + sx), l.fx);
  F4 c11 = lerp4(corner(sz + sy), corner(sz + sy + sx), l.fx);
  return lerp4(lerp4(c00, c10, l.fy), lerp4(c01, c11, l.fy), l.fz);
}

// Node coordinate of value v in the segment table: lower node and weight of the next one.
struct SegmentNode {
  int i;
  float f;
};

inline SegmentNode segmentNode(const Grid& g, float v) {
  const float x = std::min(std::max(v, g.segmentLo), g.segmentHi);
  const float u = (x - g.segmentLo) * g.segmentScale;
  const int i = std::min(int(u), g.segmentNodes - 2);
  return {i, u - float(i)};
}

// The segment table at nodes (a, b), bilinear: alpha, then opacity-weighted red, green, blue. Zero
// exactly when the four nodes around the pair are zero.
inline F4 segmentSample(const Grid& g, const SegmentNode& a, const SegmentNode& b) {
  const float* e = g.segments + (size_t(a.i) * size_t(g.segmentNodes) + size_t(b.i)) * 4;
  const float* e1 = e + size_t(g.segmentNodes) * 4;
  const F4 nearRow = lerp4(load4(e), load4(e + 4), b.f);
  const F4 farRow = lerp4(load4(e1), load4(e1 + 4), b.f);
  return lerp4(nearRow, farRow, a.f);
}

inline F4 segmentSample(const Grid& g, float front, float back) {
  return segmentSample(g, segmentNode(g, front), segmentNode(g, back));
}

// The segment table's opacity alone at nodes (a, b), bilinear as segmentSample's first lane.
inline float segmentAlpha(const Grid& g, const SegmentNode& a, const SegmentNode& b) {
  const float* e = g.segments + (size_t(a.i) * size_t(g.segmentNodes) + size_t(b.i)) * 4;
  const float* e1 = e + size_t(g.segmentNodes) * 4;
  return lerp(lerp(e[0], e[4], b.f), lerp(e1[0], e1[4], b.f), a.f);
}

// The segment's centroid (0 front .. 1 back) at nodes (a, b), bilinear.
inline float segmentCentre(const Grid& g, const SegmentNode& a, const SegmentNode& b) {
  const float* e = g.segmentCentres + size_t(a.i) * size_t(g.segmentNodes) + size_t(b.i);
  const float* e1 = e + size_t(g.segmentNodes);
  return lerp(lerp(e[0], e[1], b.f), lerp(e1[0], e1[1], b.f), a.f);
}

// A half of a segment: the full-step table's entry for the half's own end values, its optical depth
// halved (opacity 1 - sqrt(1 - a), the weighted colour scaled by the same factor). Zero stays zero.
inline F4 halfSegment(F4 full) {
  const float a = full[0];
  if (!(a > 0.f)) return F4{0.f, 0.f, 0.f, 0.f};
  return full * ((1.f - std::sqrt(1.f - a)) / a);
}

// Classifies, shades and composites the segment from sample kFront (value front) to the next sample
// (value back). Returns true when the ray is opaque enough to stop.
// A visible segment is composited as two halves split at its midpoint, whose value is sampled
// (trilinear), so the opacity follows the value's curve between the samples rather than a straight
// line; both halves share one lighting, at the whole segment's centroid, and the ray may stop after
// either half.
template <bool kShade>
inline bool composite(const Grid& g, const Ray& ray, int64_t kFront, float front, float back,
                      const Shading& sh, Accum& acc, Counters& c) {
  if (std::max(front, back) < g.segmentClearBelow) return false;  // its nodes are zero: no lookup
  const SegmentNode na = segmentNode(g, front), nb = segmentNode(g, back);
  const float a = segmentAlpha(g, na, nb);
  if (!(a > 0.f)) return false;  // transparent: contributes exactly nothing
  // First-hit depth: the back sample of the first visible segment (the first sample past the surface).
  if (acc.argb[0] == 0.f) acc.depth = ray.tEnter + double(kFront + 1) * double(ray.step);
  ++c.composited;  // colour used: only for visible segments in front of the termination point
  float lit = 1.f, specular = 0.f;
  if constexpr (kShade) {
    // Lit where the segment's colour comes from (its centroid): there lies the surface it crosses.
    const float sm = (float(kFront) + segmentCentre(g, na, nb)) * ray.step;
    F4 n =
        interpolatedGradient(g, locate(g, ray.ox + sm * ray.dx, ray.oy + sm * ray.dy, ray.oz + sm * ray.dz));
    float gx = n[0], gy = n[1], gz = n[2];
    float len2 = gx * gx + gy * gy + gz * gz;
    float diffuse = 1.f;
    if (len2 > 1.f) {
      // Two-sided headlight: light and view share a direction, so the half vector is the view.
      float ndl = std::fabs(gx * ray.lx + gy * ray.ly + gz * ray.lz) / std::sqrt(len2);
      diffuse = ndl;
      specular = pow24(ndl);
    }
    lit = Shading::ka + Shading::kd * diffuse;
    ++c.shaded;
  }
  // The midpoint's value splits the segment into its two halves.
  const float sm = (float(kFront) + 0.5f) * ray.step;
  const float middle =
      trilinear(g, locate(g, ray.ox + sm * ray.dx, ray.oy + sm * ray.dy, ray.oz + sm * ray.dz));
  const SegmentNode nm = segmentNode(g, middle);
  const F4 halves[2] = {halfSegment(segmentSample(g, na, nm)), halfSegment(segmentSample(g, nm, nb))};
  for (F4 half : halves) {
    const float ha = half[0];
    if (!(ha > 0.f)) continue;  // contributes exactly nothing
    if constexpr (kShade) {
      const float highlight = (Shading::ks * specular) * ha;
      const F4 shaded = half * lit + highlight;
      // min(ha, x): a weighted colour of at most 1, NaN -> ha included.
      half = shaded < ha ? shaded : F4{ha, ha, ha, ha};
      half[0] = ha;
    }
    const float w = 1.f - acc.argb[0];
    acc.argb += w * half;
    if (acc.argb[0] >= sh.cutoff) {
      // Early termination: the transmittance left (under 1 - cutoff) is filled with the colour seen so
      // far rather than dropped, so where a ray stops within its last step does not show (wood grain).
      acc.argb = acc.argb / acc.argb[0];
      return true;
    }
  }
  return false;
}

// Location of sample k.
inline Loc sampleAt(const Grid& g, const Ray& ray, int64_t k) {
  float s = float(k) * ray.step;
  return locate(g, ray.ox + s * ray.dx, ray.oy + s * ray.dy, ray.oz + s * ray.dz);
}

// Basic ray casting: every sample from k0 on, every segment between them, no skipping of any kind.
template <bool kShade>
inline void integrateBasic(const Grid& g, const Ray& ray, int64_t k0, const Shading& sh, Accum& acc,
                           Counters& c) {
  float front = 0.f;
  int64_t k = k0;
  for (; k < ray.count; ++k) {
    Loc l = sampleAt(g, ray, k);
    float v = trilinear(g, l);
    ++c.samples;
    if (k > k0 && composite<kShade>(g, ray, k - 1, front, v, sh, acc, c)) {
      ++k;  // sample k was used
      break;
    }
    front = v;
  }
  c.spanned += uint64_t(std::max<int64_t>(k - k0, 0));
}

// Ray-local distance (mm from sample 0) at which the ray enters the voxel-space box [lo, hi]; false
// when it misses. Used to start a footprint pixel at its own entry into the projected cell.
inline bool entryInto(const Ray& ray, const float lo[3], const float hi[3], float& tEntry) {
  float t0 = -std::numeric_limits<float>::infinity(), t1 = std::numeric_limits<float>::infinity();
  const float o[3] = {ray.ox, ray.oy, ray.oz}, d[3] = {ray.dx, ray.dy, ray.dz};
  const float inv[3] = {ray.idx, ray.idy, ray.idz};
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    float ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  tEntry = t0;
  return t0 <= t1 && t1 >= 0.f;
}

// CellGrid::brickDistance of the brick holding cell l (0: the brick itself is not all space).
inline uint8_t brickDistanceAt(const Grid& g, const Loc& l) {
  return g.brickDistance[size_t(l.ix >> CellGrid::kBrickShift) +
                         size_t(g.bnx) * (size_t(l.iy >> CellGrid::kBrickShift) +
                                          size_t(g.bny) * size_t(l.iz >> CellGrid::kBrickShift))];
}

// Distance along the ray (mm) from (x, y, z) to the exit of cell l's 4^3 brick grown by `grow` bricks
// on every side.
inline float leapExit(const Ray& ray, const Loc& l, float x, float y, float z, int grow) {
  float t = std::numeric_limits<float>::infinity();
  auto axis = [&t, grow](float p, float d, float inv, int cell) {
    if (d == 0.f) return;
    int brick = cell >> CellGrid::kBrickShift;
    float bound = float((d > 0.f ? brick + grow + 1 : brick - grow) * CellGrid::kBrickCells);
    t = std::min(t, (bound - p) * inv);
  };
  axis(x, ray.dx, ray.idx, l.ix);
  axis(y, ray.dy, ray.idy, l.iy);
  axis(z, ray.dz, ray.idz, l.iz);
  return t;
}

// Samples from k0 on, skipping segments between two samples in space cells (which contribute exactly
// nothing) and leaping across empty bricks. The segment into the first non-space sample after a skip
// re-evaluates the skipped sample before it, and the segment out of a non-space sample into a space
// cell is composited, so the segments composited are basic's visible ones. Samples the check policy
// leaves unchecked (Grid::trustChecks) are sampled and composited as in basic. onFirstNonSpace(k, loc)
// runs once, at the first sample in a non-space cell.
template <bool kShade, class OnFirst>
inline void integrateExact(const Grid& g, const Ray& ray, int64_t k0, const Shading& sh, Accum& acc,
                           Counters& c, OnFirst&& onFirstNonSpace) {
  bool first = true;
  bool held = false;     // front holds the value of sample k - 1
  bool closing = false;  // sample k - 1 lies in a non-space cell: the segment to sample k is composited
  float front = 0.f;
  int trusted = 0;         // cell checks in a row that found non-space
  int64_t checkFrom = k0;  // samples before this one are taken without a check (Grid::trustChecks)
  int64_t k = k0;
  for (; k < ray.count;) {
    float s = float(k) * ray.step;
    float x = ray.ox + s * ray.dx, y = ray.oy + s * ray.dy, z = ray.oz + s * ray.dz;
    Loc l = locate(g, x, y, z);
    bool space = false;  // an unchecked sample counts as non-space: it is sampled, as basic does
    if (k >= checkFrom) {
      ++c.cellChecks;
      space = g.codes[cellOf(g, l)] == 0;
      trusted = space ? 0 : trusted + 1;
      if (!space && trusted >= g.trustChecks) checkFrom = k + 1 + g.uncheckedSamples;
    }
    if (space && !closing && g.spaceSegmentsVanish) {
      held = false;
      const uint8_t far = brickDistanceAt(g, l);
      float jump = 0.f;
      if (far) {
        // Samples up to the exit of the brick grown by far-1 bricks stay within space cells (with the
        // one-cell margin for rounding); the first sample beyond is checked as usual.
        jump = leapExit(ray, l, x, y, z, far - 1) * ray.invStep;
      }
      if (jump >= 1.f) {
        // The sample at floor(jump) still lies before the exit: skip it too.
        k += std::min<int64_t>(int64_t(jump), ray.count) + 1;
        ++c.leaps;
      } else {
        ++k;
      }
      continue;
    }
    if (first && !space) {
      first = false;
      acc.entry = ray.tEnter + double(k) * double(ray.step);
      onFirstNonSpace(k, l);
    }
    float v = trilinear(g, l);
    ++c.samples;
    if (k > k0) {
      if (!held) {
        front = trilinear(g, sampleAt(g, ray, k - 1));
        ++c.samples;
      }
      if (composite<kShade>(g, ray, k - 1, front, v, sh, acc, c)) {
        ++k;  // sample k was used
        break;
      }
    }
    front = v;
    held = true;
    closing = !space;
    ++k;
  }
  c.spanned += uint64_t(std::max<int64_t>(std::min(k, ray.count) - k0, 0));
}

}  // namespace corridor::kernels
