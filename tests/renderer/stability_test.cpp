// Stiff and extreme cases: every case must give finite output in bounded time, exact mode equal to
// basic casting, and preview within the error stated for the case.
#include <gtest/gtest.h>

#include <iostream>

#include "renderer/image_metrics.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

struct Outcome {
  ImageError previewError;
  FrameStats basic, exact, preview;
  Image basicImage;
};

// Renders basic, exact and preview; asserts no NaN depth, exact == basic, and preview PSNR at least
// minPreviewPsnr (dB, +inf when it must be exact too).
// Whether a case must show something is decided from its data: some ray hits the volume, the
// volume holds a voxel the transfer function makes visible, and the step is shorter than the
// volume (a longer one samples each ray once, at its entry). A case that shows nothing when it
// should is a case that tests nothing.
bool anyVisibleVoxel(const Volume& vol, const TransferFunction& tf) {
  TransferLut lut;
  lut.build(tf, 1.0);
  for (int16_t v : vol.hu)
    if (lut.entries[size_t(int(v) + 32768)].alpha > 0.f) return true;
  return false;
}

Outcome checkCase(const std::shared_ptr<Volume>& vol, const TransferFunction& tf, const Camera& cam, int w,
                  int h, double minPreviewPsnr, double stepMm = 0.0, const std::string& what = "") {
  Renderer r;
  r.setVolume(vol);
  r.setTransferFunction(tf);
  Outcome out;
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.stepMm = stepMm;
  Image exact, preview;
  s.mode = RenderMode::Basic;
  r.render(cam, s, out.basicImage, out.basic);
  s.mode = RenderMode::Exact;
  r.render(cam, s, exact, out.exact);
  s.mode = RenderMode::Preview;
  r.render(cam, s, preview, out.preview);
  for (const Image* img : {&out.basicImage, &exact, &preview})
    for (float d : img->depth) {
      EXPECT_FALSE(std::isnan(d)) << what << ": NaN depth";
      if (std::isnan(d)) break;
    }
  EXPECT_EQ(exact.rgba, out.basicImage.rgba) << what << ": exact differs from basic";
  out.previewError = compareImages(preview, out.basicImage);
  const double extentMm = std::min({(vol->dims.x - 1) * vol->spacing.x, (vol->dims.y - 1) * vol->spacing.y,
                                    (vol->dims.z - 1) * vol->spacing.z});
  const bool stepResolvesVolume = !(stepMm > 0) || stepMm < extentMm || extentMm == 0;
  if (out.basic.raysHitVolume > 0 && anyVisibleVoxel(*vol, tf) && stepResolvesVolume) {
    EXPECT_GT(out.basic.colourLookups, 0u) << what << ": nothing visible";
  }
  EXPECT_GE(out.previewError.psnrDb, minPreviewPsnr) << what << ": preview error too large";
  return out;
}

TransferFunction wallTf() {
  return TransferFunction::colonoscopyPreset();
}

std::shared_ptr<Volume> boxInAir(glm::ivec3 dims, glm::dvec3 spacing, glm::ivec3 lo, glm::ivec3 hi) {
  auto v = makeVolume(dims, spacing, -1000);
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) v->hu[v->index(x, y, z)] = 60;
  return v;
}

TEST(Stability, AxisAlignedAndTinyDirectionComponents) {
  auto vol = boxInAir({24, 24, 24}, {1, 1, 1}, {6, 6, 6}, {18, 18, 18});
  for (glm::dvec3 dir : {glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1),
                         glm::dvec3(1, 1e-30, -1e-30), glm::dvec3(1e-30, 1, 1e-30)}) {
    glm::dvec3 centre(11.5, 11.5, 11.5);
    Camera par = parallelLookAt(centre - 40.0 * dir, centre, 30.0);
    if (std::abs(dir.z) > 0.9) par.up = {0, 1, 0};
    Outcome o = checkCase(vol, wallTf(), par, 40, 40, 30.0, 0.0, "parallel axis-aligned");
    EXPECT_GT(o.basic.shadedSamples, 0u) << "the box must be visible";
    Camera persp = perspectiveLookAt(centre - 30.0 * dir, centre, 60);
    if (std::abs(dir.z) > 0.9) persp.up = {0, 1, 0};
    checkCase(vol, wallTf(), persp, 40, 40, 30.0, 0.0, "perspective axis-aligned");
  }
}

TEST(Stability, RaysThroughVoxelCornersAndEdgesAndGrazingAWall) {
  // Parallel view 1 px = 1 mm, pixel centres land exactly on voxel corners and edges.
  auto vol = boxInAir({32, 32, 32}, {1, 1, 1}, {8, 8, 8}, {24, 24, 24});
  Camera corners = parallelLookAt({16, 16, -20}, {16, 16, 10}, 32.0);
  corners.up = {0, 1, 0};
  checkCase(vol, wallTf(), corners, 32, 32, 35.0, 1.0, "corner-aligned");
  // Grazing: rays run in the plane of the box's top face.
  Camera graze = parallelLookAt({-10, 16, 24}, {40, 16, 24}, 32.0);
  checkCase(vol, wallTf(), graze, 32, 32, 30.0, 0.0, "grazing");
  Camera grazePersp = perspectiveLookAt({-10, 16, 24.0}, {40, 16, 24.0}, 40);
  checkCase(vol, wallTf(), grazePersp, 48, 48, 30.0, 0.0, "grazing perspective");
}

TEST(Stability, CameraOnTheBoundaryOutsideAndInsideNonSpace) {
  auto vol = boxInAir({30, 30, 30}, {1, 1, 1}, {10, 10, 10}, {20, 20, 20});
  checkCase(vol, wallTf(), perspectiveLookAt({0, 15, 15}, {29, 15, 15}), 40, 40, 30.0, 0.0,
            "on the boundary");
  checkCase(vol, wallTf(), perspectiveLookAt({-50, 15, 15}, {15, 15, 15}), 40, 40, 30.0, 0.0,
            "outside looking in");
  Outcome away = checkCase(vol, wallTf(), perspectiveLookAt({-50, 15, 15}, {-100, 15, 15}), 40, 40, 1e9, 0.0,
                           "outside looking away");
  EXPECT_EQ(away.basic.raysHitVolume, 0u);
  EXPECT_EQ(away.basic.samples, 0u);
  for (size_t i = 0; i < away.basicImage.pixelCount(); ++i) ASSERT_EQ(away.basicImage.rgba[i * 4], 0);
  Outcome inside = checkCase(vol, wallTf(), perspectiveLookAt({15, 15, 15}, {29, 15, 15}), 40, 40, 1e9, 0.0,
                             "inside a non-space cell");
  EXPECT_EQ(inside.preview.cellsProjected, 0u) << "rays start in non-space: nothing to project";
}

TEST(Stability, DegenerateAndExtremeVolumes) {
  TransferFunction tf = wallTf();
  // 1x1x1 and 2x2x2.
  checkCase(makeVolume({1, 1, 1}, {1, 1, 1}, 60), tf, perspectiveLookAt({0, -5, 0}, {0, 0, 0}, 60), 16, 16,
            1e9, 0, "1x1x1");
  auto two = makeVolume({2, 2, 2}, {1, 1, 1}, -1000);
  two->hu[0] = 80;
  checkCase(two, tf, perspectiveLookAt({0.5, -4, 0.5}, {0.5, 0.5, 0.5}, 60), 16, 16, 20.0, 0, "2x2x2");
  // One-voxel-thick slab seen face-on and edge-on.
  checkCase(makeVolume({20, 20, 1}, {1, 1, 1}, 60), tf, perspectiveLookAt({10, 10, -15}, {10, 10, 0}, 60), 24,
            24, 1e9, 0, "slab face-on");
  checkCase(makeVolume({20, 20, 1}, {1, 1, 1}, 60), tf, perspectiveLookAt({-15, 10, 0}, {10, 10, 0}, 60), 24,
            24, 1e9, 0, "slab edge-on");
  // Very elongated: 300 x 3 x 3 with a target near the far end.
  auto rod = boxInAir({300, 3, 3}, {1, 1, 1}, {280, 0, 0}, {300, 3, 3});
  // A 0.3 degree view keeps every ray inside the 2 mm cross-section over the 280 mm to the target.
  Outcome rodSeen =
      checkCase(rod, tf, perspectiveLookAt({1, 1, 1}, {299, 1, 1}, 0.3), 24, 24, 30.0, 0, "elongated");
  EXPECT_EQ(rodSeen.basic.raysHitVolume, 24u * 24u);
  // Strongly anisotropic 0.5 x 0.5 x 5 mm.
  auto aniso = boxInAir({40, 40, 8}, {0.5, 0.5, 5}, {10, 10, 2}, {30, 30, 6});
  checkCase(aniso, tf, perspectiveLookAt({10, -20, 20}, {10, 10, 20}, 60), 40, 40, 30.0, 0, "anisotropic");
  checkCase(aniso, tf, perspectiveLookAt({10, 10, -30}, {10, 10, 20}, 60), 40, 40, 30.0, 0,
            "anisotropic along z");
  // Origin far from zero.
  auto far = boxInAir({24, 24, 24}, {1, 1, 1}, {6, 6, 6}, {18, 18, 18});
  far->origin = {1e6, -1e6, 1e6};
  Outcome o =
      checkCase(far, tf, perspectiveLookAt(far->origin + glm::dvec3(12, -30, 12), far->origin + 12.0, 60), 32,
                32, 30.0, 0, "origin 1e6");
  auto near = boxInAir({24, 24, 24}, {1, 1, 1}, {6, 6, 6}, {18, 18, 18});
  Outcome ref = checkCase(near, tf, perspectiveLookAt(glm::dvec3(12, -30, 12), glm::dvec3(12.0), 60), 32, 32,
                          30.0, 0, "origin 0");
  // The same scene shifted by 1e6 mm must look the same, up to float rounding of positions.
  EXPECT_GT(compareImages(o.basicImage, ref.basicImage).psnrDb, 35.0);
}

TEST(Stability, AllSpaceAllOpaqueAndCheckerboard) {
  TransferFunction tf = wallTf();
  Camera cam = perspectiveLookAt({32, -40, 32}, {32, 32, 32}, 60);
  // All space: background everywhere, and exact mode leaps instead of stepping every sample.
  Outcome empty = checkCase(makeVolume({64, 64, 64}, {1, 1, 1}, -1000), tf, cam, 64, 64, 1e9, 0, "all space");
  EXPECT_EQ(empty.exact.samples, 0u);
  EXPECT_LT(empty.exact.cellChecks, empty.basic.samples / 4) << "empty blocks must be leapt";
  for (size_t i = 0; i < empty.basicImage.pixelCount(); ++i) ASSERT_EQ(empty.basicImage.rgba[i * 4 + 1], 0);
  // All opaque.
  Outcome solid = checkCase(makeVolume({16, 16, 16}, {1, 1, 1}, 200), tf, cam, 32, 32, 1e9, 0, "all opaque");
  EXPECT_FALSE(solid.preview.ranCorridor);
  // Checkerboard of 1-voxel space / non-space: the corridor's worst case. Its error and cost are
  // reported; the bound is set from the measured value (most footprints cross many cell boundaries).
  auto checker = makeVolume({32, 32, 32}, {1, 1, 1}, -1000);
  for (int z = 0; z < 32; ++z)
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x)
        if (((x / 2) + (y / 2) + (z / 2)) % 2 == 0) checker->hu[checker->index(x, y, z)] = 60;
  // Measured 39.0 dB; the bound keeps a 3 dB margin.
  Outcome cb = checkCase(checker, tf, perspectiveLookAt({16, -20, 16}, {16, 16, 16}, 60), 96, 96, 36.0, 0,
                         "checkerboard");
  std::cout << "[checkerboard] preview PSNR " << cb.previewError.psnrDb << " dB, differing "
            << cb.previewError.pixelsDifferingPct << "%, rays searching "
            << 100 * cb.preview.spaceTraversalShare() << "%, samples/ray preview "
            << cb.preview.samplesPerRay() << " vs basic " << cb.basic.samplesPerRay() << "\n";
  ::testing::Test::RecordProperty("checkerboard_preview_psnr_db", std::to_string(cb.previewError.psnrDb));
}

TEST(Stability, StiffTransferFunctionAndExtremeSteps) {
  // Opacity 0 -> 1 within one HU.
  TransferFunction stiff(
      {{-1024, 0, 1, 1, 1}, {-300, 0, 1, 1, 1}, {-299, 1, 1, 0.8, 0.7}, {3000, 1, 1, 0.8, 0.7}});
  auto blobs = makeRandomBlobs(21, {32, 32, 32}, {1, 1, 1});
  Camera cam = perspectiveLookAt({16, -25, 16}, {16, 16, 16}, 60);
  checkCase(blobs, stiff, cam, 48, 48, 20.0, 0, "stiff 1 HU ramp");
  Image fine;
  for (double step : {1e-3, 0.05, 4.0, 50.0}) {
    // Preview measured identical to basic at every one of these steps; 50 dB leaves room for rounding.
    Outcome o = checkCase(blobs, wallTf(), cam, 24, 24, 50.0, step, "step " + std::to_string(step));
    // Bounded work: no ray takes more samples than the volume's longest chord (31 sqrt 3 mm) holds at
    // the step the renderer uses (never below a thousandth of the smallest spacing).
    const double usedStep = std::max(step, 1e-3);
    const auto perRay = uint64_t(std::floor(31.0 * std::sqrt(3.0) / usedStep)) + 1;
    EXPECT_LE(o.basic.samples, o.basic.raysHitVolume * perRay) << "step " << step;
    EXPECT_GT(o.basic.raysHitVolume, 0u);
    if (step == 1e-3) fine = o.basicImage;
    // Coarser steps drift from the finest one, but boundedly: measured 63.2, 23.3 and 13.0 dB at
    // 0.05, 4 and 50 mm; the bounds keep a 3 dB margin.
    const double againstFine = compareImages(o.basicImage, fine).psnrDb;
    const double minAgainstFine = step == 1e-3 ? 1e9 : step == 0.05 ? 60.0 : step == 4.0 ? 20.0 : 10.0;
    EXPECT_GE(againstFine, minAgainstFine) << "step " << step << ": basic against the finest step";
  }
}

TEST(Stability, FieldOfViewImageSizeAndEnlargementExtremes) {
  auto vol = boxInAir({32, 32, 32}, {1, 1, 1}, {8, 8, 8}, {24, 24, 24});
  TransferFunction tf = wallTf();
  checkCase(vol, tf, perspectiveLookAt({16, -60, 16}, {16, 16, 16}, 1.0), 32, 32, 30.0, 0, "fov 1");
  checkCase(vol, tf, perspectiveLookAt({16, 2, 16}, {16, 16, 16}, 170.0), 64, 64, 30.0, 0, "fov 170");
  checkCase(vol, tf, perspectiveLookAt({16, -60, 16}, {16, 16, 16}, 20.0), 1, 1, 1e9, 0, "1x1 image");
  // 4096 x 4096 of a small volume: most rays miss; both casters must agree and stay finite.
  Outcome big =
      checkCase(makeVolume({8, 8, 8}, {1, 1, 1}, 60), tf,
                perspectiveLookAt({3.5, -30, 3.5}, {3.5, 3.5, 3.5}, 20), 4096, 4096, 30.0, 0, "4096x4096");
  EXPECT_EQ(big.basic.raysCast, 4096u * 4096u);
  // Enlargement 0.1 (a pixel spans ten voxels) to 50 (a voxel spans fifty pixels), parallel.
  for (double ef : {0.1, 1.0, 7.0, 50.0}) {
    int px = 64;
    double widthMm = px / ef;  // voxel 1 mm: pixel = width / px
    Camera c = parallelLookAt({16, -20, 16}, {16, 16, 16}, widthMm);
    Outcome o = checkCase(vol, tf, c, px, px, ef < 1 ? 15.0 : 30.0, 0, "enlargement " + std::to_string(ef));
    EXPECT_NEAR(o.basic.enlargementFactor, ef, 1e-6 * ef);
  }
}

}  // namespace
}  // namespace corridor::test
