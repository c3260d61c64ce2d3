// corridor pair SUPINE PRONE [--json FILE] [--landmarks-only] [--no-cleansing]
// Two scans of one patient (supine and prone): both opened by the one scene opener (cleansed when
// tagging is detected), both given their whole-colon path, the paths put in correspondence
// (io/lumen/path_correspondence.h); with a phantom truth beside both volumes, each polyp and landmark
// carried to the other scan and scored. docs/reading/supine_prone.md.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <glm/geometric.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/commands.h"
#include "io/durable_file.h"
#include "io/lumen/path_correspondence.h"
#include "io/median.h"
#include "io/scene/flight_path.h"
#include "io/scene/phantom_truth.h"
#include "io/scene/scene_source.h"

namespace corridor::app {
namespace {

using nlohmann::json;

json vec(const glm::dvec3& p) {
  return json::array({std::round(p.x * 100) / 100, std::round(p.y * 100) / 100, std::round(p.z * 100) / 100});
}

// One scan of the pair: the opened scene and its whole-colon path, or why there is none.
struct PairScan {
  std::string label, path;
  Scene scene;
  std::optional<ColonPath> colon;
  std::string noPath;  // why there is no whole-colon path (empty when there is one)
};

PairScan openPairScan(const std::string& label, const std::string& path, bool cleansing) {
  PairScan s;
  s.label = label;
  s.path = path;
  SceneRequest request;
  request.volumePath = path;
  request.cleansing = cleansing;
  request.findPath = false;  // the whole-colon path is found below, untrimmed, and may be missing
  s.scene = openScene(request);
  for (const std::string& note : s.scene.report.notes)
    std::cerr << "corridor: note: " << path << ": " << note << "\n";
  if (s.scene.cleansed)
    std::cerr << "corridor: " << label << ": " << cleansingSummary(s.scene.cleansing) << "\n";
  try {
    FlightPathOptions options;
    options.frame = patientAxesOf(s.scene.report.patientFrame);
    FlightPath flight = findFlightPath(*s.scene.volume, s.scene.gas, options);
    if (flight.colon)
      s.colon = std::move(flight.colon);
    else
      s.noPath = "no gas segment looks like colon (" + flight.rule + ")";
  } catch (const SearchCancelled&) {
    throw;
  } catch (const std::runtime_error& e) {
    s.noPath = e.what();
  }
  if (s.colon)
    std::cerr << "corridor: " << label << ": whole-colon path " << std::fixed << std::setprecision(0)
              << s.colon->lengthMm << " mm over " << s.colon->segments.size() << " segments\n";
  return s;
}

// NAME.truth.json beside a volume file (`corridor phantom colon --tagged-fluid` writes it); null when
// absent or unreadable (said in a note).
std::optional<json> truthBeside(const std::string& volumePath) {
  std::ifstream in(truthPathBeside(volumePath));
  if (!in) return std::nullopt;
  try {
    json j = json::parse(in);
    j.at("polyps");
    j.at("landmarks");
    return j;
  } catch (const json::exception& e) {
    std::cerr << "corridor: note: " << truthPathBeside(volumePath) << ": not read (" << e.what() << ")\n";
    return std::nullopt;
  }
}

glm::dvec3 point3(const json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

const char* truthLandmarkKey(ColonLandmark::Kind kind) {
  switch (kind) {
    case ColonLandmark::Kind::Rectum:
      return "rectum";
    case ColonLandmark::Kind::SplenicFlexure:
      return "splenic_flexure";
    case ColonLandmark::Kind::HepaticFlexure:
      return "hepatic_flexure";
    case ColonLandmark::Kind::Cecum:
      return "caecum";
  }
  return "rectum";
}

const ColonLandmark* findLandmark(const ColonPath& path, ColonLandmark::Kind kind) {
  for (const ColonLandmark& l : path.landmarks)
    if (l.kind == kind) return &l;
  return nullptr;
}

// The error of a carried point against its truth in the target scan: in all, along the target
// path's direction at the truth, and across it.
json scoreCarry(const CarriedPoint& carried, const glm::dvec3& truth, const std::vector<glm::dvec3>& target,
                const std::vector<PathGap>& targetGaps) {
  const glm::dvec3 error = carried.positionMm - truth;
  const double along = glm::dot(error, directionAtArc(target, placeOnPath(target, truth, targetGaps).arcMm));
  const double across = std::sqrt(std::max(0.0, glm::dot(error, error) - along * along));
  return {{"predicted", vec(carried.positionMm)},
          {"truth", vec(truth)},
          {"error_mm", glm::length(error)},
          {"along_mm", along},
          {"across_mm", across}};
}

// Are the two scans one patient's pair? Empty when nothing speaks against it; else why not.
std::string incompatibility(const PairScan& a, const PairScan& b) {
  const LoadReport &ra = a.scene.report, &rb = b.scene.report;
  if (!ra.studyUid.empty() && !rb.studyUid.empty() && ra.studyUid != rb.studyUid)
    return "the scans are of different studies (StudyInstanceUID " + ra.studyUid + " and " + rb.studyUid +
           ")";
  const Volume &va = *a.scene.volume, &vb = *b.scene.volume;
  const glm::dvec3 ea = glm::dvec3(va.dims) * va.spacing, eb = glm::dvec3(vb.dims) * vb.spacing;
  for (int axis = 0; axis < 3; ++axis) {
    const double ratio = std::max(ea[axis], eb[axis]) / std::max(1e-9, std::min(ea[axis], eb[axis]));
    if (ratio > 1.6) {
      std::ostringstream why;
      why << std::fixed << std::setprecision(0) << "the scans' extents differ too much for one patient ("
          << ea.x << " x " << ea.y << " x " << ea.z << " mm and " << eb.x << " x " << eb.y << " x " << eb.z
          << " mm)";
      return why.str();
    }
  }
  return "";
}

json pathJson(const PairScan& s) {
  json j{{"file", s.path}, {"position", s.scene.report.patientPosition}};
  if (!s.colon) {
    j["path"] = nullptr;
    j["no_path"] = s.noPath;
    return j;
  }
  json marks = json::array();
  for (const ColonLandmark& l : s.colon->landmarks)
    marks.push_back({{"name", landmarkName(l.kind)}, {"arc_mm", l.arcMm}, {"position", vec(l.positionMm)}});
  json gaps = json::array();
  for (const PathGap& g : s.colon->gaps) gaps.push_back({{"from_mm", g.fromMm}, {"to_mm", g.toMm}});
  json every10 = json::array();
  for (double arc = 0; arc <= s.colon->lengthMm; arc += 10.0)
    every10.push_back(vec(pointAtArc(s.colon->points, arc)));
  j["path"] = {{"length_mm", s.colon->lengthMm},
               {"points_every_10mm", every10},
               {"segments", s.colon->segments.size()},
               {"gaps", gaps},
               {"landmarks", marks}};
  if (s.scene.cleansed) j["cleansed_ml"] = s.scene.cleansing.cleansedMl;
  return j;
}

}  // namespace

void addPairCommand(CLI::App& app) {
  struct Options {
    std::string supine, prone, json;
    bool landmarksOnly = false, noCleansing = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "pair",
      "Put a supine and a prone scan of one patient in correspondence along the colon; with phantom "
      "truths beside both, score each polyp's predicted place in the other scan");
  cmd->add_option("supine", o->supine, "The supine scan (a DICOM directory or volume file)")->required();
  cmd->add_option("prone", o->prone, "The prone scan")->required();
  cmd->add_option("--json", o->json, "Write the result as JSON to this file");
  cmd->add_flag("--landmarks-only", o->landmarksOnly,
                "The landmark-stretched map alone, without its refinement by the paths' shape");
  cmd->add_flag("--no-cleansing", o->noCleansing, "Do not subtract tagged fluid even when it is detected");
  cmd->callback([o] {
    PairScan scans[2] = {openPairScan("supine", o->supine, !o->noCleansing),
                         openPairScan("prone", o->prone, !o->noCleansing)};
    PairScan &sup = scans[0], &pro = scans[1];
    for (const PairScan& s : scans)
      if (!s.colon)
        std::cerr << "corridor: note: " << s.path << ": no whole-colon path (" << s.noPath << ")\n";
    if (!sup.colon && !pro.colon)
      throw std::runtime_error(o->supine + ", " + o->prone + ": no whole-colon path in either scan");
    json j;
    j["supine"] = pathJson(sup);
    j["prone"] = pathJson(pro);
    std::string unlinked;
    if (const std::string why = incompatibility(sup, pro); !why.empty()) {
      std::cerr << "corridor: note: not linked: " << why << "; each scan is reported alone\n";
      unlinked = why;
    } else if (!sup.colon || !pro.colon) {
      const PairScan& alone = sup.colon ? sup : pro;
      std::cerr << "corridor: note: not linked: only the " << alone.label
                << " scan has a whole-colon path; it is "
                << "reported alone\n";
      unlinked = "only the " + alone.label + " scan has a whole-colon path";
    }
    j["linked"] = unlinked.empty();
    if (!unlinked.empty()) j["unlinked_because"] = unlinked;
    std::cout << "supine: "
              << (sup.colon ? std::to_string(int(std::lround(sup.colon->lengthMm))) + " mm" : "no path")
              << ", prone: "
              << (pro.colon ? std::to_string(int(std::lround(pro.colon->lengthMm))) + " mm" : "no path")
              << "\n";
    if (unlinked.empty()) {
      PathCorrespondenceOptions options;
      options.refineByShape = !o->landmarksOnly;
      options.frameA = patientAxesOf(sup.scene.report.patientFrame);
      options.frameB = patientAxesOf(pro.scene.report.patientFrame);
      options.gapsA = sup.colon->gaps;
      options.gapsB = pro.colon->gaps;
      // Both paths smoothed (a centerline wanders near a segment's end and between folds; the colon's
      // axis does not), then put in correspondence; findings are placed on and carried between these.
      const std::vector<glm::dvec3> a = smoothedPath(sup.colon->points, sup.colon->gaps, kPairSmoothingMm),
                                    b = smoothedPath(pro.colon->points, pro.colon->gaps, kPairSmoothingMm);
      const PathCorrespondence c =
          correspondPaths(a, landmarksPlacedOn(a, sup.colon->landmarks, sup.colon->gaps), b,
                          landmarksPlacedOn(b, pro.colon->landmarks, pro.colon->gaps), options);
      j["method"] = c.method;
      json knots = json::array();
      for (size_t k = 0; k < c.knotsA.size(); ++k) knots.push_back({c.knotsA[k], c.knotsB[k]});
      j["map_knots_mm"] = knots;  // (supine arc, prone arc), the map is linear between them
      // The four landmarks of a whole-colon path, matched when both paths have them in order.
      int matched = 0;
      json marks = json::array();
      for (const ColonLandmark::Kind kind :
           {ColonLandmark::Kind::Rectum, ColonLandmark::Kind::SplenicFlexure,
            ColonLandmark::Kind::HepaticFlexure, ColonLandmark::Kind::Cecum}) {
        const bool in = std::find(c.unmatched.begin(), c.unmatched.end(), kind) == c.unmatched.end() &&
                        std::any_of(c.landmarks.begin(), c.landmarks.end(),
                                    [&](const LandmarkMatch& m) { return m.kind == kind; });
        matched += in ? 1 : 0;
        json m{{"name", landmarkName(kind)}, {"matched", in}};
        for (const LandmarkMatch& lm : c.landmarks)
          if (lm.kind == kind) m["supine_arc_mm"] = lm.arcA, m["prone_arc_mm"] = lm.arcB;
        marks.push_back(m);
      }
      j["landmarks_matched"] = matched;
      j["landmarks_total"] = 4;
      std::cout << "correspondence: " << c.method << "; landmarks matched " << matched << " of 4\n";
      const std::optional<json> truthA = truthBeside(o->supine), truthB = truthBeside(o->prone);
      if (truthA && truthB) {
        // Landmarks: each found landmark against the truth in its own scan, and the truth's landmark
        // carried from one scan to the other against the truth there.
        std::vector<double> landmarkErrors;
        for (json& m : marks) {
          ColonLandmark::Kind kind = ColonLandmark::Kind::Rectum;
          for (const ColonLandmark::Kind k :
               {ColonLandmark::Kind::Rectum, ColonLandmark::Kind::SplenicFlexure,
                ColonLandmark::Kind::HepaticFlexure, ColonLandmark::Kind::Cecum})
            if (m["name"] == landmarkName(k)) kind = k;
          const glm::dvec3 ta = point3(truthA->at("landmarks").at(truthLandmarkKey(kind)).at("point"));
          const glm::dvec3 tb = point3(truthB->at("landmarks").at(truthLandmarkKey(kind)).at("point"));
          if (const ColonLandmark* la = findLandmark(*sup.colon, kind))
            m["supine_found_error_mm"] = glm::length(la->positionMm - ta);
          if (const ColonLandmark* lb = findLandmark(*pro.colon, kind))
            m["prone_found_error_mm"] = glm::length(lb->positionMm - tb);
          const CarriedPoint ab = carryPoint(c, a, b, ta, true), ba = carryPoint(c, a, b, tb, false);
          m["supine_to_prone_error_mm"] = glm::length(ab.positionMm - tb);
          m["prone_to_supine_error_mm"] = glm::length(ba.positionMm - ta);
          landmarkErrors.push_back(
              std::max(glm::length(ab.positionMm - tb), glm::length(ba.positionMm - ta)));
        }
        const json &pa = truthA->at("polyps"), &pb = truthB->at("polyps");
        json polyps = json::array();
        std::vector<double> errors;
        if (pa.size() != pb.size())
          std::cerr << "corridor: note: the truths list " << pa.size() << " and " << pb.size()
                    << " polyps; the first of each are paired by order\n";
        for (size_t i = 0; i < std::min(pa.size(), pb.size()); ++i) {
          const glm::dvec3 ta = point3(pa[i].at("centre")), tb = point3(pb[i].at("centre"));
          const CarriedPoint ab = carryPoint(c, a, b, ta, true), ba = carryPoint(c, a, b, tb, false);
          json p{{"id", i},
                 {"diameter_mm", pa[i].value("diameter_mm", 0.0)},
                 {"submerged_supine", pa[i].value("submerged", false)},
                 {"submerged_prone", pb[i].value("submerged", false)},
                 {"supine_to_prone", scoreCarry(ab, tb, b, pro.colon->gaps)},
                 {"prone_to_supine", scoreCarry(ba, ta, a, sup.colon->gaps)}};
          const double e1 = p["supine_to_prone"]["error_mm"], e2 = p["prone_to_supine"]["error_mm"];
          p["error_mm"] = std::max(e1, e2);
          errors.push_back(e1);
          errors.push_back(e2);
          polyps.push_back(p);
          std::cout << "polyp " << i << " (" << std::lround(pa[i].value("diameter_mm", 0.0)) << " mm"
                    << (pa[i].value("submerged", false) ? ", submerged supine" : "")
                    << (pb[i].value("submerged", false) ? ", submerged prone" : "") << "): " << std::fixed
                    << std::setprecision(1) << e1 << " mm supine->prone, " << e2 << " mm prone->supine\n"
                    << std::defaultfloat;
        }
        j["polyps"] = polyps;
        j["median_error_mm"] = median(errors);
        j["max_error_mm"] = errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end());
        j["landmark_max_error_mm"] =
            landmarkErrors.empty() ? 0.0 : *std::max_element(landmarkErrors.begin(), landmarkErrors.end());
        std::cout << std::fixed << std::setprecision(1) << "polyps: median error "
                  << double(j["median_error_mm"]) << " mm, max " << double(j["max_error_mm"]) << " mm over "
                  << errors.size() << " predictions; landmarks carried: max "
                  << double(j["landmark_max_error_mm"]) << " mm\n";
      } else {
        std::cout << "no phantom truth beside both scans: nothing to score\n";
      }
      j["landmarks"] = marks;
    }
    if (!o->json.empty()) writeFileDurably(o->json, j.dump(2) + "\n");
  });
}

}  // namespace corridor::app
