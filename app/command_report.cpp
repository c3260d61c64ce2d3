// corridor report: image error against run time. Sweeps the enlargement factor (through image size at
// fixed views) for the corridor variants in both projections, measures the exact method's
// discretisation error as the step shrinks, and writes summary.md, results.json, CSVs and PNG plots.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/method_comparison.h"
#include "app/scene.h"
#include "renderer/renderer.h"

namespace corridor::app {
namespace {

struct Variant {
  std::string name, label;
  CorridorSettings corridor;
};

std::vector<Variant> corridorVariants() {
  std::vector<Variant> v;
  v.push_back({"paper", "paper: reuse the first ray's distance", {CorridorStart::ReuseDistance, 0.0, 0}});
  v.push_back({"paper_guard_1", "paper, 1 voxel earlier", {CorridorStart::ReuseDistance, 1.0, 0}});
  v.push_back({"own_entry", "own entry into the projected cell", {CorridorStart::OwnEntry, 0.0, 0}});
  v.push_back({"guard_1", "own entry, 1 voxel earlier (default)", {CorridorStart::OwnEntry, 1.0, 0}});
  v.push_back({"guard_3", "own entry, 3 voxels earlier", {CorridorStart::OwnEntry, 3.0, 0}});
  v.push_back({"edge_recheck", "own entry, outline edge re-cast (1 px)", {CorridorStart::OwnEntry, 0.0, 1}});
  v.push_back({"block_3", "own entry into the 3x3x3 block, 1 voxel earlier", {CorridorStart::OwnEntry, 1.0, 0, 3}});
  return v;
}

std::string num(double v, int precision = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

void runGnuplot(const std::filesystem::path& dir, const std::string& script, std::vector<std::string>& notes) {
  std::filesystem::path file = dir / "plots.gp";
  std::ofstream(file) << script;
  std::string cmd = "cd '" + dir.string() + "' && gnuplot plots.gp 2> gnuplot.log";
  if (std::system(cmd.c_str()) != 0) notes.push_back("gnuplot failed or is missing: no PNG plots (see gnuplot.log)");
}

}  // namespace

void addReportCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    std::string outDir = "report";
    int views = 6, threads = 0;
    double parallelWidthMm = 30.0;
    std::vector<double> enlargements{1, 2, 4, 7, 10, 14};
    bool quick = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Measure image error against run time and write a report folder");
  addSceneOptions(*cmd, o->scene);
  cmd->add_option("-o,--output", o->outDir, "Report folder");
  cmd->add_option("--views", o->views, "Views along the path per measurement point")->check(CLI::Range(1, 1000));
  cmd->add_option("--enlargements", o->enlargements, "Enlargement factors to sweep")
      ->delimiter(',')
      ->check(finiteIn(0.01, 100.0));
  cmd->add_option("--parallel-width", o->parallelWidthMm, "View width of the parallel sweep, mm")
      ->check(finiteIn(1e-3, 1e5));
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all)")->check(threadCount());
  cmd->add_flag("--quick", o->quick, "Small smoke run: 2 views, enlargements 1,4,7");
  cmd->callback([o] {
    if (o->quick) {
      o->views = 2;
      o->enlargements = {1, 4, 7};
    }
    for (double e : o->enlargements)
      if (!(e > 0 && e <= 100)) throw std::runtime_error("enlargement factors must lie in (0, 100]");
    Scene scene = loadScene(o->scene);
    if (scene.path.size() < 8) throw std::runtime_error("report needs a path of at least 8 waypoints (--path FILE)");
    std::filesystem::path dir(o->outDir);
    std::filesystem::create_directories(dir);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    renderer.prepare(o->threads);
    const Volume& vol = *scene.volume;
    const double voxelMm = std::cbrt(vol.spacing.x * vol.spacing.y * vol.spacing.z);
    std::vector<std::string> notes;

    // Views spread along the path, looking ahead.
    std::vector<Camera> views;
    {
      glm::dvec3 up(0, 0, 1);
      ViewOptions persp;
      size_t last = scene.path.size() - 7;
      for (int v = 0; v < o->views; ++v) {
        size_t i = size_t(double(v + 0.5) * double(last) / double(o->views));
        views.push_back(cameraOnPath(scene.path, i, up, persp));
      }
    }

    nlohmann::json results;
    results["scene"] = scene.name;
    results["machine"] = machineDescription(o->threads);
    results["build"] = buildType();
    results["views"] = o->views;
    results["voxel_mm"] = voxelMm;
    const std::vector<Variant> variants = corridorVariants();

    // --- Enlargement sweep, both projections ---
    std::string gp = "set terminal pngcairo noenhanced size 900,600 font 'sans,11'\nset colorsequence podo\nset key outside right\nset grid\n";
    for (const std::string projection : {"perspective", "parallel"}) {
      std::ofstream csv(dir / ("tradeoff_" + projection + ".csv"));
      csv << "enlargement_target,enlargement,size,method,median_ms,psnr_db,pixels_differing_pct,depth_error_mm,"
             "rays_traversing_space_pct\n";
      // Image size per target: perspective from the median enlargement at 256 px; parallel exactly.
      double efAt256 = 1;
      if (projection == "perspective") {
        std::vector<double> ef;
        for (const Camera& c : views) {
          RenderSettings s;
          s.mode = RenderMode::Exact;
          s.threads = o->threads;
          Image img;
          FrameStats st;
          renderer.render(c, s, img, st);
          ef.push_back(st.enlargementFactor);
        }
        efAt256 = median(ef);
      }
      nlohmann::json points = nlohmann::json::array();
      for (double target : o->enlargements) {
        int size = projection == "perspective" ? int(std::lround(256.0 * target / efAt256))
                                               : int(std::lround(target * o->parallelWidthMm / voxelMm));
        size = std::clamp(size, 8, 2048);
        RenderSettings base;
        base.width = base.height = size;
        base.threads = o->threads;
        std::vector<Method> methods;
        for (RenderMode m : {RenderMode::Exact, RenderMode::Oracle}) {
          Method mm{toString(m), base};
          mm.settings.mode = m;
          methods.push_back(mm);
        }
        for (const Variant& v : variants) {
          Method mm{v.name, base};
          mm.settings.mode = RenderMode::Preview;
          mm.settings.corridor = v.corridor;
          methods.push_back(mm);
        }
        std::vector<std::vector<MethodResult>> perMethod(methods.size() + 1);
        for (const Camera& view : views) {
          Camera c = view;
          if (projection == "parallel") {
            c.projection = Projection::Parallel;
            c.viewWidthMm = o->parallelWidthMm;
          }
          ViewComparison cmp = compareMethods(renderer, c, base, methods);
          perMethod[0].push_back(cmp.basic);
          for (size_t m = 0; m < methods.size(); ++m) perMethod[m + 1].push_back(cmp.methods[m]);
        }
        auto summarise = [&](const std::string& name, const std::vector<MethodResult>& runs) {
          std::vector<double> ms, psnr, diff, depth, space, ef;
          for (const MethodResult& r : runs) {
            ms.push_back(r.ms);
            psnr.push_back(std::isfinite(r.error.psnrDb) ? r.error.psnrDb : 99.0);
            diff.push_back(r.error.pixelsDifferingPct);
            depth.push_back(r.error.depthMeanAbsMm);
            space.push_back(100.0 * r.stats.spaceTraversalShare());
            ef.push_back(r.stats.enlargementFactor);
          }
          nlohmann::json p = {{"enlargement_target", target}, {"enlargement", median(ef)}, {"size", size},
                              {"method", name}, {"median_ms", median(ms)}, {"psnr_db", median(psnr)},
                              {"pixels_differing_pct", median(diff)}, {"depth_error_mm", median(depth)},
                              {"rays_traversing_space_pct", median(space)}};
          csv << target << ',' << median(ef) << ',' << size << ',' << name << ',' << median(ms) << ',' << median(psnr)
              << ',' << median(diff) << ',' << median(depth) << ',' << median(space) << '\n';
          points.push_back(p);
        };
        summarise("basic", perMethod[0]);
        for (size_t m = 0; m < methods.size(); ++m) summarise(methods[m].name, perMethod[m + 1]);
        std::cout << projection << " enlargement " << target << " (" << size << "x" << size << ") measured\n";
      }
      results[projection] = points;
      // Plot data: one block per method (gnuplot "index"), rows in enlargement order.
      std::vector<std::string> names{"basic", "exact", "oracle"};
      for (const Variant& v : variants) names.push_back(v.name);
      {
        std::ofstream dat(dir / ("tradeoff_" + projection + ".dat"));
        for (const std::string& name : names) {
          dat << "# " << name << ": enlargement size ms psnr_db differing_pct depth_error_mm\n";
          for (const auto& p : points)
            if (p["method"] == name)
              dat << p["enlargement"].get<double>() << ' ' << p["size"].get<int>() << ' ' << p["median_ms"].get<double>()
                  << ' ' << p["psnr_db"].get<double>() << ' ' << p["pixels_differing_pct"].get<double>() << ' '
                  << p["depth_error_mm"].get<double>() << '\n';
          dat << "\n\n";
        }
      }
      // Error against time: each variant a curve through its enlargement points; exact and oracle
      // sit at zero error. Then PSNR and time against the enlargement factor.
      const std::string f = "tradeoff_" + projection + ".dat";
      auto series = [&](size_t from, const std::string& cols) {
        std::string out;
        for (size_t n = from; n < names.size(); ++n)
          out += std::string(n > from ? ", " : "") + "'" + f + "' index " + std::to_string(n) + " using " + cols +
                 " with linespoints title '" + names[n] + "'";
        return out + "\n";
      };
      gp += "set output 'error_vs_time_" + projection + ".png'\nset title 'Preview error against time, " + projection +
            " (one point per enlargement factor)'\nset xlabel 'median ms per frame'\nset logscale x\n"
            "set ylabel 'pixels differing by more than 2/255 (%)'\nplot " + series(1, "3:5");
      gp += "unset logscale x\nset output 'psnr_vs_enlargement_" + projection + ".png'\nset title 'Preview PSNR against "
            "basic casting, " + projection + "'\nset xlabel 'enlargement factor'\nset ylabel 'PSNR (dB)'\nplot " +
            series(3, "1:4");
      gp += "set output 'ms_vs_enlargement_" + projection + ".png'\nset title 'Time per frame, " + projection +
            "'\nset ylabel 'median ms per frame'\nset logscale y\nplot " + series(0, "1:3") + "unset logscale y\n";
    }

    // --- Exact method: discretisation error against run time as the step shrinks ---
    {
      const double baseStep = renderer.effectiveStepMm(RenderSettings{});
      std::vector<double> factors{8, 4, 2, 1, 0.5};
      RenderSettings ref;
      ref.mode = RenderMode::Exact;
      ref.width = ref.height = 192;
      ref.threads = o->threads;
      ref.stepMm = baseStep / 16.0;
      std::vector<Image> refs;
      for (const Camera& c : views) {
        Image img;
        FrameStats st;
        renderer.render(c, ref, img, st);
        refs.push_back(img);
      }
      std::ofstream csv(dir / "step_convergence.csv");
      csv << "step_mm,median_ms,rmse,psnr_db,observed_order\n";
      nlohmann::json conv = nlohmann::json::array();
      double previousRmse = -1;
      for (double f : factors) {
        RenderSettings s = ref;
        s.stepMm = baseStep * f;
        std::vector<double> ms, rmse;
        for (size_t v = 0; v < views.size(); ++v) {
          Image img;
          FrameStats st;
          renderer.render(views[v], s, img, st);
          ms.push_back(st.ms);
          rmse.push_back(compareImages(img, refs[v]).rmse);
        }
        double e = median(rmse);
        double order = previousRmse > 0 && e > 0 ? std::log2(previousRmse / e) : 0.0;
        csv << s.stepMm << ',' << median(ms) << ',' << e << ',' << 20 * std::log10(255.0 / std::max(e, 1e-9)) << ','
            << order << '\n';
        conv.push_back({{"step_mm", s.stepMm}, {"median_ms", median(ms)}, {"rmse", e}, {"observed_order", order}});
        previousRmse = e;
      }
      results["step_convergence"] = {{"reference_step_mm", ref.stepMm}, {"points", conv}};
      gp += "set output 'step_convergence.png'\nset title 'Exact mode: error against time as the step halves "
            "(reference: step/16)'\nset logscale xy\nset xlabel 'median ms per frame'\nset ylabel 'RMSE against "
            "reference (8-bit)'\nset datafile separator ','\nplot 'step_convergence.csv' every ::1 using 2:3 with linespoints title 'exact', "
            "'' every ::1 using 2:3:(sprintf('%.3g mm', $1)) with labels offset 1,1 notitle\nunset logscale xy\nset datafile separator whitespace\n";
    }

    runGnuplot(dir, gp, notes);
    results["notes"] = notes;
    std::ofstream(dir / "results.json") << results.dump(2) << "\n";

    // --- Markdown summary ---
    std::ofstream md(dir / "summary.md");
    md << "# Corridor report\n\n" << "- Scene: " << scene.name << "\n- Machine: " << results["machine"].get<std::string>()
       << "\n- Build: " << results["build"].get<std::string>() << "\n- Views per point: " << o->views
       << " along the path (medians over views)\n\n";
    for (const std::string projection : {"perspective", "parallel"}) {
      md << "## Preview error against time, " << projection << "\n\n"
         << "| enlargement | size | method | ms | PSNR dB | differing % | depth err mm | rays searching % |\n"
         << "|---|---|---|---|---|---|---|---|\n";
      for (const auto& p : results[projection])
        md << "| " << num(p["enlargement"].get<double>(), 2) << " | " << p["size"].get<int>() << " | "
           << p["method"].get<std::string>() << " | " << num(p["median_ms"].get<double>(), 2) << " | "
           << (p["method"] == "basic" ? std::string("reference") : num(p["psnr_db"].get<double>(), 1)) << " | " << num(p["pixels_differing_pct"].get<double>(), 2) << " | "
           << num(p["depth_error_mm"].get<double>(), 3) << " | " << num(p["rays_traversing_space_pct"].get<double>(), 1)
           << " |\n";
      md << "\n![error vs time](error_vs_time_" << projection << ".png)\n![psnr](psnr_vs_enlargement_" << projection
         << ".png)\n![ms](ms_vs_enlargement_" << projection << ".png)\n\n";
    }
    md << "## Exact mode: discretisation error as the step shrinks\n\nReference: exact mode at step "
       << num(results["step_convergence"]["reference_step_mm"].get<double>(), 4)
       << " mm (16x smaller than the default). Observed order = log2(error(2h) / error(h)).\n\n"
       << "| step mm | ms | RMSE | observed order |\n|---|---|---|---|\n";
    for (const auto& p : results["step_convergence"]["points"])
      md << "| " << num(p["step_mm"].get<double>(), 4) << " | " << num(p["median_ms"].get<double>(), 2) << " | "
         << num(p["rmse"].get<double>(), 3) << " | " << num(p["observed_order"].get<double>(), 2) << " |\n";
    md << "\n![step convergence](step_convergence.png)\n";
    for (const std::string& n : notes) md << "\nNote: " << n << "\n";
    std::cout << "report written to " << dir.string() << "/summary.md\n";
  });
}

}  // namespace corridor::app
