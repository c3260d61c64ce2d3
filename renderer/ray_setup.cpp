// setupRayRow: setupRay (ray_setup.h) for a row of pixels, one pixel per double lane. Compiled once per
// instruction set by Highway's foreach_target and dispatched at run time.
#include "renderer/ray_setup.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/ray_setup.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace corridor {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DD = hn::CappedTag<double, 8>;
using VD = hn::Vec<DD>;

// std::max(a, b) is (a < b) ? b : a and std::min(a, b) is (b < a) ? b : a.
HWY_INLINE VD StdMax(VD a, VD b) {
  return hn::IfThenElse(hn::Lt(a, b), b, a);
}
HWY_INLINE VD StdMin(VD a, VD b) {
  return hn::IfThenElse(hn::Lt(b, a), b, a);
}

void SetupRayRow(const RaySetup& s, int py, int px0, int n, kernels::Ray* rays, uint8_t* hit) {
  const DD dd;
  constexpr int kMaxLanes = 8;
  const int lanes = int(hn::Lanes(dd));
  const CameraFrame& f = s.frame;
  const bool perspective = f.projection == Projection::Perspective;
  const double ny = 1.0 - (py + 0.5) * f.ndcPerPixelY;  // CameraFrame::ray's row coordinate
  const double inf = std::numeric_limits<double>::infinity();
  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0), infinity = hn::Set(dd, inf);
  HWY_ALIGN double ex[kMaxLanes], ey[kMaxLanes], ez[kMaxLanes], dxs[kMaxLanes], dys[kMaxLanes],
      dzs[kMaxLanes];
  HWY_ALIGN double ix[kMaxLanes], iy[kMaxLanes], iz[kMaxLanes], wx[kMaxLanes], wy[kMaxLanes], wz[kMaxLanes];
  HWY_ALIGN double enter[kMaxLanes], count[kMaxLanes], ok[kMaxLanes];
  for (int first = 0; first < n; first += lanes) {
    // Pixel centres px + 0.5 (whole numbers and halves are exact).
    const VD px = hn::Add(hn::Iota(dd, double(px0 + first)), hn::Set(dd, 0.5));
    const VD nx = hn::Sub(hn::Mul(px, hn::Set(dd, f.ndcPerPixelX)), one);
    VD owx, owy, owz, dwx, dwy, dwz;
    if (perspective) {
      // v = forward + (nx tanHalfX) right + (ny tanHalfY) up, then v / |v|.
      const VD a = hn::Mul(nx, hn::Set(dd, f.tanHalfX));
      const double b = ny * f.tanHalfY;
      const VD vx = hn::Add(hn::Add(hn::Set(dd, f.forward.x), hn::Mul(a, hn::Set(dd, f.right.x))),
                            hn::Set(dd, b * f.up.x));
      const VD vy = hn::Add(hn::Add(hn::Set(dd, f.forward.y), hn::Mul(a, hn::Set(dd, f.right.y))),
                            hn::Set(dd, b * f.up.y));
      const VD vz = hn::Add(hn::Add(hn::Set(dd, f.forward.z), hn::Mul(a, hn::Set(dd, f.right.z))),
                            hn::Set(dd, b * f.up.z));
      const VD len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy)), hn::Mul(vz, vz)));
      owx = hn::Set(dd, f.eye.x), owy = hn::Set(dd, f.eye.y), owz = hn::Set(dd, f.eye.z);
      dwx = hn::Div(vx, len), dwy = hn::Div(vy, len), dwz = hn::Div(vz, len);
    } else {
      // origin = eye + (nx halfWidth) right + (ny halfHeight) up; direction = forward.
      const VD a = hn::Mul(nx, hn::Set(dd, f.halfWidthMm));
      const double b = ny * f.halfHeightMm;
      owx =
          hn::Add(hn::Add(hn::Set(dd, f.eye.x), hn::Mul(a, hn::Set(dd, f.right.x))), hn::Set(dd, b * f.up.x));
      owy =
          hn::Add(hn::Add(hn::Set(dd, f.eye.y), hn::Mul(a, hn::Set(dd, f.right.y))), hn::Set(dd, b * f.up.y));
      owz =
          hn::Add(hn::Add(hn::Set(dd, f.eye.z), hn::Mul(a, hn::Set(dd, f.right.z))), hn::Set(dd, b * f.up.z));
      dwx = hn::Set(dd, f.forward.x), dwy = hn::Set(dd, f.forward.y), dwz = hn::Set(dd, f.forward.z);
    }
    // To voxel units.
    const VD o[3] = {hn::Mul(hn::Sub(owx, hn::Set(dd, s.volumeOrigin.x)), hn::Set(dd, s.invSpacing.x)),
                     hn::Mul(hn::Sub(owy, hn::Set(dd, s.volumeOrigin.y)), hn::Set(dd, s.invSpacing.y)),
                     hn::Mul(hn::Sub(owz, hn::Set(dd, s.volumeOrigin.z)), hn::Set(dd, s.invSpacing.z))};
    const VD d[3] = {hn::Mul(dwx, hn::Set(dd, s.invSpacing.x)), hn::Mul(dwy, hn::Set(dd, s.invSpacing.y)),
                     hn::Mul(dwz, hn::Set(dd, s.invSpacing.z))};
    // clipToBox, every axis on every lane; an axis the ray does not move along only decides a miss.
    VD t0 = zero, t1 = infinity;
    auto missed = hn::Lt(one, zero);  // all false
    VD inv[3];
    for (int a = 0; a < 3; ++a) {
      const VD lo = hn::Set(dd, s.boxLo[a]), hi = hn::Set(dd, s.boxHi[a]);
      const auto still = hn::Eq(d[a], zero);
      inv[a] = hn::IfThenElse(still, infinity, hn::Div(one, d[a]));
      missed = hn::Or(missed, hn::And(still, hn::Or(hn::Lt(o[a], lo), hn::Gt(o[a], hi))));
      const VD ta = hn::Mul(hn::Sub(lo, o[a]), inv[a]), tb = hn::Mul(hn::Sub(hi, o[a]), inv[a]);
      const auto swap = hn::Gt(ta, tb);
      const VD near = hn::IfThenElse(swap, tb, ta), far = hn::IfThenElse(swap, ta, tb);
      t0 = hn::IfThenElse(still, t0, StdMax(t0, near));
      t1 = hn::IfThenElse(still, t1, StdMin(t1, far));
    }
    const VD samples = hn::Add(hn::Floor(hn::Mul(hn::Sub(t1, t0), hn::Set(dd, s.invStep))), one);
    const auto inside = hn::And(hn::AndNot(missed, hn::Le(t0, t1)), hn::Ge(samples, one));
    hn::Store(hn::Add(o[0], hn::Mul(t0, d[0])), dd, ex);
    hn::Store(hn::Add(o[1], hn::Mul(t0, d[1])), dd, ey);
    hn::Store(hn::Add(o[2], hn::Mul(t0, d[2])), dd, ez);
    hn::Store(d[0], dd, dxs), hn::Store(d[1], dd, dys), hn::Store(d[2], dd, dzs);
    hn::Store(inv[0], dd, ix), hn::Store(inv[1], dd, iy), hn::Store(inv[2], dd, iz);
    hn::Store(dwx, dd, wx), hn::Store(dwy, dd, wy), hn::Store(dwz, dd, wz);
    hn::Store(t0, dd, enter);
    hn::Store(StdMin(samples, hn::Set(dd, 1e12)), dd, count);
    hn::Store(hn::IfThenElseZero(inside, one), dd, ok);
    for (int i = 0; i < lanes && first + i < n; ++i) {
      kernels::Ray& r = rays[first + i];
      hit[first + i] = ok[i] != 0.0;
      if (!hit[first + i]) continue;
      r.ox = float(ex[i]), r.oy = float(ey[i]), r.oz = float(ez[i]);
      r.dx = float(dxs[i]), r.dy = float(dys[i]), r.dz = float(dzs[i]);
      r.idx = float(ix[i]), r.idy = float(iy[i]), r.idz = float(iz[i]);
      r.step = float(s.step);
      r.invStep = float(s.invStep);
      r.lx = float(-wx[i]), r.ly = float(-wy[i]), r.lz = float(-wz[i]);
      r.tEnter = enter[i];
      r.count = int64_t(count[i]);
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace corridor
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace corridor {

HWY_EXPORT(SetupRayRow);

void setupRayRow(const RaySetup& s, int py, int px0, int n, kernels::Ray* rays, uint8_t* hit) {
  HWY_DYNAMIC_DISPATCH(SetupRayRow)(s, py, px0, n, rays, hit);
}

}  // namespace corridor
#endif  // HWY_ONCE
