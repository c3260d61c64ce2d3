// corridor phantom colon -o colon.mha [--dims WxHxD] [--seed N] [--path-out FILE]
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/scene.h"
#include "io/path_file.h"
#include "io/phantom_colon.h"
#include "io/volume_io.h"

namespace corridor::app {

void addPhantomCommand(CLI::App& app) {
  struct Options {
    std::string kind, output, pathOut, dims = "250x150x200";
    uint64_t seed = 1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("phantom", "Write a built-in synthetic volume and its centerline");
  cmd->add_option("kind", o->kind, "Phantom kind")->required()->check(CLI::IsMember({"colon"}));
  cmd->add_option("-o,--output", o->output, "Output volume (.mha)")->required();
  cmd->add_option("--dims", o->dims, "Size WxHxD (the extent stays 175x105x200 mm)");
  cmd->add_option("--seed", o->seed, "Noise seed");
  cmd->add_option("--path-out", o->pathOut, "Centerline file (default: OUTPUT without extension + .path.txt)");
  cmd->callback([o] {
    auto d = parsePhantomDims(o->dims);
    ColonPhantomOptions po;
    po.dims = glm::ivec3(d[0], d[1], d[2]);
    po.seed = o->seed;
    ColonPhantom ph = makeColonPhantom(po);
    saveVolumeMha(o->output, ph.volume);
    std::string pathOut = o->pathOut;
    if (pathOut.empty()) {
      auto dot = o->output.rfind('.');
      pathOut = (dot == std::string::npos ? o->output : o->output.substr(0, dot)) + ".path.txt";
    }
    savePath(pathOut, ph.centerline);
    std::cout << "wrote " << o->output << " (" << d[0] << "x" << d[1] << "x" << d[2] << ", spacing "
              << ph.volume.spacing.x << "x" << ph.volume.spacing.y << "x" << ph.volume.spacing.z << " mm) and "
              << pathOut << " (" << ph.centerline.size() << " waypoints)\n";
  });
}

}  // namespace corridor::app
