// Private to the renderer: the lane types and the small lane-by-lane operations every packet kernel
// shares (ray_packets.cpp, clear_walk.cpp), compiled per instruction set with the file that includes
// it (Highway's per-target header pattern: the guard toggles with HWY_TARGET_TOGGLE). Each operation
// performs the scalar code's IEEE operations in the scalar code's order.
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

// Little-endian 32-bit words at byte offsets from base (unaligned).
HWY_INLINE VI WordsAt(const void* base, VI byteOffsets) {
  return hn::GatherOffset(DI(), static_cast<const int32_t*>(base), byteOffsets);
}

// A voxel (low half) and its x neighbour (high half) of a 32-bit word of int16 samples, as floats.
HWY_INLINE VF LowSample(VI w) {
  return hn::ConvertTo(DF(), hn::ShiftRight<16>(hn::ShiftLeft<16>(w)));
}
HWY_INLINE VF HighSample(VI w) {
  return hn::ConvertTo(DF(), hn::ShiftRight<16>(w));
}

}  // namespace HWY_NAMESPACE
}  // namespace corridor::kernels
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
