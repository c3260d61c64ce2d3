// Picking from the renderer's depth buffer against analytic surfaces, and measuring a known diameter.
#include "ui/reading/picking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>

#include "renderer/renderer.h"

namespace corridor::reading {
namespace {

// The colonoscopy preset's opacity starts above -800 HU: the surface a pick finds between -1000 HU
// air and 40 HU tissue lies where the interpolated value crosses -800 HU.
constexpr double kAirHu = -1000, kTissueHu = 40, kOpaqueFromHu = -800;
constexpr double kIsoFraction = (kOpaqueFromHu - kAirHu) / (kTissueHu - kAirHu);  // of the air->tissue ramp

std::shared_ptr<Volume> cube(int n, double fill) {
  auto v = std::make_shared<Volume>();
  v->dims = {n, n, n};
  v->spacing = glm::dvec3(1.0);
  v->hu.assign(v->voxelCount(), int16_t(fill));
  return v;
}

struct Rendered {
  Image image;
  CameraFrame frame;
  double stepMm;
};

Rendered renderBasic(std::shared_ptr<const Volume> volume, const Camera& camera, int size) {
  Renderer renderer;
  renderer.setVolume(std::move(volume));
  renderer.setTransferFunction(TransferFunction::colonoscopyPreset());
  RenderSettings settings;
  settings.mode = RenderMode::Basic;
  settings.width = settings.height = size;
  settings.shading = false;
  Rendered r{Image{}, CameraFrame(camera, size, size), renderer.effectiveStepMm(settings)};
  FrameStats stats;
  renderer.render(camera, settings, r.image, stats);
  return r;
}

// Distance along a ray from its origin to a sphere (first intersection); infinity when it misses.
double raySphere(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double radius) {
  const glm::dvec3 oc = o - c;
  const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - radius * radius);
  if (disc < 0) return INFINITY;
  return -b - std::sqrt(disc);
}

TEST(Picking, FirstHitOnASlabIsTheAnalyticPlaneWithinOneStep) {
  // Air for z < 40, tissue from voxel plane 40: the -800 HU crossing is at z = 39 + kIsoFraction.
  auto v = cube(64, kAirHu);
  for (int z = 40; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) v->hu[v->index(x, y, z)] = int16_t(kTissueHu);
  Camera camera = Camera::lookAt({31.5, 31.5, 8}, {36, 30, 48}, {0, -1, 0});
  camera.verticalFovDeg = 70;
  const Rendered r = renderBasic(v, camera, 32);
  const double planeZ = 39.0 + kIsoFraction;
  int checked = 0;
  for (int py = 0; py < 32; py += 3)
    for (int px = 0; px < 32; px += 3) {
      const auto hit = pickFirstHit(r.frame, r.image, {px + 0.25, py + 0.75});  // anywhere in the pixel
      ASSERT_TRUE(hit) << px << "," << py;
      glm::dvec3 o, d;
      r.frame.ray(px + 0.5, py + 0.5, o, d);
      const double analytic = (planeZ - o.z) / d.z;
      const double along = glm::dot(*hit - o, d);
      EXPECT_NEAR(glm::length(*hit - (o + d * along)), 0.0, 1e-4);  // on the pixel's ray
      EXPECT_GE(along, analytic - 1e-3) << px << "," << py;
      EXPECT_LE(along, analytic + r.stepMm + 1e-3) << px << "," << py;
      ++checked;
    }
  EXPECT_EQ(checked, 121);
  EXPECT_FALSE(pickFirstHit(r.frame, r.image, {-0.5, 3}));
  EXPECT_FALSE(pickFirstHit(r.frame, r.image, {3, 32.0}));
}

TEST(Picking, FirstHitOnASphereIsTheAnalyticIntersectionAndMissesAreEmpty) {
  // A tissue ball of radius 12 with a one-voxel linear edge, seen from outside the volume.
  const glm::dvec3 centre(32.0);
  const double radius = 12;
  auto v = cube(64, kAirHu);
  for (int z = 0; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const double t = std::clamp(radius + 0.5 - glm::length(glm::dvec3(x, y, z) - centre), 0.0, 1.0);
        v->hu[v->index(x, y, z)] = int16_t(std::lround(kAirHu + (kTissueHu - kAirHu) * t));
      }
  Camera camera = Camera::lookAt({32, 30, -20}, centre, {0, -1, 0});
  camera.verticalFovDeg = 60;
  const Rendered r = renderBasic(v, camera, 48);
  const double isoRadius = radius + 0.5 - kIsoFraction;
  int hits = 0, misses = 0;
  for (int py = 0; py < 48; py += 2)
    for (int px = 0; px < 48; px += 2) {
      glm::dvec3 o, d;
      r.frame.ray(px + 0.5, py + 0.5, o, d);
      const double analytic = raySphere(o, d, centre, isoRadius);
      const auto hit = pickFirstHit(r.frame, r.image, {px + 0.5, py + 0.5});
      // Rays grazing the rim within a voxel may go either way; everything else must agree.
      const double inner = raySphere(o, d, centre, isoRadius - 1.0),
                   outer = raySphere(o, d, centre, isoRadius + 1.0);
      if (std::isfinite(inner)) {
        ASSERT_TRUE(hit) << px << "," << py;
        // Trilinear interpolation of a curved edge moves the crossing by a fraction of a voxel.
        EXPECT_NEAR(glm::dot(*hit - o, d), analytic, r.stepMm + 0.3) << px << "," << py;
        ++hits;
      } else if (!std::isfinite(outer)) {
        EXPECT_FALSE(hit) << px << "," << py;
        ++misses;
      }
    }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 200);
}

TEST(Measuring, DiameterAcrossASphericalCavityIsWithinHalfAVoxelAtTheEdge) {
  // An air ball of diameter 30 mm in tissue (1 mm voxels); the camera at its centre picks the wall
  // straight ahead along each axis and diagonal, and opposite picks measure the diameter.
  const glm::dvec3 centre(32.0);
  const double diameter = 30;
  auto v = cube(64, kTissueHu);
  for (int z = 0; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const double t =
            std::clamp(0.5 * diameter + 0.5 - glm::length(glm::dvec3(x, y, z) - centre), 0.0, 1.0);
        v->hu[v->index(x, y, z)] = int16_t(std::lround(kTissueHu + (kAirHu - kTissueHu) * t));
      }
  const glm::dvec3 directions[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, -1, 1}};
  std::vector<glm::dvec3> outline;
  for (const glm::dvec3& axis : directions) {
    glm::dvec3 ends[2], firstEnds[2];
    for (int side = 0; side < 2; ++side) {
      const glm::dvec3 forward = glm::normalize(side == 0 ? axis : -axis);
      const glm::dvec3 up = std::abs(forward.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
      const Rendered r = renderBasic(v, Camera::lookAt(centre, centre + forward, up), 33);
      // The centre pixel's ray is `forward`. The first hit lies where the colon preset's opacity
      // starts, inside the -480 HU edge; pickEdge moves it out to that edge along the same ray.
      const auto first = pickFirstHit(r.frame, r.image, {16.5, 16.5});
      const auto hit = pickEdge(*v, r.frame, r.image, {16.5, 16.5});
      ASSERT_TRUE(first && hit);
      EXPECT_NEAR(glm::length(*first - centre), glm::length(*hit - centre), 1.0);
      ends[side] = *hit;
      firstEnds[side] = *first;
      outline.push_back(*hit);
    }
    Measurement m;
    m.add(ends[0]);
    EXPECT_FALSE(m.complete());
    m.add(ends[1]);
    ASSERT_TRUE(m.complete());
    // Even the raw first hits are within one voxel of the diameter.
    EXPECT_NEAR(distanceMm(firstEnds[0], firstEnds[1]), diameter, 1.0 + 1e-9);
    EXPECT_NEAR(m.lengthMm(), diameter, 0.5) << axis.x << "," << axis.y << "," << axis.z;
  }
  EXPECT_NEAR(largestDiameterMm(outline), diameter, 1.0);
  EXPECT_EQ(largestDiameterMm({outline[0]}), 0.0);
}

TEST(Measuring, ThirdClickStartsANewMeasurement) {
  Measurement m;
  m.add({0, 0, 0});
  m.add({3, 4, 0});
  EXPECT_DOUBLE_EQ(m.lengthMm(), 5.0);
  m.add({1, 1, 1});
  EXPECT_FALSE(m.complete());
  EXPECT_EQ(*m.from, glm::dvec3(1, 1, 1));
  EXPECT_DOUBLE_EQ(m.lengthMm(), 0.0);
}

}  // namespace
}  // namespace corridor::reading
