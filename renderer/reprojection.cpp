#include "renderer/reprojection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <limits>

#include "renderer/ray_kernels.h"  // kernels::Shading: the headlight's coefficients

namespace corridor {

namespace {

constexpr uint64_t kNoSplat = std::numeric_limits<uint64_t>::max();
constexpr uint8_t kCastAge = 255;
constexpr int kRefreshBlockPx = 8;
constexpr int kSearchSteps = 4;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The Image depth convention: distance along the ray from the eye (perspective) or from the image plane
// (parallel).
double depthIn(const CameraFrame& frame, const glm::dvec3& world) {
  if (frame.projection == Projection::Perspective) return glm::length(world - frame.eye);
  return glm::dot(world - frame.eye, frame.forward);
}

glm::dvec3 pointAt(const CameraFrame& frame, double u, double v, double depth) {
  glm::dvec3 origin, direction;
  frame.ray(u, v, origin, direction);
  return origin + direction * depth;
}

uint64_t splatKey(float depth, uint32_t index) {
  uint32_t bits;
  std::memcpy(&bits, &depth, sizeof bits);  // non-negative floats order as their bits
  return (uint64_t(bits) << 32) | index;
}

float keyDepth(uint64_t key) {
  const uint32_t bits = uint32_t(key >> 32);
  float d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

void atomicMin(std::atomic<uint64_t>& slot, uint64_t value) {
  uint64_t seen = slot.load(std::memory_order_relaxed);
  while (value < seen && !slot.compare_exchange_weak(seen, value, std::memory_order_relaxed)) {
  }
}

template <typename F>
void forRows(int rows, int threads, const F& body) {
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, rows, 8), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y < r.end(); ++y) body(y);
    });
  };
  if (threads == 1) {
    for (int y = 0; y < rows; ++y) body(y);
  } else if (threads > 1) {
    tbb::task_arena arena(threads);
    arena.execute(run);
  } else {
    run();
  }
}

bool refreshed(int x, int y, uint64_t picture, int period) {
  if (period <= 0) return false;
  const uint64_t b = uint64_t(x / kRefreshBlockPx) + 3 * uint64_t(y / kRefreshBlockPx);
  return (b + picture) % uint64_t(period) == 0;
}

// The unit normal of the volume's surface near world point p: the HU gradient by central differences at
// the nearest voxel (the renderer shades with the gradient's direction); false outside or where flat.
bool surfaceNormal(const Volume& vol, const glm::dvec3& p, glm::dvec3& normal) {
  const glm::dvec3 v = vol.voxelOf(p);
  const int x = int(std::floor(v.x)), y = int(std::floor(v.y)), z = int(std::floor(v.z));
  if (x < 1 || y < 1 || z < 1 || x >= vol.dims.x - 2 || y >= vol.dims.y - 2 || z >= vol.dims.z - 2)
    return false;
  const double fx = v.x - x, fy = v.y - y, fz = v.z - z;
  glm::dvec3 g(0.0);
  for (int c = 0; c < 8; ++c) {
    const int cx = x + (c & 1), cy = y + ((c >> 1) & 1), cz = z + (c >> 2);
    const double wgt = ((c & 1) ? fx : 1 - fx) * (((c >> 1) & 1) ? fy : 1 - fy) * ((c >> 2) ? fz : 1 - fz);
    g += wgt * glm::dvec3((double(vol.at(cx + 1, cy, cz)) - double(vol.at(cx - 1, cy, cz))) / vol.spacing.x,
                          (double(vol.at(cx, cy + 1, cz)) - double(vol.at(cx, cy - 1, cz))) / vol.spacing.y,
                          (double(vol.at(cx, cy, cz + 1)) - double(vol.at(cx, cy, cz - 1))) / vol.spacing.z);
  }
  const double len = glm::length(g);
  if (!(len > 1e-6)) return false;
  normal = g / len;
  return true;
}

// A colour lit by the headlight with n.l = from, lit again with n.l = to: the renderer's shading
// (colour * (ka + kd n.l) + ks (n.l)^24) of one opaque surface, solved for its colour and applied again.
uint8_t relit(double level, double from, double to) {
  using kernels::Shading;
  const double f24 = std::pow(from, 24.0), t24 = std::pow(to, 24.0);
  const double base = (level - 255.0 * Shading::ks * f24) / (Shading::ka + Shading::kd * from);
  const double out = base * (Shading::ka + Shading::kd * to) + 255.0 * Shading::ks * t24;
  return uint8_t(std::clamp(std::lround(out), 0L, 255L));
}

bool sameScene(const ReprojectionHistory& h, const Camera& camera, const RenderSettings& s,
               const Renderer& r) {
  RenderSettings a = h.settings, b = s;
  a.width = b.width = 0;
  a.height = b.height = 0;
  a.threads = b.threads = 0;
  a.tileSize = b.tileSize = 0;
  return h.valid && a == b && h.camera.lens() == camera.lens() && h.tf == r.transferFunction() &&
         !h.image.depth.empty();
}

}  // namespace

void reprojectHistory(const ReprojectionHistory& history, const CameraFrame& frame,
                      const ReprojectionSettings& reproject, Image& out, std::vector<uint8_t>& age,
                      std::vector<uint8_t>& castMask, ReprojectionStats& stats, int threads,
                      const Volume* volume) {
  const int w = frame.width, h = frame.height;
  const Image& last = history.image;
  const int lw = last.width, lh = last.height;
  if (out.width != w || out.height != h || out.rgba.size() != size_t(w) * size_t(h) * 4) out.resize(w, h);
  age.assign(size_t(w) * size_t(h), kCastAge);
  castMask.assign(size_t(w) * size_t(h), 1);
  stats.pixels = w * h;
  if (lw <= 0 || lh <= 0) {
    stats.invalid = w * h;
    return;
  }
  const CameraFrame lastFrame(history.camera, lw, lh);

  // 1. Forward splat: the nearest last point per new pixel.
  std::vector<std::atomic<uint64_t>> splat(size_t(w) * size_t(h));
  for (auto& s : splat) s.store(kNoSplat, std::memory_order_relaxed);
  forRows(lh, threads, [&](int y) {
    for (int x = 0; x < lw; ++x) {
      const size_t i = size_t(y) * size_t(lw) + size_t(x);
      const float d = last.depth[i];
      if (!std::isfinite(d)) continue;
      const glm::dvec3 q = pointAt(lastFrame, x + 0.5, y + 0.5, d);
      glm::dvec2 p;
      if (!frame.project(q, p) || !(p.x >= 0 && p.x < w && p.y >= 0 && p.y < h)) continue;
      const float z = float(std::max(0.0, depthIn(frame, q)));
      atomicMin(splat[size_t(int(p.y)) * size_t(w) + size_t(int(p.x))], splatKey(z, uint32_t(i)));
    }
  });

  // How far a step in the new picture moves in the last one, per unit depth ratio (ignoring rotation;
  // the search corrects the rest).
  const double focalRatio = frame.projection == Projection::Perspective
                                ? (double(lh) / lastFrame.tanHalfY) / (double(h) / frame.tanHalfY)
                                : (double(lw) / lastFrame.halfWidthMm) / (double(w) / frame.halfWidthMm);
  const double tolMm = reproject.depthToleranceMm, tolRel = reproject.depthToleranceRel;
  const double conv2 = reproject.convergencePx * reproject.convergencePx;
  const int maxAge = std::clamp(reproject.maxAge, 0, 254);
  const Volume* relight = reproject.relight && history.settings.shading ? volume : nullptr;
  const double relightDepthMm =
      volume ? 0.5 * std::cbrt(volume->spacing.x * volume->spacing.y * volume->spacing.z) : 0;
  std::atomic<int> reused{0}, invalid{0}, aged{0}, refresh{0};

  // 2. Backward search per new pixel.
  forRows(h, threads, [&](int y) {
    int rowReused = 0, rowInvalid = 0, rowAged = 0, rowRefresh = 0;
    for (int x = 0; x < w; ++x) {
      const size_t j = size_t(y) * size_t(w) + size_t(x);
      const bool refreshNow = refreshed(x, y, history.picture + 1, reproject.refreshPeriod);
      // The seed: this pixel's splat, else the nearest splat of its 3x3 neighbours; and the nearest
      // depth among them (what would occlude this pixel).
      uint64_t seed = splat[j].load(std::memory_order_relaxed);
      uint64_t nearest = seed;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          nearest =
              std::min(nearest, splat[size_t(ny) * size_t(w) + size_t(nx)].load(std::memory_order_relaxed));
        }
      if (seed == kNoSplat) seed = nearest;
      bool ok = seed != kNoSplat;
      double u = 0, v = 0, z = 0;
      int a = 0;
      uint8_t rgb[3] = {0, 0, 0};
      if (ok) {
        const uint32_t si = uint32_t(seed & 0xffffffffu);
        const int sx = int(si % uint32_t(lw)), sy = int(si / uint32_t(lw));
        u = sx + 0.5;
        v = sy + 0.5;
        const double seedDepth = last.depth[si];
        const double k = frame.projection == Projection::Perspective
                             ? focalRatio * double(keyDepth(seed)) / std::max(1e-6, seedDepth)
                             : focalRatio;
        ok = false;
        for (int step = 0; step < kSearchSteps; ++step) {
          if (!(u >= 0 && u <= lw && v >= 0 && v <= lh)) break;
          const double su = std::clamp(u - 0.5, 0.0, double(lw - 1)),
                       sv = std::clamp(v - 0.5, 0.0, double(lh - 1));
          const int x0 = std::min(int(su), lw - 1), y0 = std::min(int(sv), lh - 1);
          const int x1 = std::min(x0 + 1, lw - 1), y1 = std::min(y0 + 1, lh - 1);
          const double fx = su - x0, fy = sv - y0;
          const size_t i00 = size_t(y0) * size_t(lw) + size_t(x0), i10 = size_t(y0) * size_t(lw) + size_t(x1);
          const size_t i01 = size_t(y1) * size_t(lw) + size_t(x0), i11 = size_t(y1) * size_t(lw) + size_t(x1);
          const float d00 = last.depth[i00], d10 = last.depth[i10], d01 = last.depth[i01],
                      d11 = last.depth[i11];
          if (!std::isfinite(d00) || !std::isfinite(d10) || !std::isfinite(d01) || !std::isfinite(d11)) break;
          const double dLo = std::min({d00, d10, d01, d11}), dHi = std::max({d00, d10, d01, d11});
          if (dHi - dLo > tolMm + tolRel * dLo) break;  // a silhouette between them
          const double d = (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
          const glm::dvec3 q = pointAt(lastFrame, u, v, d);
          glm::dvec2 p;
          if (!frame.project(q, p)) break;
          const double ex = x + 0.5 - p.x, ey = y + 0.5 - p.y;
          if (ex * ex + ey * ey <= conv2) {
            z = depthIn(frame, q);
            ok = z <= double(keyDepth(nearest)) + tolMm + tolRel * z;  // nothing splatted in front of it
            a = 1 + std::max({history.age[i00], history.age[i10], history.age[i01], history.age[i11]});
            double level[3];
            for (int c = 0; c < 3; ++c) {
              const double top =
                  (1 - fx) * last.rgba[i00 * 4 + size_t(c)] + fx * last.rgba[i10 * 4 + size_t(c)];
              const double bottom =
                  (1 - fx) * last.rgba[i01 * 4 + size_t(c)] + fx * last.rgba[i11 * 4 + size_t(c)];
              level[c] = (1 - fy) * top + fy * bottom;
              rgb[c] = uint8_t(std::clamp(std::lround(level[c]), 0L, 255L));
            }
            glm::dvec3 n;
            const glm::dvec3 fromDir = glm::normalize(q - pointAt(lastFrame, u, v, 0.0));
            if (relight && surfaceNormal(*relight, q + fromDir * relightDepthMm, n)) {
              const glm::dvec3 toDir = glm::normalize(q - pointAt(frame, x + 0.5, y + 0.5, 0.0));
              const double from = std::fabs(glm::dot(n, fromDir)), to = std::fabs(glm::dot(n, toDir));
              if (from > 0.05)
                for (int c = 0; c < 3; ++c) rgb[c] = relit(level[c], from, to);
            }
            break;
          }
          u += k * ex;
          v += k * ey;
        }
      }
      const bool tooOld = ok && a > maxAge;
      if (ok && !tooOld) {
        uint8_t* o = &out.rgba[j * 4];
        o[0] = rgb[0];
        o[1] = rgb[1];
        o[2] = rgb[2];
        o[3] = 255;
        out.depth[j] = float(z);
        age[j] = uint8_t(a);
        if (refreshNow) {
          ++rowRefresh;  // cast again; its reprojected colour stays in out until then (the error check)
        } else {
          castMask[j] = 0;
          ++rowReused;
        }
      } else if (tooOld) {
        ++rowAged;
      } else {
        ++rowInvalid;
      }
    }
    reused += rowReused;
    invalid += rowInvalid;
    aged += rowAged;
    refresh += rowRefresh;
  });
  stats.reused = reused;
  stats.invalid = invalid;
  stats.aged = aged;
  stats.refreshed = refresh;
}

void keepAsHistory(const Camera& camera, const RenderSettings& settings, const TransferFunction& tf,
                   const Image& image, ReprojectionHistory& history) {
  history.valid = true;
  history.camera = camera;
  history.settings = settings;
  history.settings.width = image.width;
  history.settings.height = image.height;
  if (!(history.tf == tf)) history.tf = tf;
  history.image = image;
  history.age.assign(image.pixelCount(), 0);
  history.picture = 0;
}

bool renderReprojected(Renderer& renderer, const Camera& camera, const RenderSettings& settings,
                       const ReprojectionSettings& reproject, ReprojectionHistory& history, Image& out,
                       ReprojectionStats& stats, const RenderControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  stats = ReprojectionStats{};
  const int w = std::max(1, settings.width), h = std::max(1, settings.height);
  const CameraFrame frame(camera, w, h);
  std::vector<uint8_t> age, castMask;
  bool full = settings.mode != RenderMode::Preview || !sameScene(history, camera, settings, renderer);
  std::vector<std::pair<size_t, std::array<uint8_t, 3>>> checks;  // refreshed pixels' reprojected colour
  if (!full) {
    reprojectHistory(history, frame, reproject, out, age, castMask, stats, settings.threads,
                     renderer.volume());
    full = stats.reused < stats.pixels / 10;
    if (!full) {
      checks.reserve(size_t(stats.refreshed));
      for (size_t j = 0; j < age.size(); ++j)
        if (castMask[j] && age[j] != kCastAge)
          checks.push_back({j, {out.rgba[j * 4], out.rgba[j * 4 + 1], out.rgba[j * 4 + 2]}});
    }
  }
  stats.warpMs = msSince(t0);
  RenderControl castControl = control;
  castControl.tileMask = nullptr;
  castControl.pixelMask = full ? nullptr : &castMask;
  if (full) {
    stats = ReprojectionStats{};
    stats.full = true;
    stats.pixels = w * h;
    stats.invalid = w * h;
    stats.warpMs = msSince(t0);
  }
  if (!renderer.render(camera, settings, out, stats.cast, nullptr, castControl)) return false;
  for (const auto& [j, rgb] : checks) {
    for (int c = 0; c < 3; ++c) {
      const double e = double(out.rgba[j * 4 + size_t(c)]) - double(rgb[size_t(c)]);
      stats.checkedSquaredError += e * e;
    }
  }
  stats.checked = checks.size();

  // The new picture becomes the history.
  history.valid = true;
  history.camera = camera;
  history.settings = settings;
  history.settings.width = w;
  history.settings.height = h;
  if (!(history.tf == renderer.transferFunction())) history.tf = renderer.transferFunction();
  history.image = out;
  if (full) {
    history.age.assign(size_t(w) * size_t(h), 0);
    history.picture = 0;
  } else {
    for (size_t j = 0; j < age.size(); ++j)
      if (castMask[j]) age[j] = 0;
    history.age.swap(age);
    ++history.picture;
  }
  stats.ms = msSince(t0);
  return true;
}

}  // namespace corridor
