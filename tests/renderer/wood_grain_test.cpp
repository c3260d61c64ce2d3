// Wood grain: a flat wall behind air, seen face-on at the default step, must show no periodic
// banding. With one opacity sample per step, the opacity a ray collects from a wall whose air/tissue
// ramp is shorter than a few steps depends on where the samples fall on the ramp, that is on the
// distance to the wall modulo the step: rings around the view axis (perspective) or stripes across a
// tilted wall (parallel). The measure is the intensity along the image's centre row and column with
// its smooth part (a least-squares polynomial) removed: the RMS of what is left, and the largest
// amplitude of its spectrum; of the image itself (face-on) and of its difference from the same view at
// a 16 times finer step (both walls), which keeps only what the step adds.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <glm/geometric.hpp>
#include <iostream>
#include <numbers>

#include "test_scenes.h"

namespace corridor::test {
namespace {

constexpr double kVoxelMm = 0.7;  // default step: 0.35 mm

// Air (-1000 HU) in front of soft tissue (40 HU) with a CT-like blurred edge (a Gaussian of sigma
// 0.6 voxels) across the plane n . (x - p) = 0 (voxel units, n unit length, tissue on the + side).
std::shared_ptr<Volume> wallVolume(glm::dvec3 n, glm::dvec3 p) {
  auto vol = makeVolume({72, 72, 64}, glm::dvec3(kVoxelMm), -1000);
  for (int z = 0; z < vol->dims.z; ++z)
    for (int y = 0; y < vol->dims.y; ++y)
      for (int x = 0; x < vol->dims.x; ++x) {
        const double d = glm::dot(n, glm::dvec3(x, y, z) - p);
        const double tissue = 0.5 * (1.0 + std::erf(d / (0.6 * std::numbers::sqrt2)));
        vol->hu[vol->index(x, y, z)] = int16_t(std::lround(-1000.0 + 1040.0 * tissue));
      }
  return vol;
}

// Grey level of pixel i: the mean of red, green and blue, 0..255.
double grey(const Image& img, size_t i) {
  return (img.rgba[4 * i] + img.rgba[4 * i + 1] + img.rgba[4 * i + 2]) / 3.0;
}

// Residual of a profile after a least-squares polynomial of the given degree (x in [-1, 1]).
std::vector<double> detrended(const std::vector<double>& values, int degree) {
  const int m = degree + 1;
  const size_t n = values.size();
  std::vector<double> ata(size_t(m * m), 0.0), atb(size_t(m), 0.0);
  auto xAt = [n](size_t i) { return 2.0 * double(i) / double(n - 1) - 1.0; };
  for (size_t i = 0; i < n; ++i) {
    std::vector<double> pw(size_t(m), 1.0);
    for (int k = 1; k < m; ++k) pw[size_t(k)] = pw[size_t(k - 1)] * xAt(i);
    for (int r = 0; r < m; ++r) {
      atb[size_t(r)] += pw[size_t(r)] * values[i];
      for (int c = 0; c < m; ++c) ata[size_t(r * m + c)] += pw[size_t(r)] * pw[size_t(c)];
    }
  }
  // Gaussian elimination with partial pivoting.
  std::vector<double> coef(static_cast<size_t>(m), 0.0);
  for (int col = 0; col < m; ++col) {
    int pivot = col;
    for (int r = col + 1; r < m; ++r)
      if (std::fabs(ata[size_t(r * m + col)]) > std::fabs(ata[size_t(pivot * m + col)])) pivot = r;
    for (int c = 0; c < m; ++c) std::swap(ata[size_t(col * m + c)], ata[size_t(pivot * m + c)]);
    std::swap(atb[size_t(col)], atb[size_t(pivot)]);
    for (int r = col + 1; r < m; ++r) {
      const double f = ata[size_t(r * m + col)] / ata[size_t(col * m + col)];
      for (int c = col; c < m; ++c) ata[size_t(r * m + c)] -= f * ata[size_t(col * m + c)];
      atb[size_t(r)] -= f * atb[size_t(col)];
    }
  }
  for (int r = m - 1; r >= 0; --r) {
    double s = atb[size_t(r)];
    for (int c = r + 1; c < m; ++c) s -= ata[size_t(r * m + c)] * coef[size_t(c)];
    coef[size_t(r)] = s / ata[size_t(r * m + r)];
  }
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) {
    double fit = 0, pw = 1;
    for (int k = 0; k < m; ++k, pw *= xAt(i)) fit += coef[size_t(k)] * pw;
    out[i] = values[i] - fit;
  }
  return out;
}

struct Banding {
  double rms = 0;   // grey levels, of the detrended profile
  double peak = 0;  // grey levels: the largest sinusoid amplitude in its spectrum above `minCycles`
};

// Banding of one profile; frequencies up to minCycles per profile are the polynomial's to remove.
Banding banding(const std::vector<double>& profile, int minCycles = 4) {
  const std::vector<double> r = detrended(profile, 8);
  Banding b;
  for (double v : r) b.rms += v * v;
  b.rms = std::sqrt(b.rms / double(r.size()));
  const size_t n = r.size();
  for (size_t f = size_t(minCycles); f <= n / 2; ++f) {
    std::complex<double> sum = 0;
    for (size_t i = 0; i < n; ++i)
      sum += r[i] * std::polar(1.0, -2.0 * std::numbers::pi * double(f) * double(i) / double(n));
    b.peak = std::max(b.peak, 2.0 * std::abs(sum) / double(n));
  }
  return b;
}

// The worse of the centre row and the centre column.
Banding imageBanding(const Image& img) {
  std::vector<double> row, column;
  for (int x = 0; x < img.width; ++x)
    row.push_back(grey(img, size_t(img.height / 2) * size_t(img.width) + size_t(x)));
  for (int y = 0; y < img.height; ++y)
    column.push_back(grey(img, size_t(y) * size_t(img.width) + size_t(img.width / 2)));
  const Banding a = banding(row), b = banding(column);
  return {std::max(a.rms, b.rms), std::max(a.peak, b.peak)};
}

// The worse of the centre row and the centre column of the difference a - b.
Banding differenceBanding(const Image& a, const Image& b) {
  Image d = a;
  for (size_t i = 0; i < d.rgba.size(); ++i)
    d.rgba[i] = uint8_t(std::clamp(int(a.rgba[i]) - int(b.rgba[i]) + 128, 0, 255));
  return imageBanding(d);
}

// Limits in grey levels, from runs of this test (docs/sampling.md), shaded / unshaded:
//   one opacity sample per step (before): face-on RMS 1.04 / 1.00, peak 0.55 / 0.45; against step/16
//   face-on RMS 1.06 / 1.03, peak 0.47 / 0.50, tilted RMS 1.17 / 0.85, peak 1.28 / 0.89.
//   segment table (after): face-on RMS 0.39 / 0.26, peak 0.36 / 0.11; against step/16 face-on RMS
//   0.28 / 0.29, peak 0.11 / 0.17, tilted RMS 0.25 / 0.15, peak 0.21 / 0.06.
// Rounding to 8 bits alone leaves about 0.29 RMS. The tilted wall's shading also varies with the voxel
// grid at any step (0.54 RMS at step/16), which the measure against step/16 leaves out.
constexpr double kMaxRms = 0.6, kMaxPeak = 0.45;         // face-on, absolute
constexpr double kMaxStepRms = 0.5, kMaxStepPeak = 0.4;  // default step against step/16

void expectNoBanding(const std::shared_ptr<Volume>& vol, const Camera& cam, bool absolute, const char* what) {
  Renderer r;
  r.setVolume(vol);
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  for (bool shade : {true, false}) {
    SCOPED_TRACE(shade ? "shaded" : "unshaded");
    FrameStats stats;
    const Image basic = renderWith(r, cam, RenderMode::Basic, 256, 256, shade, 0, &stats);
    ASSERT_EQ(stats.raysHitVolume, stats.raysCast) << what << ": every ray must reach the wall";
    for (size_t i = 0; i < basic.pixelCount(); ++i)
      ASSERT_TRUE(std::isfinite(basic.depth[i])) << what << ": pixel " << i << " misses the wall";
    // The wall is there to see: the image centre is neither black nor white.
    EXPECT_GT(grey(basic, basic.pixelCount() / 2 + size_t(basic.width / 2)), 40.0) << what;
    RenderSettings fineSettings;
    fineSettings.mode = RenderMode::Basic;
    fineSettings.width = fineSettings.height = 256;
    fineSettings.shading = shade;
    fineSettings.stepMm = r.effectiveStepMm(RenderSettings{}) / 16.0;
    Image fine;
    r.render(cam, fineSettings, fine, stats);
    const Banding b = imageBanding(basic), step = differenceBanding(basic, fine);
    std::cout << what << (shade ? " shaded" : " unshaded") << ": banding RMS " << b.rms << ", peak " << b.peak
              << "; against step/16 RMS " << step.rms << ", peak " << step.peak << " grey levels\n";
    if (absolute) {
      EXPECT_LT(b.rms, kMaxRms) << what;
      EXPECT_LT(b.peak, kMaxPeak) << what;
    }
    EXPECT_LT(step.rms, kMaxStepRms) << what << " against step/16";
    EXPECT_LT(step.peak, kMaxStepPeak) << what << " against step/16";
    const Image exact = renderWith(r, cam, RenderMode::Exact, 256, 256, shade);
    EXPECT_EQ(exact.rgba, basic.rgba) << what << ": exact differs from basic";
    EXPECT_EQ(exact.depth, basic.depth) << what << ": exact depth differs from basic";
  }
}

TEST(WoodGrain, FaceOnWallInPerspectiveShowsNoRings) {
  // Wall across z = 44.3 voxels, eye 28 voxels (19.6 mm) in front of it on the view axis.
  auto vol = wallVolume({0, 0, 1}, {0, 0, 44.3});
  const glm::dvec3 eye = glm::dvec3(35.5, 35.5, 16.3) * kVoxelMm;
  expectNoBanding(vol, perspectiveLookAt(eye, eye + glm::dvec3(0, 0, 10), 60.0), true, "face-on perspective");
}

TEST(WoodGrain, TiltedWallInParallelShowsNoStripes) {
  // Wall tilted 12 degrees about y: the depth to it grows linearly across the image, by about 8 steps.
  const double tilt = 12.0 * std::numbers::pi / 180.0;
  auto vol = wallVolume({std::sin(tilt), 0, std::cos(tilt)}, {35.5, 35.5, 40.0});
  const glm::dvec3 eye = glm::dvec3(35.5, 35.5, 4.0) * kVoxelMm;
  expectNoBanding(vol, parallelLookAt(eye, eye + glm::dvec3(0, 0, 10), 40 * kVoxelMm), false,
                  "tilted parallel");
}

}  // namespace
}  // namespace corridor::test
