#pragma once
// Small volumes and cameras shared by the renderer tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>

#include "renderer/ray_kernels.h"
#include "renderer/renderer.h"
#include "renderer/volume.h"

namespace corridor::test {

inline std::shared_ptr<Volume> makeVolume(glm::ivec3 dims, glm::dvec3 spacing, int16_t fill) {
  auto v = std::make_shared<Volume>();
  v->dims = dims;
  v->spacing = spacing;
  v->hu.assign(v->voxelCount(), fill);
  return v;
}

// Air with random soft-tissue blobs and noise: a volume with space and non-space cells in any mix.
inline std::shared_ptr<Volume> makeRandomBlobs(uint32_t seed, glm::ivec3 dims, glm::dvec3 spacing) {
  std::mt19937 rng(seed);
  auto v = makeVolume(dims, spacing, -1000);
  std::uniform_real_distribution<double> ux(0, dims.x - 1), uy(0, dims.y - 1), uz(0, dims.z - 1),
      ur(1.0, 5.0);
  std::normal_distribution<double> noise(0, 20);
  struct Blob {
    double x, y, z, r;
  };
  std::vector<Blob> blobs;
  for (int i = 0; i < 12; ++i) blobs.push_back({ux(rng), uy(rng), uz(rng), ur(rng)});
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x) {
        double hu = -1000;
        for (const Blob& b : blobs) {
          double d = std::sqrt((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z));
          if (d < b.r + 1) hu = std::max(hu, -1000 + 1040 * std::clamp(b.r + 1 - d, 0.0, 1.0));
        }
        v->hu[v->index(x, y, z)] = int16_t(std::lround(std::clamp(hu + noise(rng), -1024.0, 3071.0)));
      }
  return v;
}

// A kernel ray from voxel position `origin` along the world unit direction `dir`, with a 0.35 mm
// step, as Renderer sets rays up: voxels per mm, their inverses (infinite on an axis the ray does not
// move along) and the headlight towards the eye. tEnter and count are the caller's.
inline kernels::Ray rayFromVoxel(const Volume& vol, glm::dvec3 origin, glm::dvec3 dir, double tEnter,
                                 int64_t count) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  const glm::dvec3 d = dir / vol.spacing;
  kernels::Ray r{};
  r.ox = float(origin.x), r.oy = float(origin.y), r.oz = float(origin.z);
  r.dx = float(d.x), r.dy = float(d.y), r.dz = float(d.z);
  r.idx = d.x != 0 ? float(1 / d.x) : inf, r.idy = d.y != 0 ? float(1 / d.y) : inf;
  r.idz = d.z != 0 ? float(1 / d.z) : inf;
  r.step = 0.35f, r.invStep = float(1.0 / 0.35);
  r.lx = float(-dir.x), r.ly = float(-dir.y), r.lz = float(-dir.z);
  r.tEnter = tEnter;
  r.count = count;
  return r;
}

inline Camera perspectiveLookAt(glm::dvec3 eye, glm::dvec3 target, double fov = 90.0) {
  Camera c = Camera::lookAt(eye, target, glm::dvec3(0, 0, 1));
  c.verticalFovDeg = fov;
  return c;
}

inline Camera parallelLookAt(glm::dvec3 eye, glm::dvec3 target, double widthMm) {
  Camera c = Camera::lookAt(eye, target, glm::dvec3(0, 0, 1));
  c.projection = Projection::Parallel;
  c.viewWidthMm = widthMm;
  return c;
}

// What a kernel-equivalence test varies between two renders of the same view.
struct FrameOptions {
  bool packets = true;
  bool shade = true;
  bool bricked = false;  // RenderSettings::brickedSamples
};

inline Image renderSmallFrame(Renderer& r, const Camera& cam, RenderMode mode, int w, int h, FrameOptions o,
                              FrameStats& stats, const Image* oracle = nullptr) {
  RenderSettings s;
  s.mode = mode;
  s.width = w;
  s.height = h;
  s.packets = o.packets;
  s.shading = o.shade;
  s.brickedSamples = o.bricked;
  Image img;
  r.render(cam, s, img, stats, oracle);
  return img;
}

inline Image renderWith(Renderer& r, const Camera& cam, RenderMode mode, int w, int h, bool shade = true,
                        int threads = 0, FrameStats* statsOut = nullptr, const Image* oracle = nullptr) {
  RenderSettings s;
  s.mode = mode;
  s.width = w;
  s.height = h;
  s.shading = shade;
  s.threads = threads;
  Image img;
  FrameStats stats;
  r.render(cam, s, img, stats, oracle);
  if (statsOut) *statsOut = stats;
  return img;
}

}  // namespace corridor::test
