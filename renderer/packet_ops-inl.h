// Private to the renderer: the lane types and the lane-by-lane operations every packet kernel shares
// (ray_packets.cpp, clear_walk.cpp), up to a sample's trilinear value, compiled per instruction set
// with the file that includes it (Highway's per-target header pattern: the guard toggles with
// HWY_TARGET_TOGGLE). Each operation performs the scalar code's IEEE operations in the scalar code's order.
#if defined(CORRIDOR_RENDERER_PACKET_OPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef CORRIDOR_RENDERER_PACKET_OPS_INL_H_
#undef CORRIDOR_RENDERER_PACKET_OPS_INL_H_
#else
#define CORRIDOR_RENDERER_PACKET_OPS_INL_H_
#endif

#include <hwy/highway.h>

#include "renderer/ray_packets.h"

HWY_BEFORE_NAMESPACE();
namespace corridor::kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::CappedTag<float, kMaxPacketLanes>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// kernels::lerp lane by lane: a separate multiply and add, never MulAdd (which may fuse).
HWY_INLINE VF Lerp(VF a, VF b, VF t) {
  return hn::Add(a, hn::Mul(t, hn::Sub(b, a)));
}
// std::max(x, lo) is (x < lo) ? lo : x and std::min(x, hi) is (hi < x) ? hi : x.
HWY_INLINE VF StdMax(VF x, VF lo) {
  return hn::IfThenElse(hn::Lt(x, lo), lo, x);
}
HWY_INLINE VF StdMin(VF x, VF hi) {
  return hn::IfThenElse(hn::Lt(hi, x), hi, x);
}

// Sanitizer builds: every lane's `bytes` bytes at base + byteOffsets are checked before a gather reads
// them (ray_packets.h, CORRIDOR_CHECK_GATHERS). Nothing otherwise.
HWY_INLINE void CheckGatherLanes(const void* base, VI byteOffsets, int bytes) {
#if CORRIDOR_CHECK_GATHERS
  HWY_ALIGN int32_t offsets[kMaxPacketLanes];
  hn::Store(byteOffsets, DI(), offsets);
  checkGatheredBytes(base, offsets, int(hn::Lanes(DI())), bytes);
#else
  (void)base, (void)byteOffsets, (void)bytes;
#endif
}

// Little-endian 32-bit words at byte offsets from base (unaligned).
HWY_INLINE VI WordsAt(const void* base, VI byteOffsets) {
  CheckGatherLanes(base, byteOffsets, 4);
  return hn::GatherOffset(DI(), static_cast<const int32_t*>(base), byteOffsets);
}
// table[index] lane by lane, for float and int32 tables.
HWY_INLINE VF FloatsAt(const float* table, VI index) {
  CheckGatherLanes(table, hn::ShiftLeft<2>(index), 4);
  return hn::GatherIndex(DF(), table, index);
}
HWY_INLINE VI IntsAt(const int32_t* table, VI index) {
  CheckGatherLanes(table, hn::ShiftLeft<2>(index), 4);
  return hn::GatherIndex(DI(), table, index);
}

// A voxel (low half) and its x neighbour (high half) of a 32-bit word of int16 samples, as floats.
HWY_INLINE VF LowSample(VI w) {
  return hn::ConvertTo(DF(), hn::ShiftRight<16>(hn::ShiftLeft<16>(w)));
}
HWY_INLINE VF HighSample(VI w) {
  return hn::ConvertTo(DF(), hn::ShiftRight<16>(w));
}

// sampleIndex() lane by lane. Linear: x + row * y + slice * z. Bricked: the brick's first sample
// (brick strides), then the voxel within it at 1, 9 and 81 samples per step (shifts and adds).
HWY_INLINE VI SampleIndex(bool bricked, VI row, VI slice, VI brickX, VI brickY, VI brickZ, VI ix, VI iy,
                          VI iz) {
  if (!bricked) return hn::Add(ix, hn::Add(hn::Mul(row, iy), hn::Mul(slice, iz)));
  static_assert(SampleBricks::kStepY == 9 && SampleBricks::kStepZ == 81);
  constexpr int shift = SampleBricks::kCellShift;
  const VI mask = hn::Set(DI(), SampleBricks::kCellMask);
  const VI brick =
      hn::Add(hn::Add(hn::Mul(hn::ShiftRight<shift>(ix), brickX), hn::Mul(hn::ShiftRight<shift>(iy), brickY)),
              hn::Mul(hn::ShiftRight<shift>(iz), brickZ));
  const VI y = hn::And(iy, mask), z = hn::And(iz, mask);
  const VI y9 = hn::Add(hn::ShiftLeft<3>(y), y);
  const VI z81 = hn::Add(hn::Add(hn::ShiftLeft<6>(z), hn::ShiftLeft<4>(z)), z);
  return hn::Add(hn::Add(brick, hn::And(ix, mask)), hn::Add(y9, z81));
}

HWY_INLINE VI SampleIndex(const Grid& g, VI ix, VI iy, VI iz) {
  const DI di;
  return SampleIndex(g.bricked, hn::Set(di, int32_t(g.rowStride)), hn::Set(di, int32_t(g.sliceStride)),
                     hn::Set(di, int32_t(g.brickStrideX)), hn::Set(di, int32_t(g.brickStrideY)),
                     hn::Set(di, int32_t(g.brickStrideZ)), ix, iy, iz);
}

// locate() lane by lane: the cell (ix, iy, iz) of voxel position (x, y, z), clamped to the volume, and
// the weights (fx, fy, fz) within it.
HWY_INLINE void Locate(const Grid& g, VF x, VF y, VF z, VI& ix, VI& iy, VI& iz, VF& fx, VF& fy, VF& fz) {
  const DF df;
  const DI di;
  const VF zero = hn::Zero(df);
  const VF cx = StdMin(StdMax(x, zero), hn::Set(df, g.maxX)),
           cy = StdMin(StdMax(y, zero), hn::Set(df, g.maxY));
  const VF cz = StdMin(StdMax(z, zero), hn::Set(df, g.maxZ));
  ix = hn::Min(hn::ConvertTo(di, cx), hn::Set(di, g.cnx - 1));
  iy = hn::Min(hn::ConvertTo(di, cy), hn::Set(di, g.cny - 1));
  iz = hn::Min(hn::ConvertTo(di, cz), hn::Set(di, g.cnz - 1));
  fx = hn::Sub(cx, hn::ConvertTo(df, ix)), fy = hn::Sub(cy, hn::ConvertTo(df, iy));
  fz = hn::Sub(cz, hn::ConvertTo(df, iz));
}

// trilinear() lane by lane: the value at weights (fx, fy, fz) in the cell whose corner (0, 0, 0) is
// sample `voxel` (SampleIndex); each 32-bit word holds a voxel (low half) and its x neighbour (high).
HWY_INLINE VF Trilinear(const Grid& g, VI voxel, VF fx, VF fy, VF fz) {
  const DI di;
  const VI huOffset = hn::ShiftLeft<1>(voxel);
  const VI w00 = WordsAt(g.hu, huOffset),
           w10 = WordsAt(g.hu, hn::Add(huOffset, hn::Set(di, int32_t(2 * g.sy))));
  const VI w01 = WordsAt(g.hu, hn::Add(huOffset, hn::Set(di, int32_t(2 * g.sz))));
  const VI w11 = WordsAt(g.hu, hn::Add(huOffset, hn::Set(di, int32_t(2 * (g.sy + g.sz)))));
  const VF c00 = Lerp(LowSample(w00), HighSample(w00), fx), c10 = Lerp(LowSample(w10), HighSample(w10), fx);
  const VF c01 = Lerp(LowSample(w01), HighSample(w01), fx), c11 = Lerp(LowSample(w11), HighSample(w11), fx);
  return Lerp(Lerp(c00, c10, fy), Lerp(c01, c11, fy), fz);
}

// Value at s mm from sample 0 (locate() and trilinear()) where only the value is needed.
HWY_INLINE VF ValueAt(const Grid& g, VF s, VF ox, VF oy, VF oz, VF dx, VF dy, VF dz) {
  VI ix, iy, iz;
  VF fx, fy, fz;
  Locate(g, hn::Add(ox, hn::Mul(s, dx)), hn::Add(oy, hn::Mul(s, dy)), hn::Add(oz, hn::Mul(s, dz)), ix, iy, iz,
         fx, fy, fz);
  return Trilinear(g, SampleIndex(g, ix, iy, iz), fx, fy, fz);
}

// Value of sample k.
HWY_INLINE VF SampleValue(const Grid& g, VI k, VF step, VF ox, VF oy, VF oz, VF dx, VF dy, VF dz) {
  return ValueAt(g, hn::Mul(hn::ConvertTo(DF(), k), step), ox, oy, oz, dx, dy, dz);
}

}  // namespace HWY_NAMESPACE
}  // namespace corridor::kernels
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
