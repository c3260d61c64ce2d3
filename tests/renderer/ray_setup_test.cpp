// SIMD ray setup (setupRayRow) against the scalar reference (setupRay), bit for bit, on every
// instruction set it was compiled for that this machine runs: perspective and parallel cameras, rays
// along the axes (direction components exactly 0), rays that miss the box, flat one-voxel axes.
#include "renderer/ray_setup.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "renderer/ray_packets.h"

namespace corridor::test {
namespace {

bool sameRay(const kernels::Ray& a, const kernels::Ray& b) {
  const float fa[] = {a.ox,  a.oy,  a.oz,   a.dx,      a.dy, a.dz, a.idx,
                      a.idy, a.idz, a.step, a.invStep, a.lx, a.ly, a.lz};
  const float fb[] = {b.ox,  b.oy,  b.oz,   b.dx,      b.dy, b.dz, b.idx,
                      b.idy, b.idz, b.step, b.invStep, b.lx, b.ly, b.lz};
  return std::memcmp(fa, fb, sizeof fa) == 0 && std::memcmp(&a.tEnter, &b.tEnter, sizeof a.tEnter) == 0 &&
         a.count == b.count;
}

RaySetup makeSetup(const Camera& camera, int w, int h, glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin,
                   double step) {
  RaySetup s{.frame = CameraFrame(camera, w, h)};
  s.volumeOrigin = origin;
  s.invSpacing = 1.0 / spacing;
  for (int a = 0; a < 3; ++a) {
    s.boxLo[a] = dims[a] > 1 ? 0.0 : -0.5;
    s.boxHi[a] = dims[a] > 1 ? double(dims[a] - 1) : 0.5;
  }
  s.step = step;
  s.invStep = 1.0 / step;
  return s;
}

// Every pixel of the image, row by row in pieces of odd lengths; returns the rays that hit.
int compareImage(const RaySetup& s, int w, int h) {
  int hits = 0;
  std::vector<kernels::Ray> rows(size_t(w) + 1);
  std::vector<uint8_t> hit(size_t(w) + 1);
  for (int py = 0; py < h; ++py)
    for (int px0 = 0; px0 < w;) {
      const int n = std::min(w - px0, 1 + (px0 * 7 + py) % 13);
      setupRayRow(s, py, px0, n, rows.data(), hit.data());
      for (int i = 0; i < n; ++i) {
        kernels::Ray want;
        const bool wantHit = setupRay(s, px0 + i, py, want);
        EXPECT_EQ(bool(hit[size_t(i)]), wantHit) << px0 + i << "," << py;
        if (wantHit && hit[size_t(i)]) {
          EXPECT_TRUE(sameRay(rows[size_t(i)], want)) << px0 + i << "," << py;
          ++hits;
        }
      }
      px0 += n;
    }
  return hits;
}

TEST(RaySetup, RowsInSimdEqualTheScalarSetupBitForBit) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int64_t target : kernels::packetTargets()) {
    kernels::forcePacketTarget(target);
    SCOPED_TRACE(kernels::packetTargetName());
    const glm::ivec3 dims(40, 30, 20);
    const glm::dvec3 spacing(0.7, 0.6, 1.1), origin(-3.0, 2.0, 5.0);
    const glm::dvec3 centre = origin + glm::dvec3(dims - 1) * spacing * 0.5;
    int hits = 0;
    for (int view = 0; view < 8; ++view) {
      Camera camera =
          Camera::lookAt(centre + glm::dvec3(u(rng), u(rng), u(rng)) * 40.0,
                         centre + glm::dvec3(u(rng), u(rng), u(rng)) * 5.0, glm::dvec3(u(rng), u(rng), 1.0));
      camera.verticalFovDeg = 30.0 + 100.0 * (u(rng) + 1.0) * 0.5;
      if (view % 2) {
        camera.projection = Projection::Parallel;
        camera.viewWidthMm = 30.0;
      }
      hits += compareImage(makeSetup(camera, 37, 29, dims, spacing, origin, 0.35), 37, 29);
    }
    // Axis-aligned views: direction components exactly zero, some rays grazing or outside the box, and a
    // flat one-voxel axis.
    Camera along = Camera::lookAt(centre + glm::dvec3(0, 0, 60), centre, glm::dvec3(0, 1, 0));
    along.projection = Projection::Parallel;
    along.viewWidthMm = 80.0;
    hits += compareImage(makeSetup(along, 33, 33, dims, spacing, origin, 0.35), 33, 33);
    hits += compareImage(makeSetup(along, 33, 33, glm::ivec3(40, 30, 1), spacing, origin, 0.25), 33, 33);
    along.projection = Projection::Perspective;
    hits += compareImage(makeSetup(along, 32, 32, dims, spacing, origin, 0.5), 32, 32);
    EXPECT_GT(hits, 1000) << "the views must see the volume";
  }
  kernels::forcePacketTarget(0);
}

}  // namespace
}  // namespace corridor::test
