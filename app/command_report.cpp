// corridor report: image error against run time. Parses the options, runs the sweep
// (report_sweep.h) into one results struct and hands it to the writers (report_writers.h), which
// write summary.md, results.json, CSVs and PNG plots.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/report_sweep.h"
#include "app/report_writers.h"
#include "app/scene.h"
#include "io/durable_file.h"
#include "renderer/renderer.h"

namespace corridor::app {

void addReportCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    std::string outDir = "report";
    ReportSweepOptions sweep;
    bool quick = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("report", "Measure image error against run time and write a report folder");
  addSceneOptions(*cmd, o->scene);
  cmd->add_option("-o,--output", o->outDir, "Report folder");
  cmd->add_option("--views", o->sweep.views, "Views along the path per measurement point")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--enlargements", o->sweep.enlargements, "Enlargement factors to sweep")
      ->delimiter(',')
      ->check(finiteIn(0.01, 100.0));
  cmd->add_option("--parallel-width", o->sweep.parallelWidthMm, "View width of the parallel sweep, mm")
      ->check(finiteIn(1e-3, 1e5));
  cmd->add_option("--threads", o->sweep.threads, "Worker threads (0 = all)")->check(threadCount());
  cmd->add_flag("--quick", o->quick, "Small smoke run: 2 views, enlargements 1,4,7");
  cmd->add_flag("--step-only", o->sweep.stepOnly,
                "Only the step convergence (exact mode against step/16), no enlargement sweep");
  cmd->callback([o] {
    if (o->quick) {
      o->sweep.views = 2;
      o->sweep.enlargements = {1, 4, 7};
    }
    for (double e : o->sweep.enlargements)
      if (!(e > 0 && e <= 100)) throw std::runtime_error("enlargement factors must lie in (0, 100]");
    Scene scene = loadScene(o->scene, nullptr, /*flight=*/true);
    if (scene.path.size() < 8)
      throw std::runtime_error("report needs a path of at least 8 waypoints (--path FILE)");
    std::filesystem::path dir(o->outDir);
    makeDirectories(dir.string());
    { DurableWriter probe((dir / "summary.md").string()); }  // unwritable: said now, not after the sweep
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    renderer.prepare(o->sweep.threads);

    ReportResults results = runReportSweep(renderer, scene, o->sweep);
    writeReportCsv(dir, results);
    if (std::optional<std::string> note = writeReportPlots(dir, results)) results.notes.push_back(*note);
    writeReportJson(dir, results);
    writeReportMarkdown(dir, results);
    std::cout << "report written to " << dir.string() << "/summary.md\n";
  });
}

}  // namespace corridor::app
