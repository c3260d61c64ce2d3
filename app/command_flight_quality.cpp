// corridor flight-quality (VOLUME | --phantom colon) --poses DIR/flight.jsonl: picture error against render
// time of the flight settings the frame budget can choose, on the poses a viewer run dumped
// (corridor view --report --dump-flight DIR). Each pose's exact frame at the view's size is the reference;
// each candidate (preview at a scale, cast in full, refined, renderer/refined_frame.h, or reprojected,
// renderer/reprojection.h) is upsampled as the window shows it (ui/flight_quality.h) and scored; render
// times are the minimum of --repeat runs. A reprojected candidate is the last picture of a flight
// forward to the pose (--flight-step-mm a picture, 2 x its age bound pictures from a full cast), so its
// reused pixels are as old as they get in steady flight.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/scene.h"
#include "renderer/image_metrics.h"
#include "renderer/refined_frame.h"
#include "renderer/reprojection.h"
#include "ui/flight_quality.h"

namespace corridor::app {

namespace {

std::vector<double> parseNumbers(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !std::isfinite(v) || v < 0 || v > 1000)
      throw std::runtime_error(flag + ": '" + item + "' is not a number in 0..1000");
    out.push_back(v);
  }
  if (out.empty()) throw std::runtime_error(flag + ": no numbers");
  return out;
}

glm::dvec3 vec3Of(const nlohmann::json& j, const std::string& key) {
  const nlohmann::json& v = j.at(key);
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

void addFlightQualityCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    std::string poses, scales = "0.125,0.19,0.25,0.35,0.5", refine = "0", reuse = "0", jsonPath;
    int threads = 2, repeat = 3, maxPoses = 8;
    double flightStepMm = 1.5;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "flight-quality", "Picture error (as the window shows it) against render time of flight settings");
  addSceneOptions(*cmd, o->scene);
  cmd->add_option("--poses", o->poses, "flight.jsonl of corridor view --report --dump-flight")->required();
  cmd->add_option("--scales", o->scales,
                  "Flight picture scales (share of the view's width), comma-separated");
  cmd->add_option("--refine", o->refine,
                  "Refinement colour thresholds (0..255, comma-separated; 0 = cast in full)");
  cmd->add_option("--reuse", o->reuse,
                  "Reprojection age bounds (1..64, comma-separated; 0 = none): pictures made from the last "
                  "one");
  cmd->add_option("--flight-step-mm", o->flightStepMm,
                  "Reprojected candidates: mm flown between pictures (45 mm/s at 30 pictures/s: 1.5)")
      ->check(CLI::Range(0.01, 100.0));
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all)")->check(threadCount());
  cmd->add_option("--repeat", o->repeat, "Runs per candidate (the minimum time is kept)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--max-poses", o->maxPoses, "Use at most this many poses, evenly spread")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--json", o->jsonPath, "Write the table as JSON");
  cmd->callback([o] {
    const std::vector<double> scales = parseNumbers(o->scales, "--scales");
    const std::vector<double> thresholds = parseNumbers(o->refine, "--refine");
    const std::vector<double> ages = parseNumbers(o->reuse, "--reuse");
    for (double a : ages)
      if (a > 64 || a != std::floor(a))
        throw std::runtime_error("--reuse: " + std::to_string(a) + " is not in 0..64");
    for (double s : scales)
      if (s <= 0 || s > 1) throw std::runtime_error("--scales: " + std::to_string(s) + " is not in (0, 1]");
    std::ifstream in(o->poses);
    if (!in) throw std::runtime_error(o->poses + ": cannot read");
    std::vector<nlohmann::json> poses;
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      if (line.empty()) continue;
      try {
        nlohmann::json j = nlohmann::json::parse(line);
        vec3Of(j, "position"), vec3Of(j, "forward"), vec3Of(j, "up");
        const int w = j.at("view_size").at(0).get<int>(), h = j.at("view_size").at(1).get<int>();
        if (w < 16 || h < 16 || w > 8192 || h > 8192) throw std::runtime_error("view_size out of range");
        poses.push_back(std::move(j));
      } catch (const std::exception& e) {
        throw std::runtime_error(o->poses + ": line " + std::to_string(lineNo) + ": " + e.what());
      }
    }
    if (poses.empty()) throw std::runtime_error(o->poses + ": no poses");
    if (int(poses.size()) > o->maxPoses) {
      std::vector<nlohmann::json> spread;
      for (int i = 0; i < o->maxPoses; ++i)
        spread.push_back(poses[size_t(i) * poses.size() / size_t(o->maxPoses)]);
      poses = std::move(spread);
    }
    Scene scene = loadScene(o->scene);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    struct Row {
      double scale, threshold, age;
      std::vector<double> psnr, ms, rays, refinedShare;
    };
    std::vector<Row> rows;
    for (double s : scales) {
      for (double t : thresholds) rows.push_back(Row{s, t, 0, {}, {}, {}, {}});
      for (double a : ages)
        if (a > 0) rows.push_back(Row{s, 0, a, {}, {}, {}, {}});
    }
    for (const nlohmann::json& j : poses) {
      Camera camera;
      camera.position = vec3Of(j, "position");
      camera.forward = vec3Of(j, "forward");
      camera.up = vec3Of(j, "up");
      if (j.value("projection", "perspective") == "parallel") camera.projection = Projection::Parallel;
      camera.verticalFovDeg = j.value("fov_deg", 90.0);
      camera.viewWidthMm = j.value("view_width_mm", 100.0);
      const int w = j["view_size"][0].get<int>(), h = j["view_size"][1].get<int>();
      RenderSettings base;
      base.threads = o->threads;
      base.mode = RenderMode::Exact;
      base.width = w;
      base.height = h;
      Image reference;
      FrameStats stats;
      renderer.render(camera, base, reference, stats);
      for (Row& row : rows) {
        RenderSettings s = base;
        s.mode = RenderMode::Preview;
        s.width = std::max(16, int(std::lround(w * row.scale)));
        s.height = std::max(16, int(std::lround(h * row.scale)));
        Image picture;
        double best = 1e300, rays = 0, share = 0;
        ReprojectionHistory approach;
        ReprojectionSettings reproject;
        if (row.age > 0) {
          // The flight to the pose: a full cast 2 x age pictures back along the view, then reprojected
          // picture by picture up to the one before the pose.
          reproject.maxAge = int(row.age);
          reproject.refreshPeriod = int(row.age);
          const int steps = 2 * int(row.age);
          const glm::dvec3 ahead = glm::normalize(camera.forward);
          for (int k = steps; k >= 1; --k) {
            Camera before = camera;
            before.position -= ahead * (o->flightStepMm * k);
            ReprojectionStats rs;
            renderReprojected(renderer, before, s, reproject, approach, picture, rs);
          }
        }
        for (int r = 0; r < o->repeat; ++r) {
          if (row.age > 0) {
            ReprojectionHistory history = approach;
            ReprojectionStats rs;
            renderReprojected(renderer, camera, s, reproject, history, picture, rs);
            best = std::min(best, rs.ms);
            rays = double(rs.cast.raysCast);
            share = rs.reusedShare();
          } else if (row.threshold > 0) {
            RefineSettings refine;
            refine.colourThreshold = int(std::lround(row.threshold));
            RefinedFrameStats rs;
            renderRefined(renderer, camera, s, refine, picture, rs);
            best = std::min(best, rs.ms);
            rays = double(rs.raysCast());
            share = rs.tilesTotal ? double(rs.tilesRefined) / rs.tilesTotal : 0;
          } else {
            renderer.render(camera, s, picture, stats);
            best = std::min(best, stats.ms);
            rays = double(stats.raysCast);
          }
        }
        const Image shown = s.width < w ? ui::asShownInView(picture, w, h, true, w, h)
                                        : ui::asShownInView(picture, w, h, false);
        row.psnr.push_back(std::min(99.0, compareImages(shown, reference).psnrDb));
        row.ms.push_back(best);
        row.rays.push_back(rays);
        row.refinedShare.push_back(share);
      }
    }
    nlohmann::json out = nlohmann::json::array();
    std::cout << "flight settings on " << poses.size() << " poses of " << o->poses << " (" << o->threads
              << " threads, min of " << o->repeat << " runs; medians over the poses)\n"
              << "scale  refine  reuse  PSNR dB (min)   render ms   rays      refined tiles / reused pixels\n"
              << std::fixed;
    for (const Row& row : rows) {
      const double minPsnr = *std::min_element(row.psnr.begin(), row.psnr.end());
      std::cout << std::setprecision(3) << std::setw(5) << row.scale << "  " << std::setw(6)
                << std::setprecision(0) << row.threshold << "  " << std::setw(5) << row.age << "  "
                << std::setprecision(2) << std::setw(6) << median(row.psnr) << " (" << minPsnr << ")  "
                << std::setw(9) << median(row.ms) << "  " << std::setprecision(0) << std::setw(8)
                << median(row.rays) << "  " << std::setprecision(2) << std::setw(5)
                << 100.0 * median(row.refinedShare) << " %\n";
      out.push_back({{"scale", row.scale},
                     {"refine_threshold", row.threshold},
                     {"reuse_max_age", row.age},
                     {"psnr_db_median", median(row.psnr)},
                     {"psnr_db_min", minPsnr},
                     {"render_ms_median", median(row.ms)},
                     {"rays_median", median(row.rays)},
                     {row.age > 0 ? "reused_pixel_share_median" : "refined_tile_share_median",
                      median(row.refinedShare)}});
    }
    if (!o->jsonPath.empty()) {
      std::ofstream f(o->jsonPath);
      f << out.dump(2) << "\n";
      if (!f) throw std::runtime_error(o->jsonPath + ": cannot write");
    }
  });
}

}  // namespace corridor::app
