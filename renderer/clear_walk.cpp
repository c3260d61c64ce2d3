// Preview's clear-sample walk (clear_walk.h): the scalar reference, and the packet form compiled once
// per instruction set by Highway's foreach_target and dispatched at run time.
#include "renderer/clear_walk.h"

#include <algorithm>

#include "renderer/ray_packets.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/clear_walk.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "renderer/packet_ops-inl.h"

HWY_BEFORE_NAMESPACE();
namespace corridor {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using kernels::HWY_NAMESPACE::DF;
using kernels::HWY_NAMESPACE::DI;
using kernels::HWY_NAMESPACE::SampleValue;
using kernels::HWY_NAMESPACE::VF;
using kernels::HWY_NAMESPACE::VI;

void WalkClearPacket(const kernels::Grid& g, const kernels::Ray* rays, int64_t* k0, const bool* walk, int n,
                     const ClearWalk& w, kernels::Counters& c) {
  const DF df;
  const DI di;
  constexpr int kL = kernels::kMaxPacketLanes;
  const int lanes = int(hn::Lanes(df));
  HWY_ALIGN float ox[kL] = {}, oy[kL] = {}, oz[kL] = {}, dx[kL] = {}, dy[kL] = {}, dz[kL] = {}, step[kL] = {};
  HWY_ALIGN int32_t kk[kL] = {}, endK[kL] = {}, cnt[kL] = {};
  for (int i = 0; i < lanes; ++i) {
    const bool on = i < n && walk[i];
    const kernels::Ray& r = rays[i < n ? i : 0];
    ox[i] = r.ox, oy[i] = r.oy, oz[i] = r.oz, dx[i] = r.dx, dy[i] = r.dy, dz[i] = r.dz, step[i] = r.step;
    kk[i] = on ? int32_t(k0[i]) : 0;
    cnt[i] = on ? int32_t(r.count) : 0;
    endK[i] = on ? int32_t(std::min<int64_t>(r.count, k0[i] + int64_t(w.maxSamples))) : 0;
  }
  const VF vox = hn::Load(df, ox), voy = hn::Load(df, oy), voz = hn::Load(df, oz);
  const VF vdx = hn::Load(df, dx), vdy = hn::Load(df, dy), vdz = hn::Load(df, dz), vstep = hn::Load(df, step);
  const VI start = hn::Load(di, kk), end = hn::Load(di, endK);
  VI k = start;
  const VF clearBelow = hn::Set(df, g.segmentClearBelow);
  auto active = hn::Lt(k, end);
  auto stopped = hn::Lt(end, start);  // all false: lanes that found a sample not below
  uint64_t samples = 0;
  // kPerPass samples per pass, k .. k + kPerPass - 1, gathered together: each counts only where every
  // one before it is below (as walkClearSamples counts them).
  constexpr int kPerPass = 2;
  while (!hn::AllFalse(di, active)) {
    VF v[kPerPass];
    decltype(active) on[kPerPass];
    for (int j = 0; j < kPerPass; ++j) {
      on[j] = j == 0 ? active : hn::And(active, hn::Lt(hn::Add(k, hn::Set(di, j)), end));
      v[j] = SampleValue(g, hn::Add(k, hn::Set(di, j)), vstep, vox, voy, voz, vdx, vdy, vdz);
    }
    auto going = active;  // below at every sample so far
    VI next = k;
    for (int j = 0; j < kPerPass; ++j) {
      const auto here = hn::And(going, on[j]);
      samples += hn::CountTrue(di, here);
      const auto below = hn::And(here, hn::RebindMask(di, hn::Lt(v[j], clearBelow)));
      stopped = hn::Or(stopped, hn::AndNot(below, here));
      next = hn::IfThenElse(below, hn::Add(k, hn::Set(di, j + 1)), next);
      going = below;
    }
    k = next;
    active = hn::And(going, hn::Lt(k, end));
  }
  c.samples += samples;
  HWY_ALIGN int32_t kNow[kL], stop[kL];
  hn::Store(k, di, kNow);
  hn::Store(hn::VecFromMask(di, stopped), di, stop);
  for (int i = 0; i < n; ++i) {
    if (!walk[i]) continue;
    // Stopped at kNow: the sample before it. Walked to the end: the last walked sample, or the ray's end.
    const int64_t at = kNow[i];
    k0[i] = stop[i] ? std::max(k0[i], at - 1) : (at == cnt[i] ? at : std::max(k0[i], at - 1));
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace corridor
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace corridor {

HWY_EXPORT(WalkClearPacket);

int64_t walkClearSamples(const kernels::Grid& g, const kernels::Ray& ray, int64_t k0, const ClearWalk& w,
                         kernels::Counters& c) {
  const int64_t end = std::min<int64_t>(ray.count, k0 + std::max<int64_t>(w.maxSamples, 0));
  for (int64_t k = k0; k < end; ++k) {
    const kernels::Loc l = kernels::sampleAt(g, ray, k);
    ++c.samples;
    if (!(kernels::trilinear(g, l) < g.segmentClearBelow)) return std::max(k0, k - 1);
  }
  // Every walked sample is below: the segment from the last one on is not known to be clear.
  return end == ray.count ? ray.count : std::max(k0, end - 1);
}

void walkClearPacket(const kernels::Grid& g, const kernels::Ray* rays, int64_t* k0, const bool* walk, int n,
                     const ClearWalk& w, kernels::Counters& c) {
  HWY_DYNAMIC_DISPATCH(WalkClearPacket)(g, rays, k0, walk, n, w, c);
}

}  // namespace corridor
#endif  // HWY_ONCE
