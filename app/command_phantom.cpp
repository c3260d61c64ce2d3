// corridor phantom colon -o colon.mha [--dims WxHxD] [--spacing SXxSYxSZ] [--seed N] [--no-gas-pocket]
// [--path-out FILE] [--compress] [--tagged-fluid] [--position supine|prone]
#include <cmath>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/scene.h"
#include "io/path_file.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/phantom_truth.h"
#include "io/volume_io.h"

namespace corridor::app {
namespace {

// "0.65x0.65x1.0" -> mm per voxel; each field a finite number in (0, 100].
glm::dvec3 parseSpacing(const std::string& text) {
  glm::dvec3 out(0.0);
  size_t pos = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const size_t x = axis < 2 ? text.find('x', pos) : std::string::npos;
    const std::string field = text.substr(pos, x == std::string::npos ? std::string::npos : x - pos);
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(field, &used);
    } catch (...) {
      used = 0;
    }
    if (field.empty() || used != field.size() || !std::isfinite(v) || v <= 0 || v > 100 ||
        (axis < 2 && x == std::string::npos))
      throw std::runtime_error("--spacing '" + text + "': needs three numbers SXxSYxSZ, each in (0, 100] mm");
    out[axis] = v;
    pos = x + 1;
  }
  return out;
}

}  // namespace

void addPhantomCommand(CLI::App& app) {
  struct Options {
    std::string kind, output, pathOut, dims = "250x150x200", spacing, position = "supine";
    uint64_t seed = 1;
    bool noGasPocket = false, compress = false, taggedFluid = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("phantom", "Write a built-in synthetic volume and its centerline");
  cmd->add_option("kind", o->kind, "Phantom kind")->required()->check(CLI::IsMember({"colon"}));
  cmd->add_option("-o,--output", o->output, "Output volume (.mha)")->required();
  cmd->add_option("--dims", o->dims, "Size WxHxD (without --spacing the extent stays 175x105x200 mm)");
  cmd->add_option(
      "--spacing", o->spacing,
      "CT geometry: voxel spacing SXxSYxSZ mm (e.g. 0.65x0.65x1.0); the field of view is dims x spacing, "
      "with an abdomen, the table and air around it");
  cmd->add_flag("--no-gas-pocket", o->noGasPocket, "Leave out the second, separate gas segment");
  cmd->add_flag("--compress", o->compress,
                "zlib-compress the .mha payload (about half the size here, read about 5x slower)");
  cmd->add_flag("--tagged-fluid", o->taggedFluid,
                "Tagged fluid (oral contrast) pools at the dependent side, a polyp submerged in each, a "
                "collapsed section splitting the gas; writes OUTPUT without extension + .truth.json");
  cmd->add_option("--position", o->position,
                  "supine | prone (implies --tagged-fluid): prone is the same colon deformed as lying on the "
                  "belly, fluid on the anterior side, the collapsed section elsewhere")
      ->check(CLI::IsMember({"supine", "prone"}));
  cmd->add_option("--seed", o->seed, "Noise seed");
  cmd->add_option("--path-out", o->pathOut,
                  "Centerline file (default: OUTPUT without extension + .path.txt)");
  cmd->callback([o] {
    auto d = parsePhantomDims(o->dims);
    ColonPhantomOptions po;
    po.dims = glm::ivec3(d[0], d[1], d[2]);
    po.seed = o->seed;
    po.gasPocket = !o->noGasPocket;
    if (!o->spacing.empty()) po.spacingMm = parseSpacing(o->spacing);
    po.tagging.enabled = o->taggedFluid || o->position == "prone";
    if (o->position == "prone") po.tagging.position = PatientPosition::Prone;
    ColonPhantom ph = makeColonPhantom(po);
    saveVolumeMha(o->output, ph.volume, o->compress);
    const auto dot = o->output.rfind('.');
    const std::string stem = dot == std::string::npos ? o->output : o->output.substr(0, dot);
    std::string pathOut = o->pathOut;
    if (pathOut.empty()) pathOut = stem + ".path.txt";
    savePath(pathOut, ph.centerline);
    std::cout << "wrote " << o->output << " (" << d[0] << "x" << d[1] << "x" << d[2] << ", spacing "
              << ph.volume.spacing.x << "x" << ph.volume.spacing.y << "x" << ph.volume.spacing.z
              << " mm) and " << pathOut << " (" << ph.centerline.size() << " waypoints)\n";
    if (ph.ctGeometry)
      std::cout << "CT geometry: field of view " << d[0] * ph.volume.spacing.x << " x "
                << d[1] * ph.volume.spacing.y << " x " << d[2] * ph.volume.spacing.z << " mm\n";
    if (ph.gasPocket)
      std::cout << "second gas segment: " << ph.gasPocket->volumeMl() << " ml, " << ph.gasPocket->lengthMm()
                << " mm long, centre " << 0.5 * (ph.gasPocket->a.x + ph.gasPocket->b.x) << ","
                << 0.5 * (ph.gasPocket->a.y + ph.gasPocket->b.y) << ","
                << 0.5 * (ph.gasPocket->a.z + ph.gasPocket->b.z) << " mm\n";
    if (ph.taggedFluid) {
      const std::string truthOut = stem + ".truth.json";
      savePhantomTruth(truthOut, ph);
      size_t submerged = 0;
      for (const Polyp& p : ph.polyps) submerged += p.submerged ? 1 : 0;
      std::cout << "tagged fluid: " << ph.fluidMl << " ml in " << ph.pools.size() << " pools, " << submerged
                << " polyps submerged, collapsed section "
                << (ph.collapsed ? ph.collapsed->toMm - ph.collapsed->fromMm : 0.0) << " mm; truth in "
                << truthOut << "\n";
    }
  });
}

}  // namespace corridor::app
