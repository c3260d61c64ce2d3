// Slices: patient orientation (LPS and RAS), the image <-> world mapping, window/level, the HU under
// a pixel, and the camera marker.
#include "ui/reading/slice_view.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "ui/reading/slice_overlay.h"

namespace corridor::reading {
namespace {

// 40 x 30 x 20 voxels of 1 x 1 x 2 mm at origin (-10, 5, 100), all -1000 HU but one 400 HU voxel.
Volume markedVolume(glm::ivec3 marked) {
  Volume v;
  v.dims = {40, 30, 20};
  v.spacing = {1.0, 1.0, 2.0};
  v.origin = {-10, 5, 100};
  v.hu.assign(v.voxelCount(), -1000);
  v.hu[v.index(marked.x, marked.y, marked.z)] = 400;
  return v;
}

// Image point of the brightest pixel.
glm::dvec2 brightest(const Image& image) {
  int best = -1;
  glm::dvec2 at(-1);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int g = image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
      if (g > best) best = g, at = {x + 0.5, y + 0.5};
    }
  return at;
}

TEST(SliceView, AxialCoronalSagittalShowPatientLeftAnteriorSuperiorWhereRadiologistsExpect) {
  // LPS: a voxel at high x (patient left), low y (anterior), high z (superior).
  const glm::ivec3 marked{35, 3, 17};
  const Volume v = markedVolume(marked);
  const glm::dvec3 at = v.worldOf(glm::dvec3(marked));
  const WindowLevel window = windowPreset("abdomen");

  const SliceGeometry axial = SliceGeometry::through(v, SliceAxis::Axial, at);
  const glm::dvec2 a = brightest(renderSlice(v, axial, window));
  EXPECT_GT(a.x, axial.width / 2.0);   // patient left on the image right
  EXPECT_LT(a.y, axial.height / 2.0);  // anterior at the top

  const SliceGeometry coronal = SliceGeometry::through(v, SliceAxis::Coronal, at);
  const glm::dvec2 c = brightest(renderSlice(v, coronal, window));
  EXPECT_GT(c.x, coronal.width / 2.0);   // left on the right
  EXPECT_LT(c.y, coronal.height / 2.0);  // superior at the top

  const SliceGeometry sagittal = SliceGeometry::through(v, SliceAxis::Sagittal, at);
  const glm::dvec2 s = brightest(renderSlice(v, sagittal, window));
  EXPECT_LT(s.x, sagittal.width / 2.0);   // anterior on the left
  EXPECT_LT(s.y, sagittal.height / 2.0);  // superior at the top

  EXPECT_EQ(orientationLabels(SliceAxis::Axial).left, 'R');
  EXPECT_EQ(orientationLabels(SliceAxis::Axial).top, 'A');
  EXPECT_EQ(orientationLabels(SliceAxis::Sagittal).left, 'A');
  EXPECT_EQ(orientationLabels(SliceAxis::Coronal).bottom, 'I');
}

TEST(SliceView, RasVolumesMirrorLeftRightAndAnteriorPosterior) {
  // In RAS, high x is the patient's right and high y anterior: the same voxel now belongs on the
  // image left (axial, coronal) and, for low y = posterior, at the bottom of the axial slice.
  const glm::ivec3 marked{35, 3, 17};
  const Volume v = markedVolume(marked);
  const glm::dvec3 at = v.worldOf(glm::dvec3(marked));
  const WindowLevel window = windowPreset("abdomen");
  const SliceGeometry axial = SliceGeometry::through(v, SliceAxis::Axial, at, PatientFrame::RAS);
  const glm::dvec2 a = brightest(renderSlice(v, axial, window));
  EXPECT_LT(a.x, axial.width / 2.0);
  EXPECT_GT(a.y, axial.height / 2.0);
  const SliceGeometry sagittal = SliceGeometry::through(v, SliceAxis::Sagittal, at, PatientFrame::RAS);
  EXPECT_EQ(axial.labels(), (OrientationLabels{'R', 'L', 'A', 'P'}));  // the letters stay where they belong
  EXPECT_EQ(sagittal.labels(), (OrientationLabels{'A', 'P', 'S', 'I'}));
  EXPECT_GT(brightest(renderSlice(v, sagittal, window)).x, sagittal.width / 2.0);  // posterior on the right
}

// The same anatomy as markedVolume(marked) (LPS), stored as a NIfTI reader loads it: RAS world, x and y
// negated, voxels reordered so the index axes still run along +x and +y.
Volume rasTwin(const Volume& lps) {
  Volume ras = lps;
  ras.origin = {-lps.worldMax().x, -lps.worldMax().y, lps.origin.z};
  for (int z = 0; z < lps.dims.z; ++z)
    for (int y = 0; y < lps.dims.y; ++y)
      for (int x = 0; x < lps.dims.x; ++x)
        ras.hu[ras.index(lps.dims.x - 1 - x, lps.dims.y - 1 - y, z)] = lps.at(x, y, z);
  return ras;
}

// The letter of the image edge nearest to `pixel` along x and along y.
std::pair<char, char> lettersNear(const SliceGeometry& g, const glm::dvec2& pixel) {
  const OrientationLabels l = g.labels();
  return {pixel.x > g.width / 2.0 ? l.right : l.left, pixel.y > g.height / 2.0 ? l.bottom : l.top};
}

TEST(SliceView, LabelsFollowTheFrameAndEveryFlipAndRotation) {
  // A voxel at the patient's left, anterior and superior; the LPS scan and its RAS twin must show it
  // at the same pixel, with the same letters, under every display, and the nearest letters name its
  // sides (L, A or S), never R, P or I.
  const glm::ivec3 marked{35, 3, 17};
  const Volume lps = markedVolume(marked), ras = rasTwin(lps);
  const glm::dvec3 atLps = lps.worldOf(glm::dvec3(marked));
  const glm::dvec3 atRas{-atLps.x, -atLps.y, atLps.z};
  ASSERT_EQ(ras.at(40 - 1 - 35, 30 - 1 - 3, 17), 400);
  const WindowLevel window = windowPreset("abdomen");
  const std::string sides = "LAS";
  for (SliceAxis axis : {SliceAxis::Axial, SliceAxis::Coronal, SliceAxis::Sagittal})
    for (int turns = 0; turns < 4; ++turns)
      for (int flips = 0; flips < 4; ++flips) {
        SliceDisplay d;
        d.flipHorizontal = flips & 1, d.flipVertical = flips & 2, d.quarterTurns = turns;
        SCOPED_TRACE(std::string(toString(axis)) + " turns " + std::to_string(turns) + " flips " +
                     std::to_string(flips));
        const SliceGeometry gl = SliceGeometry::through(lps, axis, atLps, PatientFrame::LPS, d);
        const SliceGeometry gr = SliceGeometry::through(ras, axis, atRas, PatientFrame::RAS, d);
        EXPECT_EQ(gl.labels(), gr.labels());
        ASSERT_EQ(gl.width, gr.width);
        ASSERT_EQ(gl.height, gr.height);
        const glm::dvec2 pl = brightest(renderSlice(lps, gl, window)),
                         pr = brightest(renderSlice(ras, gr, window));
        EXPECT_EQ(pl, pr);
        const auto [horizontal, vertical] = lettersNear(gl, pl);
        EXPECT_NE(sides.find(horizontal), std::string::npos) << horizontal;
        EXPECT_NE(sides.find(vertical), std::string::npos) << vertical;
        // Opposite edges carry opposite letters.
        const OrientationLabels l = gl.labels();
        EXPECT_NE(l.left, l.right);
        EXPECT_NE(l.top, l.bottom);
      }
}

TEST(SliceView, ScreenFlipsComposeWithTheRotation) {
  const Volume v = markedVolume({35, 3, 17});
  const glm::dvec3 p = v.worldOf(glm::dvec3(35, 3, 17));
  SliceDisplay d = SliceDisplay{}.rotatedClockwise();
  const SliceGeometry turned = SliceGeometry::through(v, SliceAxis::Coronal, p, PatientFrame::LPS, d);
  // Turned clockwise, the top letter (S) is on the right.
  EXPECT_EQ(turned.labels().right, 'S');
  EXPECT_EQ(turned.labels().top, 'R');
  const SliceGeometry mirrored =
      SliceGeometry::through(v, SliceAxis::Coronal, p, PatientFrame::LPS, d.flippedOnScreenHorizontally());
  // A screen flip left-right keeps the vertical position and mirrors the horizontal one.
  EXPECT_NEAR(mirrored.toPixel(p).y, turned.toPixel(p).y, 1e-9);
  EXPECT_NEAR(mirrored.toPixel(p).x, turned.width - turned.toPixel(p).x, 1e-9);
  EXPECT_EQ(mirrored.labels().left, 'S');
  const SliceGeometry upsideDown =
      SliceGeometry::through(v, SliceAxis::Coronal, p, PatientFrame::LPS, d.flippedOnScreenVertically());
  EXPECT_NEAR(upsideDown.toPixel(p).x, turned.toPixel(p).x, 1e-9);
  EXPECT_NEAR(upsideDown.toPixel(p).y, turned.height - turned.toPixel(p).y, 1e-9);
  EXPECT_EQ(d.rotatedClockwise().rotatedClockwise().rotatedClockwise().rotatedClockwise(), d);
}

TEST(SliceOverlay, LettersAreAtLeastTwelveScreenPixelsAtEveryDisplayScale) {
  for (double shown : {0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0}) {
    const int scale = labelScaleFor(shown);
    EXPECT_GE(7.0 * scale * shown, 12.0) << shown;
    EXPECT_LT(7.0 * (scale - 1) * shown, 12.0) << shown;  // not larger than needed
  }
  EXPECT_EQ(labelScaleFor(0.0), 1);
}

TEST(SliceView, ImageAndWorldMapBothWaysAndPixelsAreSquareMillimetres) {
  const Volume v = markedVolume({1, 1, 1});
  for (SliceAxis axis : {SliceAxis::Axial, SliceAxis::Coronal, SliceAxis::Sagittal})
    for (PatientFrame frame : {PatientFrame::LPS, PatientFrame::RAS}) {
      const glm::dvec3 p{3.25, 17.5, 121.0};
      const SliceGeometry g = SliceGeometry::through(v, axis, p, frame);
      const glm::dvec3 back = g.toWorld(g.toPixel(p));
      EXPECT_NEAR(back[g.rightAxis], p[g.rightAxis], 1e-9) << toString(axis);
      EXPECT_NEAR(back[g.downAxis], p[g.downAxis], 1e-9) << toString(axis);
      EXPECT_NEAR(back[g.normalAxis], g.planeMm(), 1e-12);
      EXPECT_NEAR(std::abs(g.distanceFromPlane(p)), std::abs(p[g.normalAxis] - g.planeMm()), 1e-12);
      // One pixel to the right is pixelMm along the image-right axis.
      const glm::dvec3 step = g.toWorld(g.toPixel(p) + glm::dvec2(1, 0)) - back;
      EXPECT_NEAR(glm::length(step), g.pixelMm, 1e-9);
    }
  // Coronal of 1 x 2 mm voxels: 1 mm pixels, 20 slices of 2 mm become 39 mm = 39 rows + 1.
  const SliceGeometry coronal = SliceGeometry::through(v, SliceAxis::Coronal, v.origin);
  EXPECT_DOUBLE_EQ(coronal.pixelMm, 1.0);
  EXPECT_EQ(coronal.width, 40);
  EXPECT_EQ(coronal.height, 39);
  // The axial plane through z = 121 mm is voxel plane 10 or 11 (z spacing 2 mm from 100).
  const SliceGeometry axial = SliceGeometry::through(v, SliceAxis::Axial, {0, 10, 121.2});
  EXPECT_EQ(axial.sliceIndex, 11);
  EXPECT_DOUBLE_EQ(axial.planeMm(), 122.0);
  EXPECT_EQ(axial.stepped(-3).sliceIndex, 8);
  EXPECT_EQ(axial.stepped(100).sliceIndex, 19);
  EXPECT_EQ(axial.stepped(-100).sliceIndex, 0);
}

TEST(SliceView, WindowPresetsAndDragging) {
  const WindowLevel colon = windowPreset("colon");
  EXPECT_EQ(colon.width, 2000);
  EXPECT_EQ(colon.level, -600);
  EXPECT_EQ(colon.grey(-1600), 0);
  EXPECT_EQ(colon.grey(400), 255);
  EXPECT_EQ(colon.grey(-600), 128);
  EXPECT_EQ(windowPreset("lung"), (WindowLevel{1500, -600}));
  EXPECT_EQ(windowPreset("abdomen"), (WindowLevel{400, 40}));
  EXPECT_THROW(windowPreset("brain"), std::invalid_argument);
  const WindowLevel wider = colon.dragged(10, 0), higher = colon.dragged(0, 10);
  EXPECT_GT(wider.width, colon.width);
  EXPECT_EQ(wider.level, colon.level);
  EXPECT_GT(higher.level, colon.level);
  EXPECT_GE(colon.dragged(-1e6, 0).width, 1.0);
}

// Every view, flipped and turned, on an anisotropic volume of distinct samples: each pixel is the
// bilinear blend of the stored samples around its point in the slice's voxel plane, read here one by
// one through Volume::at (renderSlice reads a sagittal or turned plane through a gathered copy).
TEST(SliceView, EveryViewAndDisplayBlendsTheStoredSamplesOfItsPlane) {
  Volume v;
  v.dims = {13, 11, 9};
  v.spacing = {0.7, 0.9, 1.6};
  v.origin = {-4, 3, 20};
  v.hu.resize(v.voxelCount());
  for (size_t i = 0; i < v.hu.size(); ++i) v.hu[i] = int16_t((i * 7919) % 2000 - 1000);
  const WindowLevel window{2000, 0};
  const glm::dvec3 at = v.worldOf(glm::dvec3(6.3, 4.6, 3.2));
  for (SliceAxis axis : {SliceAxis::Axial, SliceAxis::Coronal, SliceAxis::Sagittal})
    for (int turns = 0; turns < 4; ++turns)
      for (bool flip : {false, true}) {
        SliceDisplay display;
        for (int t = 0; t < turns; ++t) display = display.rotatedClockwise();
        if (flip) display = display.flippedOnScreenHorizontally();
        const SliceGeometry g = SliceGeometry::through(v, axis, at, PatientFrame::LPS, display);
        const Image image = renderSlice(v, g, window);
        ASSERT_EQ(image.width, g.width);
        auto coordinate = [&](const glm::dvec2& pixel, int a) {
          const double f = std::clamp(v.voxelOf(g.toWorld(pixel))[a], 0.0, double(v.dims[a] - 1));
          const int i0 = std::min(int(f), std::max(v.dims[a] - 2, 0));
          return std::pair<int, double>(i0, f - i0);
        };
        int differing = 0;
        for (int y = 0; y < g.height; ++y)
          for (int x = 0; x < g.width; ++x) {
            const auto [r0, rt] = coordinate({x + 0.5, 0.5}, g.rightAxis);
            const auto [d0, dt] = coordinate({0.5, y + 0.5}, g.downAxis);
            auto sample = [&](int r, int d) {
              glm::ivec3 voxel(0);
              voxel[g.normalAxis] = g.sliceIndex;
              voxel[g.rightAxis] = std::min(r, v.dims[g.rightAxis] - 1);
              voxel[g.downAxis] = std::min(d, v.dims[g.downAxis] - 1);
              return double(v.at(voxel.x, voxel.y, voxel.z));
            };
            const double top = sample(r0, d0) * (1 - rt) + sample(r0 + 1, d0) * rt;
            const double bottom = sample(r0, d0 + 1) * (1 - rt) + sample(r0 + 1, d0 + 1) * rt;
            const double lo = window.level - 0.5 * window.width;
            const double grey =
                std::clamp(((top * (1 - dt) + bottom * dt) - lo) * (255.0 / window.width), 0.0, 255.0);
            differing += image.rgba[(size_t(y) * size_t(g.width) + size_t(x)) * 4] != uint8_t(grey + 0.5);
          }
        EXPECT_EQ(differing, 0) << "axis " << int(axis) << ", " << turns << " turns, flip " << flip;
      }
}

TEST(SliceView, VoxelUnderAPixelIsTheStoredSample) {
  const glm::ivec3 marked{12, 20, 5};
  const Volume v = markedVolume(marked);
  const glm::dvec3 at = v.worldOf(glm::dvec3(marked));
  for (SliceAxis axis : {SliceAxis::Axial, SliceAxis::Coronal, SliceAxis::Sagittal}) {
    const SliceGeometry g = SliceGeometry::through(v, axis, at);
    const auto hit = voxelUnder(v, g, g.toPixel(at));
    ASSERT_TRUE(hit) << toString(axis);
    EXPECT_EQ(hit->voxel, marked);
    EXPECT_EQ(hit->hu, 400);
    const auto beside = voxelUnder(v, g, g.toPixel(at) + glm::dvec2(1.0 / g.pixelMm * 2.0, 0));
    ASSERT_TRUE(beside);
    EXPECT_EQ(beside->hu, -1000);
    EXPECT_FALSE(voxelUnder(v, g, {-1, 3}));
    EXPECT_FALSE(voxelUnder(v, g, {3, g.height + 0.5}));
  }
}

TEST(SliceView, CameraMarkerPointsAlongTheViewWithASymmetricWedge) {
  const Volume v = markedVolume({1, 1, 1});
  const glm::dvec3 eye{10, 20, 130};
  // Looking toward the patient's left (+x in LPS) and slightly up: on the axial slice the tip is to
  // the right of the dot, on the sagittal slice the direction is almost perpendicular to the plane.
  const glm::dvec3 forward = glm::normalize(glm::dvec3(1, 0, 0.01));
  const SliceGeometry axial = SliceGeometry::through(v, SliceAxis::Axial, eye);
  const CameraMarker m = cameraMarker(axial, eye, forward, 90, 20);
  ASSERT_TRUE(m.inPlane);
  EXPECT_NEAR(m.directionTip.x - m.position.x, 20.0 / axial.pixelMm, 1e-9);
  EXPECT_NEAR(m.directionTip.y, m.position.y, 1e-9);
  EXPECT_NEAR(glm::length(m.wedgeLeft - m.position), 20.0, 1e-9);
  // 90 degrees: the edges are 45 degrees either side, mirror images about the view direction.
  EXPECT_NEAR(m.wedgeLeft.x, m.wedgeRight.x, 1e-9);
  EXPECT_NEAR(m.wedgeLeft.y - m.position.y, -(m.wedgeRight.y - m.position.y), 1e-9);
  EXPECT_NEAR(m.wedgeRight.y - m.position.y, 20.0 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(m.distanceFromPlaneMm, eye.z - axial.planeMm(), 1e-12);
  const SliceGeometry sagittal = SliceGeometry::through(v, SliceAxis::Sagittal, eye);
  EXPECT_TRUE(cameraMarker(sagittal, eye, forward, 90, 20).inPlane);  // the 0.01 upward tilt shows
  EXPECT_FALSE(cameraMarker(sagittal, eye, {1, 0, 0}, 90, 20).inPlane);
}

TEST(SliceOverlay, MarkerLabelsAndLinesChangeOnlyTheirPixels) {
  const Volume v = markedVolume({1, 1, 1});
  const SliceGeometry axial = SliceGeometry::through(v, SliceAxis::Axial, v.origin);
  Image image = renderSlice(v, axial, windowPreset("abdomen"));
  const Image blank = image;
  drawOrientationLabels(image, SliceAxis::Axial, 1);
  size_t changed = 0;
  for (size_t i = 0; i < image.rgba.size(); ++i) changed += image.rgba[i] != blank.rgba[i];
  EXPECT_GT(changed, 4u * 3u * 10u);  // four letters of at least 10 dots, three channels
  // The left-edge letter is an R: its top-left dot is set, the top-right of an L would not be.
  const int top = (image.height - 7) / 2;
  EXPECT_EQ(image.rgba[(size_t(top) * size_t(image.width) + 2) * 4], 255);
  Image line = blank;
  drawLine(line, {0.5, 5.5}, {20.5, 5.5}, kMeasureColour);
  EXPECT_EQ(line.rgba[(5 * size_t(line.width) + 10) * 4 + 1], kMeasureColour[1]);
  EXPECT_EQ(line.rgba[(6 * size_t(line.width) + 10) * 4 + 1],
            blank.rgba[(6 * size_t(line.width) + 10) * 4 + 1]);
  // A line far longer than the image is clipped to it and drawn solid across it (before clipping its
  // samples were kilometres apart, and converting them to int overflowed).
  drawLine(line, {-1e9, 2.5}, {1e9, 2.5}, kMeasureColour);
  for (int x = 0; x < line.width; ++x)
    ASSERT_EQ(line.rgba[(2 * size_t(line.width) + size_t(x)) * 4 + 1], kMeasureColour[1]) << "x " << x;
  const Image beforeOffImage = line;
  drawLine(line, {-1e9, -50}, {1e9, -40}, kMeasureColour);  // entirely above the image: nothing
  EXPECT_TRUE(line.rgba == beforeOffImage.rgba);
  drawLine(line, {std::nan(""), 0}, {3, 3}, kMeasureColour);  // not a line: nothing
  EXPECT_TRUE(line.rgba == beforeOffImage.rgba);
}

}  // namespace
}  // namespace corridor::reading

namespace corridor::reading {
namespace {

// The cleansed region's outline: the boundary pixels of the masked voxels, in the slice through them,
// and nothing inside or outside it.
TEST(SliceOverlay, MaskOutlineMarksOnlyTheBoundaryOfTheMaskedVoxels) {
  Volume v;
  v.dims = {20, 20, 5};
  v.hu.assign(v.voxelCount(), 0);
  std::vector<uint8_t> mask(v.voxelCount(), 0);
  for (int y = 5; y < 15; ++y)
    for (int x = 6; x < 12; ++x) mask[v.index(x, y, 2)] = 1;
  const SliceGeometry g = SliceGeometry::through(v, SliceAxis::Axial, glm::dvec3(10, 10, 2));
  Image image = renderSlice(v, g, WindowLevel{400, 40});
  const Image before = image;
  drawMaskOutline(
      image, g, v, mask, [](uint8_t m) { return m == 1; }, kCleansedColour);
  int changed = 0;
  for (int py = 0; py < image.height; ++py)
    for (int px = 0; px < image.width; ++px) {
      const size_t i = (size_t(py) * size_t(image.width) + size_t(px)) * 4;
      if (image.rgba[i] == before.rgba[i] && image.rgba[i + 1] == before.rgba[i + 1]) continue;
      ++changed;
      const glm::dvec3 w = g.toWorld(glm::dvec2(px + 0.5, py + 0.5));
      const glm::ivec3 p(glm::round(v.voxelOf(w)));
      EXPECT_EQ(mask[v.index(p.x, p.y, p.z)], 1) << "outline outside the mask at " << px << "," << py;
    }
  // The boundary of a 6 x 10 rectangle at one pixel per voxel: 2 * (6 + 10) - 4 pixels.
  EXPECT_EQ(changed, 28);
  // Another slice plane, where nothing is masked: no outline.
  const SliceGeometry other = g.stepped(1);
  Image empty = renderSlice(v, other, WindowLevel{400, 40});
  const Image emptyBefore = empty;
  drawMaskOutline(
      empty, other, v, mask, [](uint8_t m) { return m == 1; }, kCleansedColour);
  EXPECT_EQ(empty.rgba, emptyBefore.rgba);
}

}  // namespace
}  // namespace corridor::reading
