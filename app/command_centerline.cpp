// corridor centerline VOLUME [--seed x,y,z | --seed-voxel i,j,k | --segment N] [--to x,y,z] -o path.txt:
// the air-filled lumen connected to the seed and a centerline through it, written as a path file.
#include <chrono>
#include <glm/vec3.hpp>
#include <iomanip>
#include <iostream>
#include <memory>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/scene.h"
#include "io/lumen/gas_segments.h"
#include "io/lumen/lumen_centerline.h"
#include "io/path_file.h"
#include "io/volume_io.h"

namespace corridor::app {

void addCenterlineCommand(CLI::App& app) {
  struct Options {
    std::string volume, output, series;
    std::vector<double> seed, seedVoxel, to;
    double thresholdHu = -800, spacingMm = 1.0, smoothingMm = 3.0;
    int segment = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("centerline", "Segment the air-filled lumen from a seed and write its centerline");
  cmd->add_option("volume", o->volume, "Volume file or DICOM directory")->required();
  cmd->add_option("-o,--output", o->output, "Path file to write (x y z world mm per line)")->required();
  cmd->add_option("--series", o->series, "DICOM series UID (default: the largest in the directory)");
  auto* seed =
      cmd->add_option(
             "--seed", o->seed,
             "Seed inside the lumen, world mm x,y,z (default: the largest air region inside the body)")
          ->delimiter(',')
          ->expected(3)
          ->check(finiteCoordinate());
  auto* seedVoxel =
      cmd->add_option("--seed-voxel", o->seedVoxel, "Seed as voxel indices i,j,k instead of world mm")
          ->delimiter(',')
          ->expected(3)
          ->check(finiteIn(-1e6, 1e6))
          ->excludes(seed);
  cmd->add_option("--segment", o->segment,
                  "Gas segment N as `corridor segments` lists them (1 = largest, over 20 ml), end to end")
      ->check(CLI::Range(1, 1000000))
      ->excludes(seed)
      ->excludes(seedVoxel);
  cmd->add_option("--to", o->to,
                  "End point, world mm x,y,z (default: the lumen point farthest from the start)")
      ->delimiter(',')
      ->expected(3)
      ->check(finiteCoordinate());
  cmd->add_option("--threshold", o->thresholdHu, "Lumen = voxels below this HU")
      ->check(finiteIn(-1100.0, 0.0));
  cmd->add_option("--spacing", o->spacingMm, "mm between output points")->check(finiteIn(0.05, 50.0));
  cmd->add_option("--smooth", o->smoothingMm, "Gaussian smoothing sigma along the path, mm")
      ->check(finiteIn(0.0, 50.0));
  cmd->callback([o] {
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    Volume vol = loadVolumeWithNotes(o->volume, o->series);
    auto t1 = Clock::now();
    CenterlineOptions opt;
    opt.airBelowHu = o->thresholdHu;
    opt.spacingMm = o->spacingMm;
    opt.smoothingMm = o->smoothingMm;
    if (o->seed.size() == 3) opt.seedMm = glm::dvec3(o->seed[0], o->seed[1], o->seed[2]);
    if (o->seedVoxel.size() == 3)
      opt.seedMm = vol.worldOf(glm::dvec3(o->seedVoxel[0], o->seedVoxel[1], o->seedVoxel[2]));
    if (o->segment > 0) {
      GasSegmentOptions so;
      so.airBelowHu = o->thresholdHu;
      const std::vector<GasSegment> segments = findGasSegments(vol, so);
      if (size_t(o->segment) > segments.size())
        throw std::runtime_error("--segment " + std::to_string(o->segment) + ": " + o->volume + " has " +
                                 std::to_string(segments.size()) + " gas segments over 20 ml");
      opt.seedMm = segments[size_t(o->segment - 1)].seedMm;
      opt.endToEnd = o->to.empty();
    }
    if (o->to.size() == 3) opt.endMm = glm::dvec3(o->to[0], o->to[1], o->to[2]);
    Centerline c = findLumenCenterline(vol, opt);
    auto t2 = Clock::now();
    savePath(o->output, c.points);
    double minWall = 1e9, meanWall = 0;
    for (double w : c.wallDistanceMm) minWall = std::min(minWall, w), meanWall += w;
    meanWall /= double(std::max<size_t>(1, c.wallDistanceMm.size()));
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    std::cout << std::fixed << std::setprecision(1) << "volume " << vol.dims.x << "x" << vol.dims.y << "x"
              << vol.dims.z << ", spacing " << std::setprecision(3) << vol.spacing.x << "x" << vol.spacing.y
              << "x" << vol.spacing.z << " mm, loaded in " << std::setprecision(0) << ms(t0, t1) << " ms\n"
              << std::setprecision(1) << "lumen below " << o->thresholdHu << " HU: " << c.lumenVoxels
              << " voxels, " << c.lumenMl << " ml; seed " << formatMm(c.seedMm)
              << (c.automaticSeed ? " (automatic)" : "") << "\n"
              << "centerline " << formatMm(c.startMm) << " -> " << formatMm(c.endMm) << ": " << c.lengthMm
              << " mm, " << c.points.size() << " points " << o->spacingMm << " mm apart, smoothing "
              << c.smoothingUsedMm << " mm, wall distance min " << minWall << " mean " << meanWall << " mm; "
              << std::setprecision(0) << ms(t1, t2) << " ms -> " << o->output << "\n";
  });
}

}  // namespace corridor::app
