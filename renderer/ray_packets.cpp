// Ray packets: one ray per SIMD lane, each at its own sample index, through locate, cell check, brick
// leap, trilinear value, table lookup, gradient, lighting and compositing. Lanes whose ray ended,
// terminated or skipped are masked; every lane performs the scalar kernel's IEEE operations in the
// scalar kernel's order (ray_kernels.h), with std::min/std::max spelled as the selects they are.
// Compiled once per instruction set by Highway's foreach_target; integratePacket dispatches at run time.
#include "renderer/ray_packets.h"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#if CORRIDOR_CHECK_GATHERS
#include <sanitizer/asan_interface.h>
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/ray_packets.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "renderer/packet_ops-inl.h"

HWY_BEFORE_NAMESPACE();
namespace corridor::kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using MI = decltype(hn::MaskFromVec(hn::Zero(DI())));

// Signed byte `kByte` (0 = lowest) of each word, as float: what bytesToFloats gives per lane.
template <int kByte>
HWY_INLINE VF ByteAsFloat(VI w) {
  return hn::ConvertTo(DF(), hn::ShiftRight<24>(hn::ShiftLeft<24 - 8 * kByte>(w)));
}

// Node coordinate of v in the segment table (segmentNode): lower node i and weight f of the next.
HWY_INLINE void SegmentCoordinate(VF v, VF lo, VF hi, VF scale, VI lastLower, VI& i, VF& f) {
  const VF u = hn::Mul(hn::Sub(StdMin(StdMax(v, lo), hi), lo), scale);
  i = hn::Min(hn::ConvertTo(DI(), u), lastLower);
  f = hn::Sub(u, hn::ConvertTo(DF(), i));
}

#if HWY_TARGET == HWY_SCALAR
// Highway's one-lane target: every table read below is one load already.
// segmentAlpha(): the segment table's opacity, bilinear: e is the float index of the (front, back)
// node pair, rowFloats the floats per front node, fb and fa the back and front weights.
HWY_INLINE VF SegmentAlpha(const float* table, VI e, int rowFloats, VF fb, VF fa) {
  const VI e1 = hn::Add(e, hn::Set(DI(), rowFloats)), four = hn::Set(DI(), 4);
  const VF nearRow = Lerp(FloatsAt(table, e), FloatsAt(table, hn::Add(e, four)), fb);
  const VF farRow = Lerp(FloatsAt(table, e1), FloatsAt(table, hn::Add(e1, four)), fb);
  return Lerp(nearRow, farRow, fa);
}
// segmentSample(): the whole entry (opacity, weighted red, green, blue), bilinear as SegmentAlpha.
HWY_INLINE void SegmentEntry(const float* table, VI e, int rowFloats, VF fb, VF fa, VF& a, VF& red, VF& green,
                             VF& blue) {
  VF channel[4];
  for (int c = 0; c < 4; ++c) channel[c] = SegmentAlpha(table + c, e, rowFloats, fb, fa);
  a = channel[0], red = channel[1], green = channel[2], blue = channel[3];
}
// segmentCentre(): the centroid table at node pair e (rowFloats floats per front node), bilinear.
HWY_INLINE VF SegmentCentre(const float* table, VI e, int rowFloats, VF fb, VF fa) {
  const VI e1 = hn::Add(e, hn::Set(DI(), rowFloats)), one = hn::Set(DI(), 1);
  const VF nearRow = Lerp(FloatsAt(table, e), FloatsAt(table, hn::Add(e, one)), fb);
  const VF farRow = Lerp(FloatsAt(table, e1), FloatsAt(table, hn::Add(e1, one)), fb);
  return Lerp(nearRow, farRow, fa);
}
// The 64-bit words at base + byteOffsets + o[w] as their low and high 32-bit halves.
HWY_INLINE void FourWordPairsAt(const void* base, VI byteOffsets, const int32_t o[4], VI low[4], VI high[4]) {
  for (int w = 0; w < 4; ++w) {
    const VI at = hn::Add(byteOffsets, hn::Set(DI(), o[w]));
    low[w] = WordsAt(base, at);
    high[w] = WordsAt(base, hn::Add(at, hn::Set(DI(), 4)));
  }
}
#else
// Packets of 4, 8 or 16 lanes read a table as per-lane loads of 128-bit blocks (ray q + 4b in block
// b of lane group q's vector), compute on the blocks where the arithmetic allows, and transpose the
// four groups back into lanes: loads and shuffles, where gathers fetch every 32 or 64 bits on their
// own (microcoded on AMD Zen 4).

// The vector whose 128-bit block b is blockOf(q + 4b): lane group q of a packet, one ray per block.
template <int q, class D, class BlockOf>
HWY_INLINE hn::Vec<D> GroupOfBlocks(D d, BlockOf blockOf) {
  constexpr size_t kBlocks = hn::MaxLanes(D()) * sizeof(hn::TFromD<D>) / 16;
  if constexpr (kBlocks == 1) {
    return blockOf(q);
  } else if constexpr (kBlocks == 2) {
    return hn::Combine(d, blockOf(q + 4), blockOf(q));
  } else {
    static_assert(kBlocks == 4 && q >= 0, "packets of 4, 8 or 16 lanes");
    const hn::Half<D> dh;
    return hn::Combine(d, hn::Combine(dh, blockOf(q + 12), blockOf(q + 8)),
                       hn::Combine(dh, blockOf(q + 4), blockOf(q)));
  }
}

// Lanes 4b + j of c_i hold lane i of block b of s_j (the four groups' blocks in lane order).
template <class D, class V>
HWY_INLINE void TransposeBlocks(D d, V s0, V s1, V s2, V s3, V& c0, V& c1, V& c2, V& c3) {
  const hn::Repartition<uint64_t, D> d64;
  const V t0 = hn::InterleaveLower(d, s0, s1), t1 = hn::InterleaveLower(d, s2, s3);
  const V t2 = hn::InterleaveUpper(d, s0, s1), t3 = hn::InterleaveUpper(d, s2, s3);
  c0 = hn::BitCast(d, hn::InterleaveLower(d64, hn::BitCast(d64, t0), hn::BitCast(d64, t1)));
  c1 = hn::BitCast(d, hn::InterleaveUpper(d64, hn::BitCast(d64, t0), hn::BitCast(d64, t1)));
  c2 = hn::BitCast(d, hn::InterleaveLower(d64, hn::BitCast(d64, t2), hn::BitCast(d64, t3)));
  c3 = hn::BitCast(d, hn::InterleaveUpper(d64, hn::BitCast(d64, t2), hn::BitCast(d64, t3)));
}

// Entries of the segment table are four floats (opacity, weighted red, green, blue) in one 128-bit
// block. For lane group q (0..3) of a packet, the entries at table + index[q + 4b] (`first`) and the
// entries 4 floats further on (`second`, the next back node), ray q + 4b in 128-bit block b: plain
// loads and block shuffles where gathers would fetch every float on its own.
template <int q>
HWY_INLINE void EntryPairBlocks(const float* table, const int32_t* index, VF& first, VF& second) {
  const DF df;
  constexpr size_t kBlocks = hn::MaxLanes(DF()) / 4;
  if constexpr (kBlocks == 1) {
    first = hn::LoadU(df, table + index[q]);
    second = hn::LoadU(df, table + index[q] + 4);
  } else if constexpr (kBlocks == 2) {
    const VF lo = hn::LoadU(df, table + index[q]), hi = hn::LoadU(df, table + index[q + 4]);
    first = hn::ConcatLowerLower(df, hi, lo);
    second = hn::ConcatUpperUpper(df, hi, lo);
  } else {
    static_assert(kBlocks == 4 && q >= 0, "packets of 4, 8 or 16 lanes");
    const hn::Half<DF> dh;
    const auto l0 = hn::LoadU(dh, table + index[q]), l1 = hn::LoadU(dh, table + index[q + 4]);
    const auto l2 = hn::LoadU(dh, table + index[q + 8]), l3 = hn::LoadU(dh, table + index[q + 12]);
    first = hn::Combine(df, hn::ConcatLowerLower(dh, l3, l2), hn::ConcatLowerLower(dh, l1, l0));
    second = hn::Combine(df, hn::ConcatUpperUpper(dh, l3, l2), hn::ConcatUpperUpper(dh, l1, l0));
  }
}

// Lane group q of SegmentEntry: the bilinear entry of rays q + 4b, one ray per block, with each
// ray's weights broadcast over its block (the same IEEE operations per channel as lane by lane).
template <int q>
HWY_INLINE VF SegmentEntryGroup(const float* table, const int32_t* index, int rowFloats, VF fb, VF fa) {
  VF n0, n1, f0, f1;
  EntryPairBlocks<q>(table, index, n0, n1);
  EntryPairBlocks<q>(table + rowFloats, index, f0, f1);
  const VF wb = hn::Broadcast<q>(fb), wa = hn::Broadcast<q>(fa);
  return Lerp(Lerp(n0, n1, wb), Lerp(f0, f1, wb), wa);
}

// segmentSample(): the whole entry (opacity, weighted red, green, blue) at the node pair with float
// index e, bilinear as SegmentAlpha (rowFloats floats per front node). Each row's two corners are
// one 32-byte run of the table: they are loaded per lane, interpolated four channels at a time, and
// the four groups' blocks transposed into the channels' lanes.
HWY_INLINE void SegmentEntry(const float* table, VI e, int rowFloats, VF fb, VF fa, VF& a, VF& red, VF& green,
                             VF& blue) {
  const DF df;
  const DI di;
  HWY_ALIGN int32_t index[kMaxPacketLanes];
  hn::Store(e, di, index);
  const VF s0 = SegmentEntryGroup<0>(table, index, rowFloats, fb, fa);
  const VF s1 = SegmentEntryGroup<1>(table, index, rowFloats, fb, fa);
  const VF s2 = SegmentEntryGroup<2>(table, index, rowFloats, fb, fa);
  const VF s3 = SegmentEntryGroup<3>(table, index, rowFloats, fb, fa);
  // Block b of s_q is ray q + 4b's (a, r, g, b): the transpose puts each channel in lane order.
  TransposeBlocks(df, s0, s1, s2, s3, a, red, green, blue);
}

// SegmentAlpha from the entries' 32-byte runs (SegmentEntryGroup), opacity only.
HWY_INLINE VF SegmentAlpha(const float* table, VI e, int rowFloats, VF fb, VF fa) {
  const DF df;
  const DI di;
  HWY_ALIGN int32_t index[kMaxPacketLanes];
  hn::Store(e, di, index);
  const VF s0 = SegmentEntryGroup<0>(table, index, rowFloats, fb, fa);
  const VF s1 = SegmentEntryGroup<1>(table, index, rowFloats, fb, fa);
  const VF s2 = SegmentEntryGroup<2>(table, index, rowFloats, fb, fa);
  const VF s3 = SegmentEntryGroup<3>(table, index, rowFloats, fb, fa);
  const hn::Repartition<uint64_t, DF> d64;
  const VF t0 = hn::InterleaveLower(df, s0, s1), t1 = hn::InterleaveLower(df, s2, s3);
  return hn::BitCast(df, hn::InterleaveLower(d64, hn::BitCast(d64, t0), hn::BitCast(d64, t1)));
}

// Two floats at p (lanes 0, 1) and two at q (lanes 2, 3) of one 128-bit block.
HWY_INLINE hn::Vec<hn::Full128<float> > TwoPairs(const float* p, const float* q) {
  const hn::Full128<float> d4;
  const hn::Full64<float> d2;
  return hn::Combine(d4, hn::LoadU(d2, q), hn::LoadU(d2, p));
}

// Lane group q of SegmentCentre: rays q + 4b, block b = (near node pair, far node pair).
template <int q>
HWY_INLINE VF CentreGroup(const float* table, const int32_t* index, int rowFloats, VF fb, VF fa) {
  const DF df;
  auto pairs = [&](int ray) HWY_ATTR { return TwoPairs(table + index[ray], table + index[ray] + rowFloats); };
  const VF v = GroupOfBlocks<q>(df, pairs);
  // Lanes 0 and 2: the near and far rows at fb; then lane 0: those at fa (lanes 1 and 3 unused).
  const VF rows = Lerp(v, hn::Shuffle2301(v), hn::Broadcast<q>(fb));
  return Lerp(rows, hn::Shuffle1032(rows), hn::Broadcast<q>(fa));
}

// SegmentCentre from two 8-byte loads per lane.
HWY_INLINE VF SegmentCentre(const float* table, VI e, int rowFloats, VF fb, VF fa) {
  const DF df;
  const DI di;
  HWY_ALIGN int32_t index[kMaxPacketLanes];
  hn::Store(e, di, index);
  const VF s0 = CentreGroup<0>(table, index, rowFloats, fb, fa),
           s1 = CentreGroup<1>(table, index, rowFloats, fb, fa);
  const VF s2 = CentreGroup<2>(table, index, rowFloats, fb, fa),
           s3 = CentreGroup<3>(table, index, rowFloats, fb, fa);
  const hn::Repartition<uint64_t, DF> d64;
  const VF t0 = hn::InterleaveLower(df, s0, s1), t1 = hn::InterleaveLower(df, s2, s3);
  return hn::BitCast(df, hn::InterleaveLower(d64, hn::BitCast(d64, t0), hn::BitCast(d64, t1)));
}

// The 64-bit words at base + byteOffsets + o[w] (w = 0..3, unaligned) as their low and high 32-bit
// halves in lane order (WordsAt at o[w] and o[w] + 4), from 8-byte loads, two to a block.
HWY_INLINE void FourWordPairsAt(const void* base, VI byteOffsets, const int32_t o[4], VI low[4], VI high[4]) {
  const DI di;
  HWY_ALIGN int32_t offset[kMaxPacketLanes];
  hn::Store(byteOffsets, di, offset);
  const char* bytes = static_cast<const char*>(base);
  for (size_t half = 0; half < 2; ++half) {
    const int32_t first = o[2 * half], second = o[2 * half + 1];
    auto blockOf = [&](int ray) HWY_ATTR {
      const hn::Full128<int32_t> d4;
      const hn::Full64<int32_t> d2;
      const char* at = bytes + offset[ray];
      return hn::Combine(d4, hn::LoadU(d2, reinterpret_cast<const int32_t*>(at + second)),
                         hn::LoadU(d2, reinterpret_cast<const int32_t*>(at + first)));
    };
    const VI s0 = GroupOfBlocks<0>(di, blockOf), s1 = GroupOfBlocks<1>(di, blockOf);
    const VI s2 = GroupOfBlocks<2>(di, blockOf), s3 = GroupOfBlocks<3>(di, blockOf);
    TransposeBlocks(di, s0, s1, s2, s3, low[2 * half], high[2 * half], low[2 * half + 1], high[2 * half + 1]);
  }
}
#endif  // HWY_TARGET == HWY_SCALAR

// halfSegment(): the entry's opacity a and weighted colour scaled by (1 - sqrt(1 - a)) / a; zero where
// a is not positive.
HWY_INLINE void HalfSegment(VF& a, VF& red, VF& green, VF& blue) {
  const DF df;
  const VF one = hn::Set(df, 1.f), zero = hn::Zero(df);
  const auto positive = hn::Gt(a, zero);
  const VF factor = hn::Div(hn::Sub(one, hn::Sqrt(hn::Sub(one, a))), hn::IfThenElse(positive, a, one));
  a = hn::IfThenElseZero(positive, hn::Mul(a, factor));
  red = hn::IfThenElseZero(positive, hn::Mul(red, factor));
  green = hn::IfThenElseZero(positive, hn::Mul(green, factor));
  blue = hn::IfThenElseZero(positive, hn::Mul(blue, factor));
}

// One gradient component (byte kByte of each corner word), interpolated as interpolatedGradient does.
template <int kByte>
HWY_INLINE VF GradientAxis(const VI q[8], VF fx, VF fy, VF fz) {
  const VF e00 = Lerp(ByteAsFloat<kByte>(q[0]), ByteAsFloat<kByte>(q[1]), fx);
  const VF e10 = Lerp(ByteAsFloat<kByte>(q[2]), ByteAsFloat<kByte>(q[3]), fx);
  const VF e01 = Lerp(ByteAsFloat<kByte>(q[4]), ByteAsFloat<kByte>(q[5]), fx);
  const VF e11 = Lerp(ByteAsFloat<kByte>(q[6]), ByteAsFloat<kByte>(q[7]), fx);
  return Lerp(Lerp(e00, e10, fy), Lerp(e01, e11, fy), fz);
}

// composite()'s lit weighted colour: min(a, colour * light + highlight), NaN -> a included.
HWY_INLINE VF Shade(VF colour, VF light, VF highlight, VF a) {
  const VF s = hn::Add(hn::Mul(colour, light), highlight);
  return hn::IfThenElse(hn::Lt(s, a), s, a);
}

HWY_INLINE VF Pow24(VF x) {
  const VF x2 = hn::Mul(x, x), x4 = hn::Mul(x2, x2), x8 = hn::Mul(x4, x4), x16 = hn::Mul(x8, x8);
  return hn::Mul(x16, x8);
}

// leapExit's per-axis step: p is the unclamped position, cell the located cell index on this axis.
HWY_INLINE VF AxisExit(VF t, VF p, VF d, VF inv, VI cell, VI grow) {
  const DF df;
  const DI di;
  const VI brick = hn::ShiftRight<CellGrid::kBrickShift>(cell);
  const VI positive = hn::Add(hn::Add(brick, grow), hn::Set(di, 1));
  const VI side = hn::IfThenElse(hn::RebindMask(di, hn::Gt(d, hn::Zero(df))), positive, hn::Sub(brick, grow));
  const VF bound = hn::ConvertTo(df, hn::ShiftLeft<CellGrid::kBrickShift>(side));
  const VF v = hn::Mul(hn::Sub(bound, p), inv);
  const VF smaller = hn::IfThenElse(hn::Lt(v, t), v, t);  // std::min(t, v)
  return hn::IfThenElse(hn::Eq(d, hn::Zero(df)), t, smaller);
}

// Check-and-skip rounds per pass of a skipping packet, at most (see Integrate). With one round a
// lane crossing space one sample at a time costs a whole pass per sample; more rounds let it reach
// its next non-space sample in the pass, so lanes arrive at walls together, as in basic casting.
constexpr int kSkipRounds = 16;

template <bool kShade, bool kSkip>
void Integrate(const Grid& g, const Ray* rays, const int64_t* k0, int n, const Shading& sh, Accum* acc,
               Counters& c) {
  const DF df;
  const DI di;
  constexpr int kL = kMaxPacketLanes;
  const int lanes = int(hn::Lanes(df));
  HWY_ALIGN float ox[kL] = {}, oy[kL] = {}, oz[kL] = {}, dx[kL] = {}, dy[kL] = {}, dz[kL] = {};
  HWY_ALIGN float ix[kL] = {}, iy[kL] = {}, iz[kL] = {}, step[kL] = {};
  HWY_ALIGN float invStep[kL] = {}, lx[kL] = {}, ly[kL] = {}, lz[kL] = {};
  HWY_ALIGN float a0[kL] = {}, r0[kL] = {}, g0[kL] = {}, b0[kL] = {};
  HWY_ALIGN int32_t kk[kL] = {}, cnt[kL] = {};
  double depth[kL] = {}, entryMm[kL] = {};
  for (int i = 0; i < lanes; ++i) {
    const Ray& r = rays[i < n ? i : 0];
    ox[i] = r.ox, oy[i] = r.oy, oz[i] = r.oz, dx[i] = r.dx, dy[i] = r.dy, dz[i] = r.dz;
    ix[i] = r.idx, iy[i] = r.idy, iz[i] = r.idz, step[i] = r.step, invStep[i] = r.invStep;
    lx[i] = r.lx, ly[i] = r.ly, lz[i] = r.lz;
    const Accum start = i < n ? acc[i] : Accum{};
    a0[i] = start.argb[0], r0[i] = start.argb[1], g0[i] = start.argb[2], b0[i] = start.argb[3];
    depth[i] = start.depth;
    entryMm[i] = start.entry;
    kk[i] = i < n ? int32_t(k0[i]) : 0;
    cnt[i] = i < n ? int32_t(r.count) : 0;  // padding lanes never sample
  }
  const VF vox = hn::Load(df, ox), voy = hn::Load(df, oy), voz = hn::Load(df, oz);
  const VF vdx = hn::Load(df, dx), vdy = hn::Load(df, dy), vdz = hn::Load(df, dz);
  const VF vix = hn::Load(df, ix), viy = hn::Load(df, iy), viz = hn::Load(df, iz);
  const VF vstep = hn::Load(df, step), vinvStep = hn::Load(df, invStep);
  const VF vlx = hn::Load(df, lx), vly = hn::Load(df, ly), vlz = hn::Load(df, lz);
  VF accA = hn::Load(df, a0), accR = hn::Load(df, r0), accG = hn::Load(df, g0), accB = hn::Load(df, b0);
  VI k = hn::Load(di, kk);
  const VI count = hn::Load(di, cnt);

  const VF zero = hn::Zero(df), one = hn::Set(df, 1.f), half = hn::Set(df, 0.5f);
  const VI oneI = hn::Set(di, 1), zeroI = hn::Zero(di), byteMask = hn::Set(di, 0xFF);
  const VI cnx = hn::Set(di, g.cnx), cny = hn::Set(di, g.cny), bnx = hn::Set(di, g.bnx),
           bny = hn::Set(di, g.bny);
  const bool bricked = g.bricked;
  const VI sampleBrickX = hn::Set(di, int32_t(g.brickStrideX)),
           sampleBrickY = hn::Set(di, int32_t(g.brickStrideY)),
           sampleBrickZ = hn::Set(di, int32_t(g.brickStrideZ));
  const VI rowStride = hn::Set(di, int32_t(g.rowStride)), sliceStride = hn::Set(di, int32_t(g.sliceStride));
  const VF cutoff = hn::Set(df, sh.cutoff);
  const VF segLo = hn::Set(df, g.segmentLo), segHi = hn::Set(df, g.segmentHi);
  const VF segScale = hn::Set(df, g.segmentScale);
  const VI segLastLower = hn::Set(di, g.segmentNodes - 2), segNodes = hn::Set(di, g.segmentNodes);
  const VI kStart = k;
  const VF clearBelow = hn::Set(df, g.segmentClearBelow);
  const VF ka = hn::Set(df, Shading::ka), kd = hn::Set(df, Shading::kd), ks = hn::Set(df, Shading::ks);
  const VF jumpCap = hn::Set(df, float(1 << 30));  // at least any packet ray's sample count

  uint64_t samples = 0, shaded = 0, composited = 0, checks = 0, leaps = 0;
  auto live = hn::Lt(k, count);            // neither ended nor terminated
  const auto none = hn::Lt(count, zeroI);  // all false: counts are never negative
  auto entered = none;                     // the lanes' first non-space sample is still to come
  // integrateExact's state per lane: front holds sample k - 1 (held), which lies in a non-space cell
  // (closing). Basic holds every sample after the first.
  VF front = zero;
  auto held = none, closing = none;
  // Lanes that skipped their last sample by one step in an iteration that computed every lane's value:
  // front holds that value, the one integrateExact re-evaluates (counted as a sample when used).
  auto carried = none;
  // The check policy (Grid::trustChecks): non-space checks in a row, and the first sample checked again.
  VI trusted = zeroI, checkFrom = kStart;
  const VI trustChecks = hn::Set(di, g.trustChecks), uncheckedAfter = hn::Set(di, 1 + g.uncheckedSamples);
  auto pending = none;  // lanes whose current sample was checked (non-space or closing) in a skip round

  // integrateExact's check and skip for the lanes in `active` at their sample k, located in cell
  // (lix, liy, liz) at unclamped (x, y, z): counts the checks, applies the check policy, advances the
  // skipping lanes (by a brick leap or one sample) and returns them; space gets the active lanes' check
  // result, oneStep the lanes that skipped exactly one sample.
  auto checkAndSkip = [&](MI active, VI lix, VI liy, VI liz, VF x, VF y, VF z, MI& space,
                          MI& oneStep) HWY_ATTR {
    const auto checking = hn::AndNot(hn::Lt(k, checkFrom), active);
    space = none;
    oneStep = none;
    VI far = zeroI;
    if (!hn::AllFalse(di, checking)) {
      checks += hn::CountTrue(di, checking);
      // The brick distance of every checking lane's cell is gathered beside its code rather than after
      // it: only the lanes that skip use it, but the two gathers then overlap.
      if (g.spaceSegmentsVanish) {
        const VI brick = hn::IfThenElseZero(
            checking,
            hn::Add(hn::ShiftRight<CellGrid::kBrickShift>(lix),
                    hn::Mul(bnx, hn::Add(hn::ShiftRight<CellGrid::kBrickShift>(liy),
                                         hn::Mul(bny, hn::ShiftRight<CellGrid::kBrickShift>(liz))))));
        far = hn::And(WordsAt(g.brickDistance, brick), byteMask);
      }
      // Lanes not checking read the first code, which stays in cache, instead of missing on their own.
      const VI cell =
          hn::IfThenElseZero(checking, hn::Add(lix, hn::Mul(cnx, hn::Add(liy, hn::Mul(cny, liz)))));
      const VI code = hn::And(WordsAt(g.codes, cell), byteMask);
      space = hn::And(checking, hn::Eq(code, zeroI));
      trusted = hn::IfThenElse(space, zeroI, hn::IfThenElse(checking, hn::Add(trusted, oneI), trusted));
      const auto trust = hn::And(hn::AndNot(space, checking), hn::Not(hn::Lt(trusted, trustChecks)));
      checkFrom = hn::IfThenElse(trust, hn::Add(k, uncheckedAfter), checkFrom);
    }
    const auto skip = g.spaceSegmentsVanish ? hn::AndNot(closing, space) : none;
    if (hn::AllFalse(di, skip)) return skip;
    const auto leapable = hn::And(skip, hn::Gt(far, zeroI));
    VI next = hn::Add(k, oneI);
    if (!hn::AllFalse(di, leapable)) {
      const VI grow = hn::Sub(far, oneI);
      VF t = hn::Set(df, std::numeric_limits<float>::infinity());
      t = AxisExit(t, x, vdx, vix, lix, grow);
      t = AxisExit(t, y, vdy, viy, liy, grow);
      t = AxisExit(t, z, vdz, viz, liz, grow);
      const VF jump = hn::Mul(t, vinvStep);
      const auto leap = hn::And(leapable, hn::RebindMask(di, hn::Ge(jump, one)));
      // k += min(int64(jump), count) + 1; a jump beyond 2^30 samples ends the ray either way.
      const VI jumped = hn::Add(hn::Add(k, hn::Min(hn::ConvertTo(di, StdMin(jump, jumpCap)), count)), oneI);
      next = hn::IfThenElse(leap, jumped, next);
      leaps += hn::CountTrue(di, leap);
    }
    oneStep = hn::And(skip, hn::Eq(next, hn::Add(k, oneI)));
    k = hn::IfThenElse(skip, next, k);
    held = hn::AndNot(skip, held);
    return skip;
  };
  while (!hn::AllFalse(di, live)) {
    const VF s = hn::Mul(hn::ConvertTo(df, k), vstep);
    const VF x = hn::Add(vox, hn::Mul(s, vdx)), y = hn::Add(voy, hn::Mul(s, vdy)),
             z = hn::Add(voz, hn::Mul(s, vdz));
    VI lix, liy, liz;
    VF fx, fy, fz;
    Locate(g, x, y, z, lix, liy, liz, fx, fy, fz);

    auto sampling = live;
    auto space = none;    // basic never asks; nor do lanes the check policy leaves unchecked
    auto oneStep = none;  // lanes skipping this sample to the next one
    if constexpr (kSkip) {
      const auto skip = checkAndSkip(hn::AndNot(pending, live), lix, liy, liz, x, y, z, space, oneStep);
      pending = none;
      sampling = hn::AndNot(skip, live);
      // Lanes that skipped check their next samples now, up to kSkipRounds in all, rather than one per
      // pass of the whole packet: a lane that finds a non-space (or closing) sample is left pending,
      // its check done, and samples it in the next pass. Their value computed below is that of the
      // sample skipped here, so only a lane that stops at the very next sample carries it.
      auto active = hn::And(skip, hn::Lt(k, count));
      for (int round = 1; round < kSkipRounds && !hn::AllFalse(di, active); ++round) {
        const VF rs = hn::Mul(hn::ConvertTo(df, k), vstep);
        const VF rx = hn::Add(vox, hn::Mul(rs, vdx)), ry = hn::Add(voy, hn::Mul(rs, vdy)),
                 rz = hn::Add(voz, hn::Mul(rs, vdz));
        VI rix, riy, riz;
        VF unusedX, unusedY, unusedZ;  // weights: only the cell is checked
        Locate(g, rx, ry, rz, rix, riy, riz, unusedX, unusedY, unusedZ);
        auto roundSpace = none, roundOneStep = none;
        const auto again = checkAndSkip(active, rix, riy, riz, rx, ry, rz, roundSpace, roundOneStep);
        pending = hn::Or(pending, hn::AndNot(again, active));
        if (round == 1) oneStep = hn::AndNot(again, oneStep);
        active = hn::And(again, hn::Lt(k, count));
      }
      if (hn::AllFalse(di, sampling)) {
        carried = none;  // no value computed this time
        live = hn::And(live, hn::Lt(k, count));
        continue;
      }
      // integrateExact's first sample in a non-space cell (once per call and ray).
      const auto entering = hn::AndNot(entered, hn::AndNot(space, sampling));
      if (!hn::AllFalse(di, entering)) {
        HWY_ALIGN int32_t kNow[kL], lane[kL];
        hn::Store(k, di, kNow);
        hn::Store(hn::VecFromMask(di, entering), di, lane);
        for (int i = 0; i < lanes; ++i)
          if (lane[i]) entryMm[i] = rays[i].tEnter + double(kNow[i]) * double(rays[i].step);
        entered = hn::Or(entered, entering);
      }
    }

    const VF v = Trilinear(
        g,
        SampleIndex(bricked, rowStride, sliceStride, sampleBrickX, sampleBrickY, sampleBrickZ, lix, liy, liz),
        fx, fy, fz);
    samples += hn::CountTrue(di, sampling);

    // The segment from sample k - 1, re-evaluated where it was skipped (integrateExact's !held).
    const auto segment = hn::And(sampling, hn::Gt(k, kStart));
    if constexpr (kSkip) {
      const auto unheld = hn::AndNot(held, segment);
      samples += hn::CountTrue(di, unheld);  // carried or re-evaluated, integrateExact's one sample
      const auto reevaluate = hn::AndNot(carried, unheld);
      if (!hn::AllFalse(di, reevaluate)) {
        const VF previous = SampleValue(g, hn::Sub(k, oneI), vstep, vox, voy, voz, vdx, vdy, vdz);
        front = hn::IfThenElse(hn::RebindMask(df, reevaluate), previous, front);
      }
    }

    // composite(): segments below the clear value are transparent without a lookup; then the segment
    // table at (front, v), opacity first.
    const auto looked = hn::AndNot(hn::RebindMask(di, hn::Lt(hn::Max(front, v), clearBelow)), segment);
    VI ia = zeroI, ib = zeroI;
    VF fa = zero, fb = zero, a = zero;
    VI e = zeroI;
    if (!hn::AllFalse(di, looked)) {
      SegmentCoordinate(front, segLo, segHi, segScale, segLastLower, ia, fa);
      SegmentCoordinate(v, segLo, segHi, segScale, segLastLower, ib, fb);
      // Lanes without a lookup read node pair 0, which stays in cache, instead of missing on their own.
      e = hn::IfThenElseZero(looked, hn::ShiftLeft<2>(hn::Add(hn::Mul(ia, segNodes), ib)));
      a = SegmentAlpha(g.segments, e, 4 * g.segmentNodes, fb, fa);
    }
    const auto visible = hn::And(looked, hn::RebindMask(di, hn::Gt(a, zero)));
    if (!hn::AllFalse(di, visible)) {
      e = hn::IfThenElseZero(visible, e);  // the colours and the centroid only for visible lanes
      composited += hn::CountTrue(di, visible);
      const auto visibleF = hn::RebindMask(df, visible);
      const auto firstHit = hn::And(visibleF, hn::Eq(accA, zero));
      if (!hn::AllFalse(df, firstHit)) {
        HWY_ALIGN int32_t kNow[kL];
        HWY_ALIGN int32_t hitLane[kL];
        hn::Store(k, di, kNow);
        hn::Store(hn::VecFromMask(di, hn::RebindMask(di, firstHit)), di, hitLane);
        for (int i = 0; i < lanes; ++i)
          if (hitLane[i]) depth[i] = rays[i].tEnter + double(kNow[i]) * double(rays[i].step);
      }
      // The midpoint's value splits the segment into its two halves (composite()).
      const VF midMm = hn::Mul(hn::Add(hn::ConvertTo(df, hn::Sub(k, oneI)), half), vstep);
      const VF middle = ValueAt(g, midMm, vox, voy, voz, vdx, vdy, vdz);
      VI im = zeroI;
      VF fm = zero;
      SegmentCoordinate(middle, segLo, segHi, segScale, segLastLower, im, fm);
      VF light = one, specular = zero;  // composite()'s lit and specular: unlit unless shaded
      if constexpr (kShade) {
        // composite()'s centroid of the segment, located as locate() does.
        const VF centre = SegmentCentre(g.segmentCentres, hn::ShiftRight<2>(e), g.segmentNodes, fb, fa);
        const VF sm = hn::Mul(hn::Add(hn::ConvertTo(df, hn::Sub(k, oneI)), centre), vstep);
        VI mix, miy, miz;
        VF mfx, mfy, mfz;
        Locate(g, hn::Add(vox, hn::Mul(sm, vdx)), hn::Add(voy, hn::Mul(sm, vdy)),
               hn::Add(voz, hn::Mul(sm, vdz)), mix, miy, miz, mfx, mfy, mfz);
        // interpolatedGradient(): the cell's gradient brick, built first where a lane needs it; each
        // corner's int8 x, y, z in one word.
        const VI brick =
            hn::Add(hn::ShiftRight<CellGrid::kBrickShift>(mix),
                    hn::Mul(bnx, hn::Add(hn::ShiftRight<CellGrid::kBrickShift>(miy),
                                         hn::Mul(bny, hn::ShiftRight<CellGrid::kBrickShift>(miz)))));
        const int32_t* states = reinterpret_cast<const int32_t*>(g.gradients->states());
        VI state = IntsAt(states, brick);
        const VI firstSlot = hn::Set(di, int32_t(GradientBricks::kFirstSlot));
        const auto unbuilt = hn::And(visible, hn::Lt(state, firstSlot));
        if (!hn::AllFalse(di, unbuilt)) {
          HWY_ALIGN int32_t brickIndex[kL], need[kL];
          hn::Store(brick, di, brickIndex);
          hn::Store(hn::VecFromMask(di, unbuilt), di, need);
          for (int i = 0; i < lanes; ++i)
            if (need[i]) g.gradients->ensure(size_t(brickIndex[i]));
          state = IntsAt(states, brick);
        }
        const VI bytesPerVoxel = hn::Set(di, int32_t(GradientBricks::kStepX)),
                 voxelsPerAxis = hn::Set(di, GradientBricks::kVoxelsPerAxis),
                 cellInBrick = hn::Set(di, CellGrid::kBrickMask);
        const VI local = hn::Add(
            hn::And(mix, cellInBrick),
            hn::Mul(voxelsPerAxis,
                    hn::Add(hn::And(miy, cellInBrick), hn::Mul(voxelsPerAxis, hn::And(miz, cellInBrick)))));
        const VI slotBytes =
            hn::Mul(hn::Sub(state, firstSlot), hn::Set(di, int32_t(GradientBricks::kBrickBytes)));
        // Lanes without a visible sample may see an unbuilt brick: they read the pool's first word.
        const VI gBase = hn::IfThenElseZero(visible, hn::Add(slotBytes, hn::Mul(local, bytesPerVoxel)));
        constexpr int32_t sx = GradientBricks::kStepX, sy = GradientBricks::kStepY,
                          sz = GradientBricks::kStepZ;
        // Corners in interpolatedGradient's order: (0, sx), (sy, sy+sx), (sz, sz+sx), (sz+sy, sz+sy+sx).
        const int32_t offsets[8] = {0, sx, sy, sy + sx, sz, sz + sx, sz + sy, sz + sy + sx};
        // Each corner pair (c, c + sx) from one 64-bit word at c: the +x corner is the 32 bits at c + 3.
        VI q[8];
        static_assert(GradientBricks::kStepX == 3);
        const int32_t pairOffsets[4] = {offsets[0], offsets[2], offsets[4], offsets[6]};
        VI low[4], high[4];
        FourWordPairsAt(g.gradients->pool(), gBase, pairOffsets, low, high);
        for (size_t i = 0; i < 4; ++i) {
          q[2 * i] = low[i];
          q[2 * i + 1] = hn::Or(hn::And(hn::ShiftRight<24>(low[i]), byteMask), hn::ShiftLeft<8>(high[i]));
        }
        const VF gx = GradientAxis<0>(q, mfx, mfy, mfz);
        const VF gy = GradientAxis<1>(q, mfx, mfy, mfz);
        const VF gz = GradientAxis<2>(q, mfx, mfy, mfz);
        const VF len2 = hn::Add(hn::Add(hn::Mul(gx, gx), hn::Mul(gy, gy)), hn::Mul(gz, gz));
        const auto lit = hn::Gt(len2, one);
        const VF dot = hn::Add(hn::Add(hn::Mul(gx, vlx), hn::Mul(gy, vly)), hn::Mul(gz, vlz));
        const VF ndl = hn::Div(hn::Abs(dot), hn::Sqrt(len2));
        const VF diffuse = hn::IfThenElse(lit, ndl, one);
        specular = hn::IfThenElse(lit, Pow24(ndl), zero);
        light = hn::Add(ka, hn::Mul(kd, diffuse));
        shaded += hn::CountTrue(di, visible);
      }
      auto going = visible;  // lanes still compositing this segment
      for (int h = 0; h < 2; ++h) {
        const VI pair = h == 0 ? hn::Add(hn::Mul(ia, segNodes), im) : hn::Add(hn::Mul(im, segNodes), ib);
        const VF wBack = h == 0 ? fm : fb, wFront = h == 0 ? fa : fm;
        const VI eh = hn::IfThenElseZero(going, hn::ShiftLeft<2>(pair));
        VF ha, red, green, blue;
        SegmentEntry(g.segments, eh, 4 * g.segmentNodes, wBack, wFront, ha, red, green, blue);
        HalfSegment(ha, red, green, blue);
        const auto adds = hn::And(going, hn::RebindMask(di, hn::Gt(ha, zero)));
        if (hn::AllFalse(di, adds)) continue;
        if constexpr (kShade) {
          const VF highlight = hn::Mul(hn::Mul(ks, specular), ha);
          red = Shade(red, light, highlight, ha), green = Shade(green, light, highlight, ha);
          blue = Shade(blue, light, highlight, ha);
        }
        const auto addsF = hn::RebindMask(df, adds);
        const VF w = hn::Sub(one, accA);
        accA = hn::IfThenElse(addsF, hn::Add(accA, hn::Mul(w, ha)), accA);
        accR = hn::IfThenElse(addsF, hn::Add(accR, hn::Mul(w, red)), accR);
        accG = hn::IfThenElse(addsF, hn::Add(accG, hn::Mul(w, green)), accG);
        accB = hn::IfThenElse(addsF, hn::Add(accB, hn::Mul(w, blue)), accB);
        const auto opaque = hn::And(adds, hn::RebindMask(di, hn::Ge(accA, cutoff)));
        if (!hn::AllFalse(di, opaque)) {
          // composite()'s termination: every lane divided by the alpha reached (IEEE division).
          const auto opaqueF = hn::RebindMask(df, opaque);
          accR = hn::IfThenElse(opaqueF, hn::Div(accR, accA), accR);
          accG = hn::IfThenElse(opaqueF, hn::Div(accG, accA), accG);
          accB = hn::IfThenElse(opaqueF, hn::Div(accB, accA), accB);
          accA = hn::IfThenElse(opaqueF, hn::Div(accA, accA), accA);
          going = hn::AndNot(opaque, going);
          live = hn::AndNot(opaque, live);
        }
      }
    }
    front = hn::IfThenElse(hn::RebindMask(df, hn::Or(sampling, oneStep)), v, front);
    if constexpr (kSkip) {
      carried = oneStep;
      held = hn::Or(held, sampling);
      closing = hn::Or(hn::AndNot(space, sampling), hn::AndNot(sampling, closing));
    }
    k = hn::IfThenElse(sampling, hn::Add(k, oneI), k);
    live = hn::And(live, hn::Lt(k, count));
  }

  hn::Store(hn::Min(k, count), di, kk);  // where each lane stopped (past its last sample used)
  uint64_t spanned = 0;
  for (int i = 0; i < n; ++i) spanned += uint64_t(std::max<int64_t>(int64_t(kk[i]) - k0[i], 0));
  hn::Store(accA, df, a0);
  hn::Store(accR, df, r0);
  hn::Store(accG, df, g0);
  hn::Store(accB, df, b0);
  for (int i = 0; i < n; ++i) {
    acc[i].argb = F4{a0[i], r0[i], g0[i], b0[i]};
    acc[i].depth = depth[i];
    acc[i].entry = entryMm[i];
  }
  c.samples += samples;
  c.shaded += shaded;
  c.composited += composited;
  c.cellChecks += checks;
  c.leaps += leaps;
  c.spanned += spanned;
}

void IntegratePacket(const Grid& g, const Ray* rays, const int64_t* k0, int n, bool skipping, bool shade,
                     const Shading& sh, Accum* acc, Counters& c) {
  if (skipping) {
    if (shade)
      Integrate<true, true>(g, rays, k0, n, sh, acc, c);
    else
      Integrate<false, true>(g, rays, k0, n, sh, acc, c);
  } else {
    if (shade)
      Integrate<true, false>(g, rays, k0, n, sh, acc, c);
    else
      Integrate<false, false>(g, rays, k0, n, sh, acc, c);
  }
}

int PacketWidth() {
  return int(hn::Lanes(DF()));
}
const char* PacketTargetName() {
  return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace corridor::kernels
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace corridor::kernels {

HWY_EXPORT(IntegratePacket);
HWY_EXPORT(PacketWidth);
HWY_EXPORT(PacketTargetName);

bool packetsSupport(const Grid& g) {
  const double voxels = double(g.sampleCount);
  const double cells = double(g.cnx) * double(g.cny) * double(g.cnz);
  const double gradientBytes =
      double(g.gradients ? g.gradients->brickCount() : 0) * GradientBricks::kBrickBytes;
  // Sample byte offsets, cell indices and gradient pool offsets must stay below 2^31.
  return g.sx == 1 && voxels * 2.0 + 8.0 < 2147483648.0 && cells < 2147483648.0 &&
         gradientBytes < 2147483648.0;
}

void integratePacket(const Grid& g, const Ray* rays, const int64_t* k0, int n, bool skipping, bool shade,
                     const Shading& sh, Accum* acc, Counters& c) {
  HWY_DYNAMIC_DISPATCH(IntegratePacket)(g, rays, k0, n, skipping, shade, sh, acc, c);
}

int packetWidth() {
  return HWY_DYNAMIC_DISPATCH(PacketWidth)();
}
const char* packetTargetName() {
  return HWY_DYNAMIC_DISPATCH(PacketTargetName)();
}

std::vector<int64_t> packetTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

#if CORRIDOR_CHECK_GATHERS
namespace {
// True when ASan's shadow bytes of the first and the last 8-byte granule of [at, at + bytes) are zero
// (every byte of both granules addressable), so the region (bytes <= 8) certainly is; false means
// "ask __asan_region_is_poisoned". Reads the shadow itself, hence not instrumented.
__attribute__((no_sanitize("address"))) bool surelyAddressable(const char* at, int bytes) {
  static const auto mapping = [] {
    size_t scale = 0, offset = 0;
    __asan_get_shadow_mapping(&scale, &offset);
    return std::pair<size_t, size_t>(scale, offset);
  }();
  const uintptr_t first = reinterpret_cast<uintptr_t>(at), last = first + uintptr_t(bytes) - 1;
  // No lambda here: it would be instrumented, and ASan's check of a shadow byte faults.
  const int8_t* shadowFirst = reinterpret_cast<const int8_t*>((first >> mapping.first) + mapping.second);
  const int8_t* shadowLast = reinterpret_cast<const int8_t*>((last >> mapping.first) + mapping.second);
  return *shadowFirst == 0 && *shadowLast == 0;
}
}  // namespace

void checkGatheredBytes(const void* base, const int32_t* byteOffsets, int lanes, int bytes) {
  for (int i = 0; i < lanes; ++i) {
    const char* at = static_cast<const char*>(base) + byteOffsets[i];
    if (surelyAddressable(at, bytes)) continue;
    if (const void* bad = __asan_region_is_poisoned(const_cast<char*>(at), size_t(bytes))) {
      std::fprintf(stderr,
                   "corridor: packet gather lane %d of %d reads %d bytes at offset %d: not addressable\n", i,
                   lanes, bytes, int(byteOffsets[i]));
      // ASan's own report (with the allocation the address belongs to) for the first bad byte.
      (void)*static_cast<const volatile char*>(bad);
      std::abort();
    }
  }
}
#endif

void forcePacketTarget(int64_t target) {
  hwy::SetSupportedTargetsForTest(target);
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}

bool selectPacketTarget(const char* name) {
  auto lower = [](std::string s) {
    for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  std::string wanted = lower(name ? name : "");
  if (wanted == "best") {
    forcePacketTarget(0);
    return true;
  }
  if (wanted == "avx512") wanted = "avx3";
  const std::string before = lower(packetTargetName());
  forcePacketTarget(0);  // every target this CPU runs, to choose among
  int64_t found = 0, previous = 0;
  for (const int64_t target : packetTargets()) {
    const std::string targetName = lower(hwy::TargetName(target));
    if (targetName == wanted) found = target;
    if (targetName == before) previous = target;
  }
  forcePacketTarget(found ? found : previous);
  return found != 0;
}

}  // namespace corridor::kernels
#endif  // HWY_ONCE
