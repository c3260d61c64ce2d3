// SIMD ray packets against the scalar reference kernels, bit for bit, on every instruction set the
// packets were compiled for that this machine runs (each forced in turn).
#include <gtest/gtest.h>

#include <cctype>
#include <cstring>
#include <iostream>
#include <set>
#include <string>

#include "frame_compare.h"
#include "io/scene/phantom_colon.h"
#include "renderer/gradient_bricks.h"
#include "renderer/ray_packets.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

using kernels::Accum;
using kernels::Counters;
using kernels::Grid;
using kernels::Ray;

// Runs body once per dispatch target, then restores the best one.
template <class Body>
void forEachTarget(Body&& body) {
  const std::vector<int64_t> targets = kernels::packetTargets();
  ASSERT_FALSE(targets.empty());
  std::set<std::string> names;
  for (int64_t t : targets) {
    kernels::forcePacketTarget(t);
    names.insert(kernels::packetTargetName());
    SCOPED_TRACE(kernels::packetTargetName());
    body();
  }
  kernels::forcePacketTarget(0);
  std::string list;
  for (const std::string& name : names) list += " " + name;
  std::cout << "packet targets run:" << list << "\n";
  EXPECT_EQ(names.size(), targets.size()) << "forcing a target must change the dispatched kernel";
}

bool sameAccum(const Accum& a, const Accum& b) {
  return std::memcmp(&a.argb, &b.argb, sizeof a.argb) == 0 &&
         (a.depth == b.depth || (std::isinf(a.depth) && std::isinf(b.depth))) &&
         (a.entry == b.entry || (std::isinf(a.entry) && std::isinf(b.entry)));
}

TransferFunction randomTransferFunction(std::mt19937& rng) {
  std::uniform_real_distribution<double> hu(-1000, 100), u(0, 1);
  std::vector<double> at;
  for (int i = 0, n = 2 + int(rng() % 4); i < n; ++i) at.push_back(hu(rng));
  std::sort(at.begin(), at.end());
  std::vector<ControlPoint> points{{-1024, 0, 0, 0, 0}};
  for (double h : at) points.push_back({h, u(rng) < 0.3 ? 0.0 : u(rng), u(rng), u(rng), u(rng)});
  points.push_back({3071, u(rng), u(rng), u(rng), u(rng)});
  return TransferFunction(points);
}

// A random blob volume classified under a random transfer function, with lazy gradient bricks: what
// the kernels' Grid points into.
struct ClassifiedScene {
  std::shared_ptr<Volume> volume;
  TransferLut lut;
  CellGrid cells;
  GradientBricks gradients;
};

std::unique_ptr<ClassifiedScene> classifiedRandomScene(uint32_t seed, glm::ivec3 dims, glm::dvec3 spacing,
                                                       std::mt19937& rng) {
  auto scene = std::make_unique<ClassifiedScene>();
  scene->volume = makeRandomBlobs(seed, dims, spacing);
  scene->lut.build(randomTransferFunction(rng), 0.35);
  scene->cells.classify(*scene->volume, scene->lut, 1);
  scene->gradients.reset(scene->volume.get());
  return scene;
}

// A ray in voxel coordinates as Renderer sets them up, but from anywhere in (and a little around) the
// volume, some along axes, with random steps, lengths and start samples.
Ray randomRay(std::mt19937& rng, const Volume& vol, int64_t& k0) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  glm::dvec3 dir(n(rng), n(rng), n(rng));
  for (int a = 0; a < 3; ++a)
    if (rng() % 6 == 0) dir[a] = 0;  // axis-parallel rays: infinite 1/d
  if (dir == glm::dvec3(0)) dir.x = 1;
  dir /= std::sqrt(dir.x * dir.x + dir.y * dir.y + dir.z * dir.z);
  const glm::dvec3 d = dir / vol.spacing;
  Ray r;
  r.ox = float((u(rng) * 1.2 - 0.1) * (vol.dims.x - 1));
  r.oy = float((u(rng) * 1.2 - 0.1) * (vol.dims.y - 1));
  r.oz = float((u(rng) * 1.2 - 0.1) * (vol.dims.z - 1));
  r.dx = float(d.x), r.dy = float(d.y), r.dz = float(d.z);
  r.idx = d.x != 0 ? float(1 / d.x) : std::numeric_limits<float>::infinity();
  r.idy = d.y != 0 ? float(1 / d.y) : std::numeric_limits<float>::infinity();
  r.idz = d.z != 0 ? float(1 / d.z) : std::numeric_limits<float>::infinity();
  const double steps[] = {0.1, 0.35, 0.5, 1.3};
  r.step = float(steps[rng() % 4]);
  r.invStep = float(1.0 / r.step);
  r.lx = float(-dir.x), r.ly = float(-dir.y), r.lz = float(-dir.z);
  r.tEnter = u(rng) * 50;
  r.count = int64_t(rng() % 500);
  k0 = r.count ? int64_t(rng() % uint64_t(r.count + 1)) : 0;
  return r;
}

TEST(PacketKernels, EqualScalarKernelsOnRandomVolumesFunctionsAndRays) {
  std::mt19937 rng(9);
  // What the random rays must have exercised, summed over all cases.
  uint64_t leaps = 0, skippedChecks = 0, terminated = 0, endedOpen = 0, startedInside = 0, partialPackets = 0;
  forEachTarget([&] {
    const int width = kernels::packetWidth();
    ASSERT_GE(width, 1);
    ASSERT_LE(width, kernels::kMaxPacketLanes);
    for (int scene = 0; scene < 4; ++scene) {
      const glm::ivec3 dims = scene == 3 ? glm::ivec3(2, 9, 33) : glm::ivec3(28 + scene * 7, 21, 25 - scene);
      const auto scn =
          classifiedRandomScene(uint32_t(100 + scene), dims, glm::dvec3(0.7, 0.9, 1.1 - 0.2 * scene), rng);
      const Volume* vol = scn->volume.get();
      const Grid g = kernels::makeGrid(*vol, scn->cells, scn->lut, &scn->gradients);
      ASSERT_TRUE(kernels::packetsSupport(g));
      const kernels::Shading sh{0.98f};
      for (bool skipping : {false, true})
        for (bool shade : {false, true})
          for (int packet = 0; packet < 60; ++packet) {
            const int n = packet % 5 == 0 ? 1 + int(rng() % uint32_t(width)) : width;
            partialPackets += n < width;
            Ray rays[kernels::kMaxPacketLanes];
            int64_t k0[kernels::kMaxPacketLanes];
            Accum expected[kernels::kMaxPacketLanes], actual[kernels::kMaxPacketLanes];
            Counters scalarCounts, packetCounts;
            for (int i = 0; i < n; ++i) {
              rays[i] = randomRay(rng, *vol, k0[i]);
              Counters one;
              if (skipping) {
                bool inside = false;
                auto first = [&](int64_t k, const kernels::Loc&) { inside = k == k0[i]; };
                if (shade)
                  kernels::integrateExact<true>(g, rays[i], k0[i], sh, expected[i], one, first);
                else
                  kernels::integrateExact<false>(g, rays[i], k0[i], sh, expected[i], one, first);
                startedInside += inside;
              } else if (shade) {
                kernels::integrateBasic<true>(g, rays[i], k0[i], sh, expected[i], one);
              } else {
                kernels::integrateBasic<false>(g, rays[i], k0[i], sh, expected[i], one);
              }
              leaps += one.leaps;
              skippedChecks += one.cellChecks > one.samples;
              (expected[i].argb[0] >= sh.cutoff ? terminated : endedOpen) += 1;
              scalarCounts.samples += one.samples, scalarCounts.shaded += one.shaded;
              scalarCounts.composited += one.composited, scalarCounts.cellChecks += one.cellChecks;
              scalarCounts.leaps += one.leaps, scalarCounts.spanned += one.spanned;
            }
            kernels::integratePacket(g, rays, k0, n, skipping, shade, sh, actual, packetCounts);
            for (int i = 0; i < n; ++i)
              ASSERT_TRUE(sameAccum(expected[i], actual[i]))
                  << "scene " << scene << " packet " << packet << " lane " << i
                  << (skipping ? " skipping" : " basic") << (shade ? " shaded" : "") << ": scalar alpha "
                  << expected[i].argb[0] << " depth " << expected[i].depth << ", packet alpha "
                  << actual[i].argb[0] << " depth " << actual[i].depth;
            EXPECT_EQ(packetCounts.samples, scalarCounts.samples);
            EXPECT_EQ(packetCounts.shaded, scalarCounts.shaded);
            EXPECT_EQ(packetCounts.composited, scalarCounts.composited);
            EXPECT_EQ(packetCounts.cellChecks, scalarCounts.cellChecks);
            EXPECT_EQ(packetCounts.leaps, scalarCounts.leaps);
            EXPECT_EQ(packetCounts.spanned, scalarCounts.spanned);
          }
    }
  });
  EXPECT_GT(leaps, 100u) << "rays should leap across empty bricks";
  EXPECT_GT(skippedChecks, 100u) << "rays should skip space cells";
  EXPECT_GT(terminated, 100u) << "rays should terminate early";
  EXPECT_GT(endedOpen, 100u) << "rays should end before turning opaque";
  EXPECT_GT(startedInside, 20u) << "rays should start inside non-space cells";
  EXPECT_GT(partialPackets, 10u);
}

// Sanitizer builds check every lane of every packet gather (CORRIDOR_CHECK_GATHERS): ASan itself does
// not see the addresses of x86 gather instructions. A grid whose samples end one row early makes the
// packets of every target read past the end, and each must be reported.
TEST(PacketKernels, SanitizerBuildsReportAGatherPastTheSamples) {
#if !CORRIDOR_CHECK_GATHERS
  GTEST_SKIP() << "packet gathers are checked in AddressSanitizer builds only";
#else
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  std::mt19937 rng(5);
  const auto scn = classifiedRandomScene(7, glm::ivec3(28, 21, 25), glm::dvec3(0.7, 0.9, 1.1), rng);
  const Volume& vol = *scn->volume;
  Grid g = kernels::makeGrid(vol, scn->cells, scn->lut, &scn->gradients);
  ASSERT_TRUE(kernels::packetsSupport(g));
  // Every sample but the last row (y and z at their maximum), in a heap block of its own.
  const size_t kept = g.sampleCount - size_t(vol.dims.x);
  std::vector<int16_t> truncated(g.hu, g.hu + kept);
  g.hu = truncated.data();
  // Rays along x through the last cells in y and z: their trilinear corners include the missing row.
  Ray rays[kernels::kMaxPacketLanes];
  int64_t k0[kernels::kMaxPacketLanes] = {};
  for (Ray& r : rays) {
    r.ox = 0.f, r.oy = float(vol.dims.y) - 1.5f, r.oz = float(vol.dims.z) - 1.5f;
    r.dx = float(1 / vol.spacing.x), r.dy = 0.f, r.dz = 0.f;
    r.idx = float(vol.spacing.x), r.idy = r.idz = std::numeric_limits<float>::infinity();
    r.step = 0.35f, r.invStep = float(1 / 0.35);
    r.lx = -1.f, r.ly = r.lz = 0.f;
    r.tEnter = 0;
    r.count = int64_t((vol.dims.x - 1) * vol.spacing.x / 0.35);
  }
  forEachTarget([&] {
    const int n = kernels::packetWidth();
    EXPECT_DEATH(
        {
          Accum acc[kernels::kMaxPacketLanes];
          Counters c;
          kernels::integratePacket(g, rays, k0, n, false, false, kernels::Shading{0.98f}, acc, c);
        },
        "packet gather lane .* not addressable");
  });
#endif
}

// The skipping kernel's check policy (Grid::trustChecks, uncheckedSamples) changes which samples are
// checked, never the pixel: scalar and packet kernels under any policy equal basic casting bit for bit
// (colour and depth), the packets equal the scalar kernel's counters under the same policy, and a
// policy that trusts non-space runs saves checks on volumes full of tissue.
TEST(PacketKernels, CheckPolicyKeepsExactEqualToBasic) {
  std::mt19937 rng(41);
  uint64_t checksEvery = 0, checksTrusting = 0, rays = 0;
  forEachTarget([&] {
    const int width = kernels::packetWidth();
    for (int scene = 0; scene < 3; ++scene) {
      const auto scn = classifiedRandomScene(uint32_t(300 + scene), glm::ivec3(30, 24, 26),
                                             glm::dvec3(0.8, 0.8, 1.0), rng);
      const Volume* vol = scn->volume.get();
      const TransferLut& lut = scn->lut;
      const CellGrid& cells = scn->cells;
      GradientBricks& gradients = scn->gradients;
      const Grid every = [&] {
        Grid g = kernels::makeGrid(*vol, cells, lut, &gradients);
        g.uncheckedSamples = 0;
        return g;
      }();
      const kernels::Shading sh{0.98f};
      const std::pair<int, int> policies[] = {{1, 1}, {2, 7}, {4, 16}, {8, 64}, {0, 3}};
      for (const auto& [trust, unchecked] : policies) {
        Grid trusting = every;
        trusting.trustChecks = trust, trusting.uncheckedSamples = unchecked;
        for (bool shade : {false, true})
          for (int packet = 0; packet < 25; ++packet) {
            const int n = width;
            Ray rayPack[kernels::kMaxPacketLanes];
            int64_t k0[kernels::kMaxPacketLanes];
            Accum basic[kernels::kMaxPacketLanes], scalar[kernels::kMaxPacketLanes],
                packed[kernels::kMaxPacketLanes];
            Counters scalarCounts, packetCounts;
            for (int i = 0; i < n; ++i) {
              rayPack[i] = randomRay(rng, *vol, k0[i]);
              Counters none, mine, reference;
              auto noop = [](int64_t, const kernels::Loc&) {};
              Accum everyAcc;
              if (shade) {
                kernels::integrateBasic<true>(every, rayPack[i], k0[i], sh, basic[i], none);
                kernels::integrateExact<true>(trusting, rayPack[i], k0[i], sh, scalar[i], mine, noop);
                kernels::integrateExact<true>(every, rayPack[i], k0[i], sh, everyAcc, reference, noop);
              } else {
                kernels::integrateBasic<false>(every, rayPack[i], k0[i], sh, basic[i], none);
                kernels::integrateExact<false>(trusting, rayPack[i], k0[i], sh, scalar[i], mine, noop);
                kernels::integrateExact<false>(every, rayPack[i], k0[i], sh, everyAcc, reference, noop);
              }
              ASSERT_EQ(std::memcmp(&basic[i].argb, &scalar[i].argb, sizeof basic[i].argb), 0)
                  << "policy " << trust << "/" << unchecked << " changed a pixel";
              ASSERT_TRUE(basic[i].depth == scalar[i].depth ||
                          (std::isinf(basic[i].depth) && std::isinf(scalar[i].depth)));
              ASSERT_TRUE(sameAccum(everyAcc, scalar[i])) << "entry depth moved";
              ASSERT_LE(mine.cellChecks, reference.cellChecks);
              // What the skipping kernel spans is what basic samples from the same start (the renderer
              // picks a packet's kernel by it).
              ASSERT_EQ(mine.spanned, none.samples);
              ASSERT_EQ(reference.spanned, none.samples);
              ASSERT_EQ(none.spanned, none.samples);
              checksEvery += reference.cellChecks, checksTrusting += mine.cellChecks, ++rays;
              scalarCounts.samples += mine.samples, scalarCounts.cellChecks += mine.cellChecks;
              scalarCounts.leaps += mine.leaps, scalarCounts.composited += mine.composited;
              scalarCounts.spanned += mine.spanned;
            }
            kernels::integratePacket(trusting, rayPack, k0, n, true, shade, sh, packed, packetCounts);
            for (int i = 0; i < n; ++i) ASSERT_TRUE(sameAccum(scalar[i], packed[i])) << "lane " << i;
            EXPECT_EQ(packetCounts.samples, scalarCounts.samples);
            EXPECT_EQ(packetCounts.cellChecks, scalarCounts.cellChecks);
            EXPECT_EQ(packetCounts.leaps, scalarCounts.leaps);
            EXPECT_EQ(packetCounts.composited, scalarCounts.composited);
            EXPECT_EQ(packetCounts.spanned, scalarCounts.spanned);
          }
      }
    }
  });
  std::cout << rays << " rays: " << checksTrusting << " checks with trusting policies, " << checksEvery
            << " checking every sample\n";
  EXPECT_LT(double(checksTrusting), 0.9 * double(checksEvery)) << "trusted runs should save checks";
}

struct PacketPhantom : ::testing::Test {
  static std::shared_ptr<ColonPhantom> phantom;
  static void SetUpTestSuite() {
    ColonPhantomOptions o;
    o.dims = {125, 75, 100};
    phantom = std::make_shared<ColonPhantom>(makeColonPhantom(o));
  }
};
std::shared_ptr<ColonPhantom> PacketPhantom::phantom;

// Every mode gives the same image and counters with and without packets, and exact equals basic, on
// every target.
TEST_F(PacketPhantom, EveryModeIdenticalWithAndWithoutPacketsOnEveryTarget) {
  Renderer r;
  r.setVolume(std::make_shared<Volume>(phantom->volume));
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  const auto& path = phantom->centerline;
  forEachTarget([&] {
    for (size_t i = 0; i + 6 < path.size(); i += path.size() / 3) {
      for (bool parallel : {false, true}) {
        Camera cam =
            parallel ? parallelLookAt(path[i], path[i + 5], 30.0) : perspectiveLookAt(path[i], path[i + 5]);
        for (bool shade : {true, false}) {
          FrameStats s1, s2;
          const Image basicScalar =
              renderSmallFrame(r, cam, RenderMode::Basic, 72, 56, {.packets = false, .shade = shade}, s1);
          const Image basic =
              renderSmallFrame(r, cam, RenderMode::Basic, 72, 56, {.packets = true, .shade = shade}, s2);
          expectSameFrame(basic, s2, basicScalar, s1, "basic");
          for (RenderMode mode : {RenderMode::Exact, RenderMode::Preview, RenderMode::Oracle}) {
            FrameStats a, b;
            const Image scalar =
                renderSmallFrame(r, cam, mode, 72, 56, {.packets = false, .shade = shade}, a, &basic);
            const Image packed =
                renderSmallFrame(r, cam, mode, 72, 56, {.packets = true, .shade = shade}, b, &basic);
            expectSameFrame(packed, b, scalar, a, toString(mode));
            if (mode != RenderMode::Preview) {
              EXPECT_EQ(packed.rgba, basic.rgba) << toString(mode) << " vs basic";
            }
          }
        }
      }
    }
  });
}

TEST(PacketKernels, SelectPacketTargetRunsTheNamedTargetAndRefusesOthers) {
  ASSERT_TRUE(kernels::selectPacketTarget("best"));
  const std::string best = kernels::packetTargetName();
  for (const int64_t target : kernels::packetTargets()) {
    kernels::forcePacketTarget(target);
    std::string name = kernels::packetTargetName(), lower = name;
    for (char& ch : lower) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    kernels::forcePacketTarget(0);
    ASSERT_TRUE(kernels::selectPacketTarget(lower.c_str())) << name;
    EXPECT_EQ(kernels::packetTargetName(), name);
    if (name == "AVX3") {
      ASSERT_TRUE(kernels::selectPacketTarget("AVX512"));
      EXPECT_EQ(std::string(kernels::packetTargetName()), "AVX3");
    }
  }
  const std::string before = kernels::packetTargetName();
  EXPECT_FALSE(kernels::selectPacketTarget("no-such-target"));
  EXPECT_FALSE(kernels::selectPacketTarget(""));
  EXPECT_EQ(kernels::packetTargetName(), before) << "a refused name changes nothing";
  ASSERT_TRUE(kernels::selectPacketTarget("BEST"));
  EXPECT_EQ(kernels::packetTargetName(), best);
}

}  // namespace
}  // namespace corridor::test
