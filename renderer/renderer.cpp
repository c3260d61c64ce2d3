#include "renderer/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "renderer/clear_walk.h"
#include "renderer/corridor.h"
#include "renderer/footprint.h"
#include "renderer/gradient_bricks.h"
#include "renderer/ray_kernels.h"
#include "renderer/ray_packets.h"
#include "renderer/ray_setup.h"
#include "renderer/sample_bricks.h"

namespace corridor {

using kernels::Accum;
using kernels::Counters;
using kernels::Grid;
using kernels::Loc;
using kernels::Ray;

Renderer::Renderer()
    : gradients_(std::make_unique<GradientBricks>()), sampleBricks_(std::make_unique<SampleBricks>()) {}
Renderer::~Renderer() = default;

void Renderer::setVolume(std::shared_ptr<const Volume> volume) {
  volume_ = std::move(volume);
  classified_ = false;
  gradients_->reset(nullptr);
  sampleBricks_->reset();
  hintSource_.valid = false;
}

void Renderer::setTransferFunction(const TransferFunction& tf) {
  if (tf == tf_ && lutStep_ >= 0) return;  // callers (the viewer) pass the current function every frame
  tf_ = tf;
  hintSource_.valid = false;  // other non-space cells
  lutStep_ = -1;              // LUT rebuilt at next frame; classification only if the transparent set changed
}

double Renderer::effectiveStepMm(const RenderSettings& s) const {
  const double smallest =
      volume_ ? std::min({volume_->spacing.x, volume_->spacing.y, volume_->spacing.z}) : 1.0;
  if (!(s.stepMm > 0) || !std::isfinite(s.stepMm)) return 0.5 * smallest;
  // A step far below the voxel size adds nothing but time: a thousandth of a voxel bounds the samples
  // per ray (and the frame time) whatever is asked.
  return std::max(s.stepMm, 1e-3 * smallest);
}

namespace {

double elapsedMs(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Voxel-space box the rays are clipped to: [0, n-1] per axis, or a voxel-wide slab on 1-voxel axes.
struct VoxelBox {
  glm::dvec3 lo, hi;
  explicit VoxelBox(const glm::ivec3& d) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = d[a] > 1 ? 0.0 : -0.5;
      hi[a] = d[a] > 1 ? double(d[a] - 1) : 0.5;
    }
  }
};

struct FrameContext {
  // The camera frame, the volume's placement, its voxel box and the step: what setupRayRow reads.
  RaySetup raySetup;
  Grid grid;
  kernels::Shading shading;
  RenderMode mode;
  bool corridor;                       // preview with space cells present: the distance buffer is used
  const CorridorFrame* corridorFrame;  // set when corridor
  const Image* oracle;
  const float* hints;          // reuseHints: start hint per pixel (+inf none), or null
  const HintCheck* hintCheck;  // set with hints
  float* hintStarts;           // where hinted rays started (tests), or null
  float* entryOut;             // reuseHints: each ray's first non-space sample, mm (+inf none), or null
  int tileSize;
  int tilesX, tilesY;
  int packetLanes;                     // rays per SIMD packet; 0: every ray on the scalar kernels
  bool kernelChoice;                   // a skipping mode picks each group's kernel (KernelChoice)
  ClearWalk clearWalk;                 // preview: the clear-sample walk (maxSamples 0: none)
  const uint8_t* pixelMask = nullptr;  // RenderControl::pixelMask: cast only pixels marked non-zero
};

void writePixel(Image& out, size_t pix, const Accum& acc, float* entryOut) {
  if (entryOut) entryOut[pix] = float(acc.entry);
  uint8_t* o = &out.rgba[pix * 4];
  o[0] = uint8_t(std::clamp(acc.argb[1], 0.f, 1.f) * 255.f + 0.5f);
  o[1] = uint8_t(std::clamp(acc.argb[2], 0.f, 1.f) * 255.f + 0.5f);
  o[2] = uint8_t(std::clamp(acc.argb[3], 0.f, 1.f) * 255.f + 0.5f);
  o[3] = 255;
  out.depth[pix] = float(acc.depth);
}

// Rays whose start is decided, waiting to be integrated together in one SIMD packet. Starts are decided
// pixel by pixel in raster order (the corridor's footprints depend on it) and a ray's result depends
// only on its start, so integrating them later gives the very pixels the scalar kernels would.
// Rays are integrated in groups of kRayGroup, one kernel choice per group (KernelChoice): one
// packet on AVX-512, two on AVX2, four on SSE4, or ray by ray without packets, so the choices and the
// counters are the same on every target.
constexpr int kRayGroup = kernels::kMaxPacketLanes;
struct PacketQueue {
  Ray rays[kRayGroup];
  int64_t k0[kRayGroup];
  size_t pixel[kRayGroup];
  bool fromEntry[kRayGroup];  // started at sample 0 or searched from it
  bool walk[kRayGroup];       // walks its clear samples first (clear_walk.h)
  int size = 0;
};

// Whether the ray's first sample lies in a space cell: for rays started at the volume entry, what
// traversedSpace reads from the skipping kernel's first non-space sample. A ray without samples
// counts, as the skipping kernel leaves its entry infinite.
bool startsInSpace(const Grid& g, const Ray& ray) {
  return ray.count <= 0 || g.codes[kernels::cellOf(g, kernels::sampleAt(g, ray, 0))] == 0;
}

// The kernel of a group of rays (kRayGroup) in a skipping mode (RenderSettings::kernelChoice). Basic
// integration from a ray's start gives the skipping kernel's pixel and depth bit for bit (the segments
// the skipping kernel leaves out are exactly zero in basic), so the choice changes only the time. Where
// space runs are short (airways, folds, a wall close by, a preview ray started just before it) checking
// every cell costs more than sampling it. A group takes the kernel its column (the group above it in
// the tile) left: the column turns to basic after a skipping group whose cell checks (at kCheckCost
// samples each) and samples outnumbered the samples basic takes over the same spans
// (Counters::spanned), and back to skipping once a basic group spans more samples than that skipping
// group's work. The choice depends only on the tile's own rays, so the image and the counters depend
// neither on the thread count nor on the packet width.
struct KernelChoice {
  static constexpr uint64_t kCheckCost = 2;
  bool basic = false;     // the column's next group is integrated by basic
  uint64_t skipWork = 0;  // the work of the skipping group that turned the column to basic

  // After a group of this column: its kernel, and its counters' growth.
  void update(bool skipped, uint64_t checks, uint64_t samples, uint64_t spanned) {
    if (skipped) {
      skipWork = kCheckCost * checks + samples;
      basic = skipWork > spanned;
    } else {
      basic = spanned <= skipWork;
    }
  }
};

// FrameStats::raysTraversedSpace for one integrated ray: it started at the volume entry (sample 0, or
// searched from there) on a skipping kernel, and its first non-space sample (acc.entry) is not sample 0.
bool traversedSpace(bool skipping, bool fromEntry, const Ray& ray, const Accum& acc) {
  return skipping && fromEntry && !(acc.entry == ray.tEnter);
}

template <bool kShade>
void renderTile(const FrameContext& fc, int tile, Image& out, FrameStats& local) {
  const int tx = tile % fc.tilesX, ty = tile / fc.tilesX;
  const PixelRect rect{tx * fc.tileSize, ty * fc.tileSize, std::min(out.width, (tx + 1) * fc.tileSize),
                       std::min(out.height, (ty + 1) * fc.tileSize)};
  Counters c;
  const Grid& g = fc.grid;
  const auto noop = [](int64_t, const Loc&) {};
  const bool skipping = fc.mode != RenderMode::Basic;

  DistanceBuffer buffer;
  if (fc.corridor) buffer.reset(rect);

  PacketQueue queue;
  const int packetLanes = fc.packetLanes;
  // Each group's kernel, per group column of the tile (KernelChoice).
  std::vector<KernelChoice> columns;
  if (fc.kernelChoice) columns.resize(size_t((rect.x1 - rect.x0 + kRayGroup - 1) / kRayGroup));
  // Integrates the queued group: in packets of packetLanes rays, or ray by ray on the scalar kernels.
  auto flush = [&] {
    if (queue.size == 0) return;
    Accum acc[kRayGroup];
    if (std::any_of(queue.walk, queue.walk + queue.size, [](bool w) { return w; })) {
      if (packetLanes == 0) {
        for (int i = 0; i < queue.size; ++i)
          if (queue.walk[i]) queue.k0[i] = walkClearSamples(g, queue.rays[i], queue.k0[i], fc.clearWalk, c);
      } else {
        for (int first = 0; first < queue.size; first += packetLanes)
          walkClearPacket(g, queue.rays + first, queue.k0 + first, queue.walk + first,
                          std::min(packetLanes, queue.size - first), fc.clearWalk, c);
      }
    }
    KernelChoice* column = nullptr;
    if (!columns.empty())
      column = &columns[(queue.pixel[0] % size_t(out.width) - size_t(rect.x0)) / size_t(kRayGroup)];
    const bool skip = skipping && !(column && column->basic);
    const Counters before = c;
    if (packetLanes > 0) {
      for (int first = 0; first < queue.size; first += packetLanes)
        kernels::integratePacket(g, queue.rays + first, queue.k0 + first,
                                 std::min(packetLanes, queue.size - first), skip, kShade, fc.shading,
                                 acc + first, c);
    } else {
      for (int i = 0; i < queue.size; ++i) {
        if (skip)
          kernels::integrateExact<kShade>(g, queue.rays[i], queue.k0[i], fc.shading, acc[i], c, noop);
        else
          kernels::integrateBasic<kShade>(g, queue.rays[i], queue.k0[i], fc.shading, acc[i], c);
      }
    }
    if (skipping && !skip) local.raysIntegratedBasic += uint64_t(queue.size);
    if (column)
      column->update(skip, c.cellChecks - before.cellChecks, c.samples - before.samples,
                     c.spanned - before.spanned);
    for (int i = 0; i < queue.size; ++i) {
      const Ray& ray = queue.rays[i];
      // A skipping kernel knows the ray's first non-space sample; a group basic integrated in a skipping
      // mode looks at the cell of its first sample.
      local.raysTraversedSpace += skip ? traversedSpace(skipping, queue.fromEntry[i], ray, acc[i])
                                       : skipping && queue.fromEntry[i] && startsInSpace(g, ray);
      writePixel(out, queue.pixel[i], acc[i], fc.entryOut);
    }
    queue.size = 0;
  };

  // A row's rays are set up first, in SIMD (setupRayRow gives setupRay's rays bit for bit).
  std::vector<Ray> rowRays(size_t(rect.x1 - rect.x0));
  std::vector<uint8_t> rowHits(rowRays.size());
  for (int py = rect.y0; py < rect.y1; ++py) {
    setupRayRow(fc.raySetup, py, rect.x0, rect.x1 - rect.x0, rowRays.data(), rowHits.data());
    for (int px = rect.x0; px < rect.x1; ++px) {
      const size_t pix = size_t(py) * size_t(out.width) + size_t(px);
      if (fc.pixelMask && !fc.pixelMask[pix]) continue;  // kept as it is (its buffer entry unused)
      ++local.raysCast;
      Accum acc;
      const Ray& ray = rowRays[size_t(px - rect.x0)];
      if (rowHits[size_t(px - rect.x0)]) {
        ++local.raysHitVolume;
        bool integrate = true;  // from k0, with the mode's kernel
        int64_t k0 = 0;
        bool searched = false;  // k0 is where a search from sample 0 found the first non-space sample
        bool walk = false;      // walks its clear samples from k0 before the kernel takes it
        switch (fc.mode) {
          case RenderMode::Basic:
            break;
          case RenderMode::Exact:
            break;
          case RenderMode::Oracle: {
            float d = fc.oracle->depth[pix];
            if (std::isfinite(d)) {
              k0 = int64_t(std::floor((double(d) - ray.tEnter) * fc.raySetup.invStep + 0.5)) -
                   1;  // segment into d
              k0 = std::clamp<int64_t>(k0, 0, ray.count);
            } else {
              integrate = false;
            }
            break;
          }
          case RenderMode::Preview: {
            if (fc.hints && std::isfinite(fc.hints[pix])) {
              if (const std::optional<double> startMm =
                      verifiedHintStart(*fc.hintCheck, ray, px, py, fc.hints[pix], c)) {
                int64_t k = int64_t(std::floor((*startMm - ray.tEnter) * fc.raySetup.invStep));
                k = std::clamp<int64_t>(k, 0, ray.count);
                ++local.raysHinted;
                if (fc.corridor) buffer.markDone(px, py);
                if (fc.hintStarts) fc.hintStarts[pix] = float(ray.tEnter + double(k) * double(ray.step));
                k0 = k;
                break;
              }
            }
            StartDecision start;  // without a distance buffer every ray searches
            if (fc.corridor) start = corridorStart(*fc.corridorFrame, ray, buffer.take(px, py));
            if (start.search) {
              // The searching ray walks to its first non-space cell now, whose footprint fills the
              // entries of pixels still to come, and is integrated from there like any other ray.
              Loc first;
              k0 = searchFirstNonSpace(g, ray, first, c);
              searched = true;
              if (fc.corridor && k0 > 0 && k0 < ray.count)  // k0 = 0: nothing skipped, nothing to share
                projectCell(*fc.corridorFrame, ray, glm::ivec3(first.ix, first.iy, first.iz), buffer, local);
              k0 = integrationStart(ray, k0);
            } else {
              k0 = start.k0;
            }
            // A start that clamped to the volume entry is not walked: raysTraversedSpace asks whether
            // its first non-space sample is sample 0, which only the kernel's checks from there tell.
            walk = fc.clearWalk.maxSamples > 0 && k0 > 0;
            break;
          }
        }
        if (integrate) {
          if (kernels::packetFits(ray)) {
            queue.rays[queue.size] = ray;
            queue.k0[queue.size] = k0;
            queue.pixel[queue.size] = pix;
            queue.fromEntry[queue.size] = searched || k0 == 0;
            queue.walk[queue.size] = walk;
            if (++queue.size == kRayGroup) flush();
            continue;  // written by flush
          }
          const bool fromEntry = searched || k0 == 0;
          if (walk) k0 = walkClearSamples(g, ray, k0, fc.clearWalk, c);
          if (skipping)
            kernels::integrateExact<kShade>(g, ray, k0, fc.shading, acc, c, noop);
          else
            kernels::integrateBasic<kShade>(g, ray, k0, fc.shading, acc, c);
          local.raysTraversedSpace += traversedSpace(skipping, fromEntry, ray, acc);
        }
      } else if (fc.corridor) {
        buffer.markDone(px, py);
      }
      writePixel(out, pix, acc, fc.entryOut);
    }
  }
  flush();
  local.samples += c.samples;
  local.shadedSamples += c.shaded;
  local.colourLookups += c.composited;
  local.cellChecks += c.cellChecks;
  local.brickLeaps += c.leaps;
}

}  // namespace

bool Renderer::ensureLut(double stepMm) {
  if (lutStep_ == stepMm) return false;
  lut_.build(tf_, stepMm);
  lutStep_ = stepMm;
  return true;
}

bool Renderer::ensureClassified(int threads) {
  if (classified_ && lut_.transparentSetHash == classifiedHash_) return false;
  cells_.classify(*volume_, lut_, threads);
  classifiedHash_ = lut_.transparentSetHash;
  classified_ = true;
  return true;
}

bool Renderer::ensureGradients() {
  if (!gradients_->empty()) return false;
  auto t0 = std::chrono::steady_clock::now();
  gradients_->reset(volume_.get());
  gradientSetupMs_ = elapsedMs(t0);
  return true;
}

bool Renderer::ensureSampleBricks(int threads) {
  if (!sampleBricks_->empty()) return false;
  sampleBricks_->build(*volume_, threads);
  return true;
}

double Renderer::prepareSampleBricks(int threads) {
  if (!volume_) return 0;
  return ensureSampleBricks(threads) ? sampleBricks_->lastBuildMs() : 0.0;
}

bool Renderer::buildHints(const Camera& camera, const CameraFrame& frame, int w, int h, int threads) {
  const HintSource& src = hintSource_;
  if (!src.valid || src.width != w || src.height != h || src.camera.projection != Projection::Perspective ||
      src.camera.verticalFovDeg != camera.verticalFovDeg)
    return false;
  const CameraFrame prev(src.camera, w, h);
  // A jump (the eye moved more than 8 voxels, or turned more than 10 degrees): the corridor alone.
  const glm::dvec3& sp = volume_->spacing;
  const double voxelMm = std::cbrt(sp.x * sp.y * sp.z);
  const glm::dvec3 moved = frame.eye - prev.eye;
  if (std::sqrt(glm::dot(moved, moved)) > 8.0 * voxelMm ||
      glm::dot(frame.forward, prev.forward) < std::cos(0.1745))
    return false;
  hints_.assign(size_t(w) * size_t(h), std::numeric_limits<float>::infinity());
  // The first non-space samples of every 4th pixel in x and y are reprojected, and each lands in the 7x7
  // pixels around its new position (gaps of up to 6 pixels, as forward motion spreads hits apart, stay
  // covered), keeping the nearest: a hint is the closest one seen within about 3 pixels. Rows
  // of hits are reprojected in parallel, then destination row bands take the minimum in parallel,
  // each scanning only the hit rows that reach it: the same hints for any thread count.
  constexpr int kStride = 4, kRadius = kStride - 1;
  const int sw = (w + kStride - 1) / kStride, sh = (h + kStride - 1) / kStride;
  struct Landing {
    int qx, qy;  // pixel the hit reprojects into; qy = min int: none
    float dist;  // mm from the new eye
  };
  std::vector<Landing> landing(size_t(sw) * size_t(sh));
  std::vector<int> rowLo(static_cast<size_t>(sh)), rowHi(static_cast<size_t>(sh));
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, sh, [&](int sy) {
      int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
      const int py = std::min(sy * kStride + kStride / 2, h - 1);
      for (int sx = 0; sx < sw; ++sx) {
        const int px = std::min(sx * kStride + kStride / 2, w - 1);
        Landing& l = landing[size_t(sy) * size_t(sw) + size_t(sx)];
        l.qy = std::numeric_limits<int>::min();
        const float d = src.depth[size_t(py) * size_t(w) + size_t(px)];
        if (!std::isfinite(d)) continue;
        glm::dvec3 o, dir;
        prev.ray(px + 0.5, py + 0.5, o, dir);
        const glm::dvec3 hit = o + double(d) * dir;
        glm::dvec2 q;
        if (!frame.project(hit, q) ||
            !(q.x > -kStride && q.x < w + kStride && q.y > -kStride && q.y < h + kStride))
          continue;
        const glm::dvec3 toHit = hit - frame.eye;
        l.qx = int(std::floor(q.x));
        l.qy = int(std::floor(q.y));
        l.dist = float(std::sqrt(toHit.x * toHit.x + toHit.y * toHit.y + toHit.z * toHit.z));
        lo = std::min(lo, l.qy - kRadius);
        hi = std::max(hi, l.qy + kRadius);
      }
      rowLo[size_t(sy)] = lo;
      rowHi[size_t(sy)] = hi;
    });
    const int bands = std::max(1, std::min(h, 16));
    tbb::parallel_for(0, bands, [&](int band) {
      const int y0 = band * h / bands, y1 = (band + 1) * h / bands;
      for (int sy = 0; sy < sh; ++sy) {
        if (rowHi[size_t(sy)] < y0 || rowLo[size_t(sy)] >= y1) continue;
        for (int sx = 0; sx < sw; ++sx) {
          const Landing& l = landing[size_t(sy) * size_t(sw) + size_t(sx)];
          if (l.qy + kRadius < y0 || l.qy - kRadius >= y1) continue;  // also skips "none"
          for (int y = std::max(l.qy - kRadius, y0); y <= std::min(l.qy + kRadius, y1 - 1); ++y) {
            float* row = &hints_[size_t(y) * size_t(w)];
            for (int x = std::max(l.qx - kRadius, 0); x <= std::min(l.qx + kRadius, w - 1); ++x)
              row[x] = std::min(row[x], l.dist);
          }
        }
      }
    });
  });
  return true;
}

double Renderer::prepare(int threads, bool shading) {
  if (!volume_) return 0;
  // The transparent set, hence the classification, does not depend on the step.
  ensureLut(effectiveStepMm(RenderSettings{}));
  double ms = ensureClassified(threads) ? cells_.lastClassifyMs() : 0.0;
  if (shading && ensureGradients()) ms += gradientSetupMs_;
  return ms;
}

bool Renderer::renderOracle(const Camera& camera, const RenderSettings& settings, Image& out,
                            FrameStats& stats, const Image* basic, const RenderControl& control) {
  RenderSettings s = settings;
  const int w = std::max(1, s.width), h = std::max(1, s.height);
  if (!basic || basic->width != w || basic->height != h) {
    s.mode = RenderMode::Basic;
    FrameStats basicStats;
    if (!render(camera, s, oracleBasic_, basicStats, nullptr, control)) {
      stats = basicStats;
      return false;
    }
    basic = &oracleBasic_;
  }
  s.mode = RenderMode::Oracle;
  return render(camera, s, out, stats, basic, control);
}

std::vector<int> tileCastOrder(int tilesX, int tilesY, int tileSize, int width, int height) {
  std::vector<int> order(size_t(std::max(0, tilesX)) * size_t(std::max(0, tilesY)));
  std::vector<double> distance(order.size());
  for (int ty = 0; ty < tilesY; ++ty)
    for (int tx = 0; tx < tilesX; ++tx) {
      const size_t i = size_t(ty) * size_t(tilesX) + size_t(tx);
      const double cx = 0.5 * (tx * tileSize + std::min(width, (tx + 1) * tileSize)) - 0.5 * width;
      const double cy = 0.5 * (ty * tileSize + std::min(height, (ty + 1) * tileSize)) - 0.5 * height;
      distance[i] = cx * cx + cy * cy;
      order[i] = int(i);
    }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return distance[size_t(a)] < distance[size_t(b)]; });
  return order;
}

bool Renderer::render(const Camera& camera, const RenderSettings& settings, Image& out, FrameStats& stats,
                      const Image* oracleDepth, const RenderControl& control) {
  auto t0 = std::chrono::steady_clock::now();
  stats = FrameStats{};
  const int w = std::max(1, settings.width), h = std::max(1, settings.height);
  if (settings.mode == RenderMode::Oracle &&
      (!oracleDepth || oracleDepth->width != w || oracleDepth->height != h ||
       oracleDepth->depth.size() != size_t(w) * size_t(h)))
    throw std::invalid_argument(
        "oracle render: needs the depth buffer of a Basic render of the same view at " + std::to_string(w) +
        "x" + std::to_string(h) + " (Renderer::renderOracle renders it)");
  if (out.width != w || out.height != h || out.rgba.size() != size_t(w) * size_t(h) * 4) out.resize(w, h);
  if (!volume_) {
    std::fill(out.rgba.begin(), out.rgba.end(), 0);
    return true;
  }
  const Volume& vol = *volume_;
  const double step = effectiveStepMm(settings);

  // Frame start: LUT for this step and transfer function, cells only if the transparent set changed,
  // gradients only once per volume and only when shading.
  ensureLut(step);
  if (ensureClassified(settings.threads)) {
    stats.ranClassification = true;
    stats.classifyMs = cells_.lastClassifyMs();
  }
  if (settings.shading && ensureGradients()) {
    stats.ranGradientBuild = true;
    stats.gradientBuildMs = gradientSetupMs_;
  }
  if (settings.brickedSamples && ensureSampleBricks(settings.threads))
    stats.sampleBricksMs = sampleBricks_->lastBuildMs();

  const RenderMode mode = settings.mode;

  CameraFrame frame(camera, w, h);
  const int tileSize = std::clamp(settings.tileSize, 8, 4096);
  const VoxelBox box(vol.dims);
  FrameContext fc{.raySetup = RaySetup{.frame = frame,
                                       .volumeOrigin = vol.origin,
                                       .invSpacing = 1.0 / vol.spacing,
                                       .boxLo = box.lo,
                                       .boxHi = box.hi,
                                       .step = step,
                                       .invStep = 1.0 / step},
                  .grid = {},
                  .shading = kernels::Shading{float(settings.opacityCutoff)},
                  .mode = mode,
                  // The corridor only pays off when rays can cross space cells.
                  .corridor = mode == RenderMode::Preview && cells_.spaceCells() > 0,
                  .corridorFrame = nullptr,
                  .oracle = oracleDepth,
                  .hints = nullptr,
                  .hintCheck = nullptr,
                  .hintStarts = nullptr,
                  .entryOut = nullptr,
                  .tileSize = tileSize,
                  .tilesX = (w + tileSize - 1) / tileSize,
                  .tilesY = (h + tileSize - 1) / tileSize,
                  .packetLanes = 0,
                  .kernelChoice = false,
                  .clearWalk = {},
                  .pixelMask = nullptr};
  std::optional<CorridorFrame> corridorFrame;
  if (fc.corridor) {
    corridorFrame.emplace(frame, vol, box.lo, box.hi, settings.corridor);
    fc.corridorFrame = &*corridorFrame;
    if (frame.projection == Projection::Parallel) stats.footprintTemplates = 1;
  }
  fc.grid = kernels::makeGrid(vol, cells_, lut_, settings.shading ? gradients_.get() : nullptr,
                              settings.brickedSamples ? sampleBricks_.get() : nullptr);
  const Grid& g = fc.grid;
  if (settings.packets && kernels::packetsSupport(g)) fc.packetLanes = kernels::packetWidth();

  hintStarts_.clear();
  const bool reuse = mode == RenderMode::Preview && settings.corridor.reuseHints &&
                     frame.projection == Projection::Perspective && fc.corridor;
  if (mode == RenderMode::Preview && !reuse) {
    fc.clearWalk.maxSamples = std::max(0, settings.corridor.clearWalkSamples);
  }
  if (reuse) {
    entryDepth_.assign(size_t(w) * size_t(h), std::numeric_limits<float>::infinity());
    fc.entryOut = entryDepth_.data();
  }
  fc.kernelChoice = settings.kernelChoice && mode != RenderMode::Basic && !fc.entryOut;
  const auto hintStart = std::chrono::steady_clock::now();
  std::optional<CameraFrame> prevFrame;
  std::optional<HintCheck> hintCheck;
  if (reuse && buildHints(camera, frame, w, h, settings.threads)) {
    stats.hintBuildMs = elapsedMs(hintStart);
    prevFrame.emplace(hintSource_.camera, w, h);
    hintCheck.emplace(HintCheck{.frame = frame,
                                .previous = *prevFrame,
                                .previousEntry = hintSource_.depth.data(),
                                .grid = fc.grid,
                                .guardMm = double(corridorFrame->guardMm),
                                .invStep = fc.raySetup.invStep});
    fc.hintCheck = &*hintCheck;
    fc.hints = hints_.data();
    hintStarts_.assign(size_t(w) * size_t(h), std::numeric_limits<float>::quiet_NaN());
    fc.hintStarts = hintStarts_.data();
  }

  const int tiles = fc.tilesX * fc.tilesY;
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex statsMutex;

  const bool masked = control.tileMask && control.tileMask->size() == size_t(fc.tilesX) * size_t(fc.tilesY);
  const bool pixelMasked = control.pixelMask && control.pixelMask->size() == size_t(w) * size_t(h);
  if (pixelMasked) fc.pixelMask = control.pixelMask->data();
  auto tileHasMarkedPixel = [&](int tile) {
    const int tx = tile % fc.tilesX, ty = tile / fc.tilesX;
    const int x0 = tx * tileSize, x1 = std::min(w, (tx + 1) * tileSize);
    for (int y = ty * tileSize, y1 = std::min(h, (ty + 1) * tileSize); y < y1; ++y) {
      const uint8_t* row = fc.pixelMask + size_t(y) * size_t(w);
      if (std::any_of(row + x0, row + x1, [](uint8_t m) { return m != 0; })) return true;
    }
    return false;
  };
  auto runTile = [&](int tile) {
    if (masked && !(*control.tileMask)[size_t(tile)]) return;
    if (pixelMasked && !tileHasMarkedPixel(tile)) return;
    if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
      cancelled = true;
      return;
    }
    FrameStats local;
    if (settings.shading)
      renderTile<true>(fc, tile, out, local);
    else
      renderTile<false>(fc, tile, out, local);
    {
      std::lock_guard<std::mutex> lock(statsMutex);
      stats.addCounters(local);
    }
    if (control.onTileDone) {
      const int tx = tile % fc.tilesX, ty = tile / fc.tilesX;
      control.onTileDone(TileRect{tx * tileSize, ty * tileSize, std::min(w, (tx + 1) * tileSize),
                                  std::min(h, (ty + 1) * tileSize)});
    }
    int n = ++done;
    if (control.onTile) control.onTile(n, tiles);
  };
  // One queue of tiles, centre first: each thread takes the next tile when it is free, so no unstarted
  // tile waits in another thread's share of a split range.
  const std::vector<int> order = tileCastOrder(fc.tilesX, fc.tilesY, tileSize, w, h);
  std::atomic<int> nextTile{0};
  auto drainQueue = [&] {
    for (int i = nextTile++; i < tiles; i = nextTile++) runTile(order[size_t(i)]);
  };
  if (settings.threads == 1) {
    drainQueue();
  } else {
    tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      const int slots = std::max(1, std::min(tiles, arena.max_concurrency()));
      tbb::parallel_for(0, slots, [&](int) { drainQueue(); });
    });
  }

  stats.tilesCancelled = cancelled.load();
  if (reuse) {
    // A cancelled frame (or one whose tiles were skipped) has first hits partly unwritten: it is no
    // source for the next frame's hints.
    hintSource_.valid = !stats.tilesCancelled && !masked && !pixelMasked;
    hintSource_.camera = camera;
    hintSource_.width = w;
    hintSource_.height = h;
    hintSource_.depth.swap(entryDepth_);
  }
  stats.ranGradients = stats.shadedSamples > 0;
  if (settings.shading) stats.gradientBricksBuilt = gradients_->takeNewlyBuilt();
  stats.ranCorridor = fc.corridor;

  // Enlargement factor at the median first-hit depth, taken over at most 64 x 64 evenly spread pixels:
  // a statistic, so it should not cost the frame a full-image selection.
  std::vector<float> depths;
  const int sx = std::max(1, w / 64), sy = std::max(1, h / 64);
  depths.reserve(size_t(w / sx + 1) * size_t(h / sy + 1));
  for (int y = sy / 2; y < h; y += sy)
    for (int x = sx / 2; x < w; x += sx) {
      float d = out.depth[size_t(y) * size_t(w) + size_t(x)];
      if (std::isfinite(d)) depths.push_back(d);
    }
  if (depths.empty())  // a small object between the spread pixels
    for (float d : out.depth)
      if (std::isfinite(d)) depths.push_back(d);
  double voxelMm = std::cbrt(vol.spacing.x * vol.spacing.y * vol.spacing.z);
  if (!depths.empty()) {
    auto mid = depths.begin() + long(depths.size() / 2);
    std::nth_element(depths.begin(), mid, depths.end());
    double px = fc.raySetup.frame.pixelSizeMmAt(std::max(1e-6, double(*mid)));
    stats.enlargementFactor = voxelMm / px;
  } else if (fc.raySetup.frame.projection == Projection::Parallel) {
    stats.enlargementFactor = voxelMm / fc.raySetup.frame.pixelSizeMmAt(0);
  }
  stats.ms = elapsedMs(t0);
  return !stats.tilesCancelled;
}

}  // namespace corridor
