#pragma once
// Private to the renderer (and its tests): per-pixel ray setup, from the camera frame to a kernels::Ray
// in voxel coordinates clipped to the volume's voxel box. setupRay is the scalar reference; setupRayRow
// sets up a row of pixels in SIMD (double lanes, Highway's run-time dispatch) with the same IEEE
// operations in the same order (separate multiply and add, correctly rounded division and square root,
// std::min/std::max as the selects they are), so both give the same rays bit for bit.
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <limits>
#include <utility>

#include "renderer/camera.h"
#include "renderer/ray_kernels.h"

namespace corridor {

// Per-frame constants of ray setup.
struct RaySetup {
  CameraFrame frame;
  glm::dvec3 volumeOrigin{0.0};       // world mm of voxel (0, 0, 0)
  glm::dvec3 invSpacing{1.0};         // voxels per mm on each axis
  glm::dvec3 boxLo{0.0}, boxHi{0.0};  // voxel box the rays are clipped to
  double step = 1, invStep = 1;       // ray step, mm and 1/mm
};

// Slab test of a voxel-space ray against a box; returns false when it misses. inv gets 1/d per axis
// (infinite on axes the ray does not move along), which the kernels reuse for their own slab tests.
inline bool clipToBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi,
                      double& t0, double& t1, glm::dvec3& inv) {
  t0 = 0.0;
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      inv[a] = std::numeric_limits<double>::infinity();
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    inv[a] = 1.0 / d[a];
    double ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

// The ray through pixel (px, py)'s centre, clipped to the box, its samples step mm apart from the box
// entry; false when it misses the box (r is then unspecified).
inline bool setupRay(const RaySetup& s, int px, int py, kernels::Ray& r) {
  glm::dvec3 ow, dw;
  s.frame.ray(px + 0.5, py + 0.5, ow, dw);
  const glm::dvec3 o = (ow - s.volumeOrigin) * s.invSpacing, d = dw * s.invSpacing;
  double t0, t1;
  glm::dvec3 inv;
  if (!clipToBox(o, d, s.boxLo, s.boxHi, t0, t1, inv)) return false;
  const double n = std::floor((t1 - t0) * s.invStep) + 1.0;
  if (!(n >= 1.0)) return false;
  const glm::dvec3 e = o + t0 * d;
  r.ox = float(e.x), r.oy = float(e.y), r.oz = float(e.z);
  r.dx = float(d.x), r.dy = float(d.y), r.dz = float(d.z);
  r.idx = float(inv.x), r.idy = float(inv.y), r.idz = float(inv.z);
  r.step = float(s.step);
  r.invStep = float(s.invStep);
  r.lx = float(-dw.x), r.ly = float(-dw.y), r.lz = float(-dw.z);
  r.tEnter = t0;
  r.count = int64_t(std::min(n, 1e12));
  return true;
}

// setupRay for the n pixels px0 .. px0 + n - 1 of row py: hit[i] = setupRay(s, px0 + i, py, rays[i]).
void setupRayRow(const RaySetup& s, int py, int px0, int n, kernels::Ray* rays, uint8_t* hit);

}  // namespace corridor
