// Electronic cleansing on the tagged-fluid phantom (the classic layout, 250x150x200): the removed
// volume against the phantom's truth, the cleansed lumen against the true lumen, submerged polyps,
// the untagged phantom untouched, a face-on view of a cleansed pool, bad input, and a screenshot
// baseline of a submerged polyp cleansed and unsubtracted.
#include "io/lumen/electronic_cleansing.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "baseline_compare.h"
#include "io/lumen/air_regions.h"
#include "io/lumen/gas_segments.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/phantom_truth.h"
#include "renderer/image_metrics.h"
#include "renderer/renderer.h"

namespace corridor {
namespace {

ColonPhantomOptions taggedOptions() {
  ColonPhantomOptions o;
  o.tagging.enabled = true;
  o.tagging.lumenTruth = true;
  return o;
}

class ElectronicCleansing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tagged_ = new ColonPhantom(makeColonPhantom(taggedOptions()));
    plain_ = new ColonPhantom(makeColonPhantom({}));
    cleansed_ = new CleansingResult(cleanseTaggedFluid(tagged_->volume));
  }
  static void TearDownTestSuite() {
    delete tagged_;
    delete plain_;
    delete cleansed_;
  }
  static ColonPhantom* tagged_;
  static ColonPhantom* plain_;  // the same colon without tagging
  static CleansingResult* cleansed_;
};
ColonPhantom* ElectronicCleansing::tagged_ = nullptr;
ColonPhantom* ElectronicCleansing::plain_ = nullptr;
CleansingResult* ElectronicCleansing::cleansed_ = nullptr;

int16_t huAt(const Volume& v, const glm::dvec3& world) {
  const glm::dvec3 p = glm::round(v.voxelOf(world));
  return v.at(int(p.x), int(p.y), int(p.z));
}

TEST_F(ElectronicCleansing, PhantomHasPoolsASubmergedPolypAndACollapsedGap) {
  const ColonPhantom& ph = *tagged_;
  ASSERT_TRUE(ph.taggedFluid);
  EXPECT_EQ(ph.pools.size(), 2u);
  EXPECT_GT(ph.fluidMl, 10.0);
  int submerged = 0;
  for (const Polyp& p : ph.polyps) submerged += p.submerged ? 1 : 0;
  EXPECT_GE(submerged, 1);
  ASSERT_TRUE(ph.collapsed.has_value());
  EXPECT_NEAR(ph.collapsed->toMm - ph.collapsed->fromMm, 25.0, 3.0);
  ASSERT_EQ(ph.lumenSegments.size(), 2u);
  EXPECT_LT(ph.lumenSegments[0].toMm, ph.collapsed->fromMm);
  EXPECT_GT(ph.lumenSegments[1].fromMm, ph.collapsed->toMm);
  // The pools hold tagged HU, the collapsed section soft tissue.
  for (const FluidPool& pool : ph.pools) {
    const glm::dvec3 bottom =
        ph.centerline[pool.lowestIndex] + 0.5 * ph.lumenRadiusMm[pool.lowestIndex] * ph.gravity;
    EXPECT_GT(huAt(ph.volume, bottom), 350) << "pool at index " << pool.lowestIndex;
  }
  const size_t mid = (ph.collapsed->firstIndex + ph.collapsed->lastIndex) / 2;
  EXPECT_NEAR(huAt(ph.volume, ph.centerline[mid]), 30, 60);
  // The gap splits the colon's gas: the two ends of the colon are different gas regions.
  const Volume& v = ph.volume;
  const glm::dvec3 a = glm::round(v.voxelOf(ph.centerline[ph.lumenSegments[0].firstIndex + 10]));
  const glm::dvec3 b = glm::round(v.voxelOf(ph.centerline[ph.lumenSegments[1].lastIndex - 30]));
  const AirRegions regions = labelAirRegions(v, -800);
  const int64_t ra = regions.regionAt(glm::ivec3(a)), rb = regions.regionAt(glm::ivec3(b));
  ASSERT_GE(ra, 0);
  ASSERT_GE(rb, 0);
  EXPECT_NE(ra, rb);
  // The truth file says the same.
  const nlohmann::json truth = nlohmann::json::parse(phantomTruthJson(ph));
  EXPECT_DOUBLE_EQ(truth["fluid_ml"].get<double>(), ph.fluidMl);
  EXPECT_EQ(truth["polyps"].size(), ph.polyps.size());
  EXPECT_EQ(truth["lumen_segments"].size(), 2u);
  EXPECT_FALSE(truth["collapsed"].is_null());
}

TEST_F(ElectronicCleansing, DefaultPhantomHasNoTagging) {
  EXPECT_FALSE(plain_->taggedFluid);
  EXPECT_TRUE(plain_->pools.empty());
  EXPECT_EQ(plain_->polyps.size(), 5u);
  for (const Polyp& p : plain_->polyps) EXPECT_FALSE(p.submerged);
  EXPECT_TRUE(plain_->lumenTruth.empty());
}

TEST_F(ElectronicCleansing, CleansedVolumeMatchesTheTruthWithinTenPercent) {
  const CleansingReport& r = cleansed_->report;
  ASSERT_TRUE(r.detected) << r.reason;
  EXPECT_EQ(r.pools, 2);
  EXPECT_EQ(r.gravityStep, glm::ivec3(0, 1, 0));  // supine: towards +y, found from the air-fluid levels
  EXPECT_NEAR(r.cleansedMl, tagged_->fluidMl, 0.1 * tagged_->fluidMl);
  EXPECT_NEAR(r.tagHu, 480, 40);  // the larger pool's contrast
  ASSERT_TRUE(cleansed_->cleansed);
  EXPECT_EQ(cleansed_->mask.size(), tagged_->volume.voxelCount());
  EXPECT_NE(cleansingSummary(r).find("tagged fluid detected: cleansing"), std::string::npos);
}

// Dice of the cleansed lumen (below -800 HU after cleansing) against the true lumen, both within the
// true lumen grown by two voxels (the colon; not the air around the body or the gas pocket).
double diceAgainstTruth(const Volume& v, const std::vector<int16_t>& hu, const std::vector<uint8_t>& truth) {
  std::vector<uint8_t> region(v.voxelCount(), 0);
  for (int z = 0; z < v.dims.z; ++z)
    for (int y = 0; y < v.dims.y; ++y)
      for (int x = 0; x < v.dims.x; ++x) {
        if (!truth[v.index(x, y, z)]) continue;
        for (int dz = -2; dz <= 2; ++dz)
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
              const glm::ivec3 q(x + dx, y + dy, z + dz);
              if (glm::all(glm::greaterThanEqual(q, glm::ivec3(0))) && glm::all(glm::lessThan(q, v.dims)))
                region[v.index(q.x, q.y, q.z)] = 1;
            }
      }
  size_t a = 0, b = 0, both = 0;
  for (size_t i = 0; i < v.voxelCount(); ++i) {
    if (!region[i]) continue;
    const bool lumen = hu[i] < -800, real = truth[i] != 0;
    a += lumen;
    b += real;
    both += lumen && real;
  }
  return 2.0 * double(both) / double(a + b);
}

TEST_F(ElectronicCleansing, CleansedLumenMatchesTheTrueLumen) {
  ASSERT_TRUE(cleansed_->cleansed);
  const double cleansedDice = diceAgainstTruth(tagged_->volume, cleansed_->cleansed->hu, tagged_->lumenTruth);
  const double rawDice = diceAgainstTruth(tagged_->volume, tagged_->volume.hu, tagged_->lumenTruth);
  EXPECT_GE(cleansedDice, 0.95);
  EXPECT_LT(rawDice, 0.95);  // the fluid is a real part of the lumen: without cleansing, it is missed
}

TEST_F(ElectronicCleansing, SubmergedPolypsStayTissueSurroundedByLumen) {
  ASSERT_TRUE(cleansed_->cleansed);
  const Volume& before = tagged_->volume;
  const Volume& after = *cleansed_->cleansed;
  const glm::dvec3 up = -tagged_->gravity;
  int checked = 0, around = 0;
  for (const Polyp& p : tagged_->polyps) {
    if (!p.submerged) continue;
    ++checked;
    EXPECT_GT(huAt(after, p.centre), 0)
        << "polyp at " << p.centre.x << "," << p.centre.y << "," << p.centre.z;
    // Above it and beside it (half way up), fluid before, lumen after (where that is 1.5 mm or more
    // under the level: a point closer to it is in the air-fluid boundary's partial volume).
    size_t nearest = 0;
    for (size_t k = 1; k < tagged_->centerline.size(); ++k)
      if (glm::length(tagged_->centerline[k] - p.centre) <
          glm::length(tagged_->centerline[nearest] - p.centre))
        nearest = k;
    double level = 1e9;
    for (const FluidPool& pool : tagged_->pools)
      if (pool.span.firstIndex <= nearest && nearest <= pool.span.lastIndex) level = pool.levelMm;
    ASSERT_LT(level, 1e9) << "a submerged polyp outside every pool";
    // Beside it along the colon (across it the wall rises).
    const auto& c = tagged_->centerline;
    const glm::dvec3 tangent =
        glm::normalize(c[std::min(nearest + 1, c.size() - 1)] - c[nearest > 0 ? nearest - 1 : 0]);
    const glm::dvec3 side = glm::normalize(tangent - glm::dot(tangent, up) * up);
    for (const glm::dvec3& dir : {up, glm::normalize(up + side), glm::normalize(up - side)}) {
      const glm::dvec3 q = p.centre + (0.5 * p.diameterMm + 2.5) * dir;
      if (glm::dot(tagged_->gravity, q) < level + 1.5) continue;
      ++around;
      EXPECT_GT(huAt(before, q), 200);
      EXPECT_LT(huAt(after, q), -800)
          << "polyp " << p.diameterMm << " mm at " << p.centre.y << ", level " << level << ", point depth "
          << glm::dot(tagged_->gravity, q) << " before " << huAt(before, q);
    }
  }
  EXPECT_GE(checked, 1);
  EXPECT_GE(around, 3);
}

TEST_F(ElectronicCleansing, UntaggedPhantomIsLeftUnchanged) {
  const CleansingResult r = cleanseTaggedFluid(plain_->volume);
  EXPECT_FALSE(r.report.detected);
  EXPECT_FALSE(r.cleansed);
  EXPECT_TRUE(r.mask.empty());
  EXPECT_NE(r.report.reason.find("no air-fluid level"), std::string::npos) << r.report.reason;
  EXPECT_EQ(cleansingSummary(r.report).rfind("no tagged fluid: ", 0), 0u);
}

TEST_F(ElectronicCleansing, SameResultWithOneThread) {
  tbb::task_arena one(1);
  const CleansingResult serial = one.execute([&] { return cleanseTaggedFluid(tagged_->volume); });
  ASSERT_TRUE(serial.cleansed);
  EXPECT_EQ(serial.cleansed->hu, cleansed_->cleansed->hu);
  EXPECT_EQ(serial.mask, cleansed_->mask);
  EXPECT_DOUBLE_EQ(serial.report.cleansedMl, cleansed_->report.cleansedMl);
}

// A camera above a pool's surface looking straight down: the first hit is the colon wall under the
// fluid (as in the same colon without fluid), not the former fluid surface.
TEST_F(ElectronicCleansing, FaceOnViewOfACleansedPoolShowsNoFalseWall) {
  ASSERT_TRUE(cleansed_->cleansed);
  for (const FluidPool& pool : tagged_->pools) {
    // Beside the submerged polyp at the pool's lowest point, where the fluid is still deep.
    const size_t i = pool.lowestIndex + 5;
    const glm::dvec3 g = tagged_->gravity;
    const glm::dvec3 eye = tagged_->centerline[i] - 0.5 * tagged_->lumenRadiusMm[i] * g;
    const double eyeDepth = glm::dot(g, eye);
    ASSERT_LT(eyeDepth, pool.levelMm - 3.0);  // the eye is in the gas, above the level
    Camera cam = Camera::lookAt(eye, eye + g, glm::dvec3(0, 0, 1));
    cam.verticalFovDeg = 20;
    RenderSettings s;
    s.mode = RenderMode::Basic;
    s.width = s.height = 32;
    auto render = [&](std::shared_ptr<const Volume> v) {
      Renderer r;
      r.setVolume(std::move(v));
      r.setTransferFunction(TransferFunction::colonoscopyPreset());
      Image img;
      FrameStats stats;
      EXPECT_TRUE(r.render(cam, s, img, stats));
      return img;
    };
    const Image raw = render(std::make_shared<Volume>(tagged_->volume));
    const Image clean = render(cleansed_->cleansed);
    const Image dry = render(std::make_shared<Volume>(plain_->volume));
    const double surface = pool.levelMm - eyeDepth;
    for (int y = 12; y < 20; ++y)
      for (int x = 12; x < 20; ++x) {
        const size_t p = size_t(y) * 32 + size_t(x);
        // Unsubtracted, the fluid surface is hit near the level; cleansed, the wall where the
        // colon without fluid has it.
        EXPECT_NEAR(raw.depth[p], surface, 2.0);
        EXPECT_GT(dry.depth[p], surface + 5.0);
        EXPECT_NEAR(clean.depth[p], dry.depth[p], 1.0) << "pixel " << x << "," << y;
      }
  }
}

// Each submerged polyp seen from above and behind: the cleansed scan renders as the same colon with gas
// in place of the fluid (the phantom with its pools at -1000 HU) does, the unsubtracted scan does not.
TEST_F(ElectronicCleansing, SubmergedPolypsRenderAsInTheColonWithGasInPlaceOfTheFluid) {
  ASSERT_TRUE(cleansed_->cleansed);
  ColonPhantomOptions dryOptions = taggedOptions();
  dryOptions.tagging.fluidHu[0] = dryOptions.tagging.fluidHu[1] = -1000;
  dryOptions.tagging.lumenTruth = false;
  const std::shared_ptr<const Volume> dry = std::make_shared<Volume>(makeColonPhantom(dryOptions).volume);
  const std::shared_ptr<const Volume> raw = std::make_shared<Volume>(tagged_->volume);
  const auto& c = tagged_->centerline;
  const glm::dvec3 g = tagged_->gravity;
  int seen = 0;
  for (const Polyp& p : tagged_->polyps) {
    if (!p.submerged) continue;
    size_t n = 2;
    for (size_t k = 2; k + 2 < c.size(); ++k)
      if (glm::length(c[k] - p.centre) < glm::length(c[n] - p.centre)) n = k;
    const glm::dvec3 along = glm::normalize(c[n + 2] - c[n - 2]);
    Camera cam = Camera::lookAt(p.centre - 8.0 * g - 14.0 * along, p.centre, -g);
    cam.verticalFovDeg = 60;
    RenderSettings s;
    s.mode = RenderMode::Exact;
    s.width = 96;
    s.height = 84;
    auto render = [&](std::shared_ptr<const Volume> v) {
      Renderer r;
      r.setVolume(std::move(v));
      r.setTransferFunction(TransferFunction::colonoscopyPreset());
      Image img;
      FrameStats stats;
      EXPECT_TRUE(r.render(cam, s, img, stats));
      return img;
    };
    const Image reference = render(dry);
    EXPECT_GE(compareImages(render(cleansed_->cleansed), reference).psnrDb, 30.0) << "polyp " << seen;
    EXPECT_LT(compareImages(render(raw), reference).psnrDb, 20.0) << "polyp " << seen;
    ++seen;
  }
  EXPECT_GE(seen, 2);
}

TEST(ElectronicCleansingInput, AllFluidNoGasAndAbsurdValuesAreNotTagging) {
  Volume v;
  v.dims = {24, 24, 24};
  v.spacing = glm::dvec3(1.0);
  v.hu.assign(v.voxelCount(), 500);  // all fluid
  CleansingResult r = cleanseTaggedFluid(v);
  EXPECT_FALSE(r.report.detected);
  EXPECT_NE(r.report.reason.find("no gas"), std::string::npos) << r.report.reason;
  v.hu.assign(v.voxelCount(), 40);  // soft tissue only
  r = cleanseTaggedFluid(v);
  EXPECT_FALSE(r.report.detected);
  EXPECT_NE(r.report.reason.find("no voxel at or above"), std::string::npos) << r.report.reason;
  // Raw detector values, not HU: a body of 3000 around a little gas.
  v.hu.assign(v.voxelCount(), 3000);
  for (int z = 8; z < 16; ++z)
    for (int y = 8; y < 16; ++y)
      for (int x = 8; x < 16; ++x) v.hu[v.index(x, y, z)] = -1000;
  r = cleanseTaggedFluid(v);
  EXPECT_FALSE(r.report.detected);
  EXPECT_NE(r.report.reason.find("% of the scan"), std::string::npos) << r.report.reason;
}

// Soft tissue around a gas tube along z (centre x 32, y 28, radius 10 mm; +y is down) with tagged HU
// where `tagged(x, y)` says, `tagHu(x, y, z)` the value.
template <typename Where, typename Value>
Volume gasTubeWith(Where tagged, Value tagHu) {
  Volume v;
  v.dims = {64, 64, 48};
  v.spacing = glm::dvec3(1.0);
  v.hu.assign(v.voxelCount(), 40);
  for (int z = 4; z < 44; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const bool gas = (x - 32) * (x - 32) + (y - 28) * (y - 28) < 100;
        if (tagged(x, y))
          v.hu[v.index(x, y, z)] = int16_t(tagHu(x, y, z));
        else if (gas)
          v.hu[v.index(x, y, z)] = -1000;
      }
  return v;
}

TEST(ElectronicCleansingInput, OnlyAPoolUnderAFlatLevelIsTaggedFluid) {
  CleansingOptions supine;
  supine.gravityStep = glm::ivec3(0, 1, 0);
  CleansingOptions anyShape = supine;
  anyShape.minGasCover = 0;
  anyShape.minFlatFraction = 0;
  anyShape.maxPoolSdHu = 4096;
  auto inTube = [](int x, int y) { return (x - 32) * (x - 32) + (y - 28) * (y - 28) < 100; };
  auto flat = [](int, int, int) { return 600; };
  // A pool: the tube's lower part filled to one height, homogeneous. Fluid.
  const Volume pool = gasTubeWith([&](int x, int y) { return inTube(x, y) && y >= 32; }, flat);
  const CleansingResult kept = cleanseTaggedFluid(pool, supine);
  EXPECT_TRUE(kept.report.detected) << kept.report.reason;
  EXPECT_EQ(kept.report.pools, 1);
  // An enhanced organ pressing on the tube from below and beside: gas over a corner of its top only.
  const Volume corner =
      gasTubeWith([](int x, int y) { return x >= 36 && x < 56 && y >= 30 && y < 50; }, flat);
  // A tagged bump with a steep top (gas over all of it, but no one height).
  const Volume slope = gasTubeWith([&](int x, int y) { return inTube(x, y) && y >= 2 * x - 36; }, flat);
  // Bone under the gas with a flat top: cortex and marrow, not one fluid.
  const Volume bone = gasTubeWith([&](int x, int y) { return inTube(x, y) && y >= 32; },
                                  [](int x, int y, int z) { return (x + y + z) % 2 ? 1300 : 300; });
  for (const Volume* v : {&corner, &slope, &bone}) {
    const CleansingResult r = cleanseTaggedFluid(*v, supine);
    EXPECT_FALSE(r.report.detected) << cleansingSummary(r.report);
    EXPECT_NE(r.report.reason.find("flat air-fluid level"), std::string::npos) << r.report.reason;
    // Each touches gas over enough level area: the shape rule is what turns it down.
    EXPECT_TRUE(cleanseTaggedFluid(*v, anyShape).report.detected);
  }
  EXPECT_NE(cleanseTaggedFluid(corner, supine).report.reason.find("gas over 3"), std::string::npos);
}

TEST(ElectronicCleansingInput, BadOptionsThrowAndCancelStops) {
  Volume v;
  v.dims = {16, 16, 16};
  v.hu.assign(v.voxelCount(), -1000);
  CleansingOptions o;
  o.tagMinHu = 0;  // below tissue
  EXPECT_THROW(cleanseTaggedFluid(v, o), std::invalid_argument);
  o = {};
  o.levelSearchMm = std::nan("");
  EXPECT_THROW(cleanseTaggedFluid(v, o), std::invalid_argument);
  o = {};
  o.gravityStep = glm::ivec3(1, 1, 0);
  EXPECT_THROW(cleanseTaggedFluid(v, o), std::invalid_argument);
  o = {};
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  EXPECT_THROW(cleanseTaggedFluid(v, o), SearchCancelled);
}

// A submerged polyp seen from above, unsubtracted (under the bright fluid) and cleansed.
TEST_F(ElectronicCleansing, SubmergedPolypScreenshotBaselines) {
  ASSERT_TRUE(cleansed_->cleansed);
  const FluidPool& pool = tagged_->pools.front();
  const glm::dvec3 g = tagged_->gravity;
  const size_t i = pool.lowestIndex;
  const glm::dvec3 eye = tagged_->centerline[i] - 0.6 * tagged_->lumenRadiusMm[i] * g;
  const glm::dvec3 along = glm::normalize(tagged_->centerline[i + 4] - tagged_->centerline[i - 4]);
  Camera cam = Camera::lookAt(eye - 6.0 * along, eye + g * 12.0, -along);
  cam.verticalFovDeg = 80;
  RenderSettings s;
  s.mode = RenderMode::Exact;
  s.width = 128;
  s.height = 112;
  for (const auto& [name, volume] :
       {std::pair<std::string, std::shared_ptr<const Volume>>{"submerged_polyp_unsubtracted",
                                                              std::make_shared<Volume>(tagged_->volume)},
        {"submerged_polyp_cleansed", cleansed_->cleansed}}) {
    Renderer r;
    r.setVolume(volume);
    r.setTransferFunction(TransferFunction::colonoscopyPreset());
    Image img;
    FrameStats stats;
    ASSERT_TRUE(r.render(cam, s, img, stats));
    EXPECT_MATCHES_BASELINE(img, std::string(CORRIDOR_IO_BASELINES) + "/" + name + ".png");
  }
}

}  // namespace
}  // namespace corridor
