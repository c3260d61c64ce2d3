#include "ui/reading/findings_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "io/durable_file.h"
#include "io/png_image.h"
#include "renderer/camera.h"
#include "renderer/renderer.h"
#include "ui/reading/slice_overlay.h"
#include "ui/reading/slice_view.h"

namespace corridor::reading {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr Rgba kFindingColour{255, 60, 60, 255};
constexpr double kMaxOffPathMm = 50.0;  // farther from the whole-colon path: segment undetermined
constexpr Rgba kOutlineColour{0, 0, 0, 255};

// A ring of `radius` pixels, drawn twice (a dark outline inside and outside, then the colour) so it
// reads on the bright wall and on dark gas alike.
void drawRing(Image& image, const glm::dvec2& centre, double radius, const Rgba& colour) {
  const int chords = 72;
  for (double r : {radius - 1.5, radius + 1.5, radius - 0.5, radius, radius + 0.5})
    for (int k = 0; k < chords; ++k) {
      const double a0 = 2 * M_PI * k / chords, a1 = 2 * M_PI * (k + 1) / chords;
      const bool outline = r == radius - 1.5 || r == radius + 1.5;
      drawLine(image, centre + r * glm::dvec2(std::cos(a0), std::sin(a0)),
               centre + r * glm::dvec2(std::cos(a1), std::sin(a1)), outline ? kOutlineColour : colour);
    }
}

// The 3-D key image: the finding's camera, square, the finding ringed where it projects.
Image renderView(const Finding& f, const ReportOptions& o, Renderer& renderer, bool& inView) {
  RenderSettings settings;
  settings.mode = o.mode;
  settings.width = settings.height = o.imageSize;
  settings.threads = o.threads;
  Image image;
  FrameStats stats;
  renderer.render(f.camera, settings, image, stats);
  const CameraFrame frame(f.camera, o.imageSize, o.imageSize);
  glm::dvec2 pixel;
  inView = frame.project(f.positionMm, pixel) && pixel.x >= 0 && pixel.y >= 0 && pixel.x <= o.imageSize &&
           pixel.y <= o.imageSize;
  if (inView) {
    const double depth = glm::dot(f.positionMm - frame.eye, frame.forward);
    const double mmPerPixel = std::max(frame.pixelSizeMmAt(std::max(depth, 1.0)), 1e-6);
    const double size = f.reportedSizeMm() > 0 ? f.reportedSizeMm() : 6.0;
    drawRing(image, pixel, std::clamp(0.75 * size / mmPerPixel, 10.0, 0.4 * o.imageSize), kFindingColour);
  }
  return image;
}

// The 2-D key image: the axial slice through the finding, sliceFieldMm square around it, the
// finding ringed, with the patient letters.
Image renderAxialSlice(const Finding& f, const ReportScan& scan, const ReportOptions& o,
                       const WindowLevel& window) {
  SliceGeometry g = SliceGeometry::through(*scan.volume, SliceAxis::Axial, f.positionMm, scan.frame);
  const double half = 0.5 * o.sliceFieldMm;
  for (int axis : {g.rightAxis, g.downAxis}) {
    g.worldMin[axis] = f.positionMm[axis] - half;
    g.worldMax[axis] = f.positionMm[axis] + half;
  }
  g.pixelMm = o.sliceFieldMm / double(o.imageSize - 1);
  g.width = g.height = o.imageSize;
  Image image = renderSlice(*scan.volume, g, window);
  const double size = f.reportedSizeMm() > 0 ? f.reportedSizeMm() : 6.0;
  drawRing(image, g.toPixel(f.positionMm), std::max(8.0, 0.5 * size / g.pixelMm + 6.0), kFindingColour);
  drawOrientationLabels(image, g.labels(), 2);
  return image;
}

std::string html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string mmText(double mm, int decimals = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << mm << " mm";
  return s.str();
}

json vec3(const glm::dvec3& v) {
  return json::array({v.x, v.y, v.z});
}

json cameraJson(const Camera& c) {
  return {{"position_mm", vec3(c.position)}, {"forward", vec3(c.forward)}, {"up", vec3(c.up)}};
}

std::string absolutePath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Table cells: a '|' or a line break would end the cell or the row.
std::string markdownCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string sizeText(double sizeMm) {
  if (sizeMm <= 0) return "not measured";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << sizeMm << " mm";
  return s.str();
}

}  // namespace

std::string categoryMeaning(const std::string& c) {
  if (c == "C0") return "C0: inadequate study or awaiting comparison with prior studies";
  if (c == "C1") return "C1: normal colon or benign lesion; continue routine screening";
  if (c == "C2") return "C2: intermediate polyp (6-9 mm, fewer than three) or indeterminate finding";
  if (c == "C3") return "C3: polyp, possibly advanced adenoma (10 mm or more, or three or more of 6-9 mm)";
  if (c == "C4") return "C4: colonic mass, likely malignant";
  if (c == "E0") return "E0: limited examination";
  if (c == "E1") return "E1: normal examination or anatomic variant";
  if (c == "E2") return "E2: clinically unimportant finding";
  if (c == "E3") return "E3: likely unimportant finding, incompletely characterised";
  if (c == "E4") return "E4: potentially important finding";
  return "not assessed";
}

FindingsReport buildFindingsReport(const ReadingSession& session, const ReportScan& scan,
                                   const ReportOptions& o) {
  if (!scan.volume) throw std::runtime_error("findings report: no scan volume");
  FindingsReport r;
  r.session = session;
  r.scanName = scan.name;
  r.seriesUid = scan.seriesUid.empty() ? session.seriesUid : scan.seriesUid;
  r.patientFrame = toString(scan.frame);
  r.patientPosition = scan.patientPosition.empty() ? "unknown" : scan.patientPosition;
  r.study = scan.identity;
  r.study.colonic = session.study.colonic;
  r.study.extracolonic = session.study.extracolonic;
  r.colon = scan.colon;
  r.colonNote = scan.colonNote;
  r.dims = scan.volume->dims;
  r.spacingMm = scan.volume->spacing;
  r.sliceFieldMm = o.sliceFieldMm;
  Renderer renderer;
  renderer.setVolume(scan.volume);
  renderer.setTransferFunction(scan.transfer);
  std::vector<ColonSegmentSpan> spans;
  if (scan.colon) spans = colonSegmentSpans(scan.colon->landmarks, scan.colon->lengthMm);
  std::vector<Finding> located;
  for (const Finding& f : session.findings) {
    ReportedFinding out;
    out.finding = f;
    if (scan.colon && scan.colon->points.size() >= 2) {
      const PathProjection at = projectOntoPath(scan.colon->points, f.positionMm);
      out.offPathMm = at.offPathMm;
      // A finding on the wall lies about a lumen radius from the path; one much farther is not on
      // this colon's path (another loop, a point outside the colon): no segment or distance is given.
      const bool near = at.offPathMm <= kMaxOffPathMm;
      out.finding.segment =
          colonSegmentName(near ? segmentAtArc(spans, at.arcMm) : ColonSegment::Undetermined);
      out.finding.distanceFromRectumMm = near ? at.arcMm : -1.0;
    }
    if (isColonicCategory(f.cRads)) {
      out.category = f.cRads, out.categorySource = "reader";
    } else {
      out.category = suggestedCategory(f);
      out.categorySource = out.category.empty() ? "" : "size";
    }
    out.view3d = renderView(f, o, renderer, out.inView);
    out.slice2d = renderAxialSlice(f, scan, o, session.view.window);
    located.push_back(out.finding);
    r.findings.push_back(std::move(out));
  }
  if (isColonicCategory(session.study.colonic)) {
    r.colonic = session.study.colonic, r.colonicSource = "reader";
  } else {
    r.colonic = suggestedColonicCategory(located), r.colonicSource = "findings";
  }
  r.study.colonic = r.colonic;
  return r;
}

ReportScan reportScanOf(std::shared_ptr<const Volume> volume, const TransferFunction& transfer,
                        const LoadReport& report, const std::string& name) {
  ReportScan scan;
  scan.volume = std::move(volume);
  scan.transfer = transfer;
  scan.frame = report.patientFrame;
  scan.patientPosition = report.patientPosition;
  scan.name = name;
  scan.seriesUid = report.seriesUid;
  scan.identity.modality = report.modality;
  scan.identity.studyUid = report.studyUid;
  scan.identity.studyDate = report.studyDate;
  scan.identity.studyDescription = report.studyDescription;
  scan.identity.seriesNumber = report.seriesNumber;
  scan.identity.seriesDescription = report.seriesDescription;
  if (!scan.volume) return scan;
  ColonPathOptions options;
  options.frame = report.patientFrame == PatientFrame::RAS ? PatientAxes::ras() : PatientAxes::lps();
  try {
    scan.colon = findColonPath(*scan.volume, options);
  } catch (const std::runtime_error& e) {
    scan.colonNote = e.what();
  }
  return scan;
}

FindingsReport writeReportOfSession(const ReadingSession& session, const ReportScan& scan,
                                    const std::string& htmlPath, const std::string& jsonPath,
                                    const ReportOptions& options) {
  FindingsReport report = buildFindingsReport(session, scan, options);
  writeFindingsReport(report, htmlPath, jsonPath);
  return report;
}

std::string findingImagePath(const std::string& htmlPath, int findingId, const char* kind) {
  const fs::path p(htmlPath);
  const std::string name = p.stem().string() + "-finding-" + std::to_string(findingId) + "-" + kind + ".png";
  return (p.parent_path() / name).string();
}

std::string findingsReportJson(const FindingsReport& r, const std::string& htmlPath) {
  json findings = json::array();
  for (const ReportedFinding& rf : r.findings) {
    const Finding& f = rf.finding;
    findings.push_back(
        {{"id", f.id},
         {"position_mm", vec3(f.positionMm)},
         {"voxel", json::array({f.voxel.x, f.voxel.y, f.voxel.z})},
         {"segment", f.segment.empty() ? json() : json(f.segment)},
         {"distance_from_rectum_mm", f.distanceFromRectumMm >= 0 ? json(f.distanceFromRectumMm) : json()},
         {"off_path_mm", rf.offPathMm >= 0 ? json(rf.offPathMm) : json()},
         {"size_mm", f.reportedSizeMm() > 0 ? json(f.reportedSizeMm()) : json()},
         {"size_2d_mm", f.diameter2dMm > 0 ? json(f.diameter2dMm) : json()},
         {"size_3d_mm", f.sizeMm > 0 ? json(f.sizeMm) : json()},
         {"morphology", morphologyName(f.morphology)},
         {"c_rads", rf.category.empty() ? json() : json(rf.category)},
         {"c_rads_source", rf.categorySource.empty() ? json() : json(rf.categorySource)},
         {"note", f.note},
         {"in_view", rf.inView},
         {"camera", cameraJson(f.camera)},
         {"images",
          {{"view_3d", absolutePath(findingImagePath(htmlPath, f.id, "3d"))},
           {"slice_2d", absolutePath(findingImagePath(htmlPath, f.id, "2d"))}}}});
  }
  json bookmarks = json::array();
  for (const Bookmark& b : r.session.bookmarks)
    bookmarks.push_back({{"name", b.name}, {"camera", cameraJson(b.camera)}});
  json colon;
  if (r.colon) {
    json landmarks = json::array();
    for (const ColonLandmark& l : r.colon->landmarks)
      landmarks.push_back(
          {{"name", landmarkName(l.kind)}, {"arc_mm", l.arcMm}, {"position_mm", vec3(l.positionMm)}});
    json segments = json::array();
    for (const ColonSegmentSpan& s : colonSegmentSpans(r.colon->landmarks, r.colon->lengthMm))
      segments.push_back(
          {{"segment", colonSegmentName(s.segment)}, {"from_mm", s.fromMm}, {"to_mm", s.toMm}});
    colon = {{"length_mm", r.colon->lengthMm},
             {"gaps_mm", r.colon->gapsMm()},
             {"landmarks", landmarks},
             {"segments", segments}};
  } else {
    colon = {{"note", r.colonNote}};
  }
  const json study = {{"scan", r.scanName},
                      {"series_uid", r.seriesUid},
                      {"modality", r.study.modality},
                      {"study_uid", r.study.studyUid},
                      {"study_date", r.study.studyDate},
                      {"study_description", r.study.studyDescription},
                      {"series_number", r.study.seriesNumber},
                      {"series_description", r.study.seriesDescription},
                      {"patient_frame", r.patientFrame},
                      {"patient_position", r.patientPosition},
                      {"dims", json::array({r.dims.x, r.dims.y, r.dims.z})},
                      {"spacing_mm", vec3(r.spacingMm)},
                      {"c_rads", r.colonic},
                      {"c_rads_source", r.colonicSource},
                      {"c_rads_meaning", categoryMeaning(r.colonic)},
                      {"e_rads", r.study.extracolonic.empty() ? json() : json(r.study.extracolonic)},
                      {"colon_path", colon}};
  const json out = {{"format", "corridor-findings-report"},
                    {"version", 1},
                    {"html", absolutePath(htmlPath)},
                    {"study", study},
                    {"findings", findings},
                    {"bookmarks", bookmarks}};
  return out.dump(2) + "\n";
}

std::string findingsReportHtml(const FindingsReport& r, const std::string& htmlPath) {
  std::ostringstream h;
  auto row = [&](const std::string& name, const std::string& value) {
    if (!value.empty()) h << "<tr><th>" << html(name) << "</th><td>" << html(value) << "</td></tr>\n";
  };
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>CT colonography report: " << html(r.scanName) << "</title>\n<style>\n"
    << "body{font-family:'DejaVu Sans',Arial,sans-serif;font-size:11pt;color:#111;margin:2em "
       "auto;max-width:60em;}\n"
    << "h1{font-size:16pt;margin:0 0 .3em}h2{font-size:13pt;margin:1.2em 0 .4em;border-bottom:1px solid "
       "#999}\n"
    << "table{border-collapse:collapse;margin:.3em 0}th,td{border:1px solid #bbb;padding:.2em "
       ".5em;text-align:left;"
       "vertical-align:top}\n"
    << "table.identity th{background:#eee;font-weight:normal;width:12em}\n"
    << ".category{font-size:13pt;font-weight:bold}.figures{display:flex;gap:1em;flex-wrap:wrap}\n"
    << "figure{margin:0}figure img{width:9cm;height:9cm;border:1px solid #444;image-rendering:auto}\n"
    << "figcaption{font-size:9pt;color:#333;max-width:9cm}.finding{margin-bottom:1em}\n"
    << ".sign{margin-top:2em}.sign span{display:inline-block;width:18em;border-bottom:1px solid #000;"
       "height:1.5em}\n.muted{color:#555;font-size:9pt}\n"
    << "@page{size:A4;margin:15mm}\n"
    << "@media print{body{margin:0;max-width:none;font-size:10pt}.finding{break-inside:avoid;"
       "page-break-inside:avoid}h2{break-after:avoid}figure img{width:7.5cm;height:7.5cm}"
       "a{color:inherit;text-decoration:none}}\n"
    << "</style>\n</head>\n<body>\n";
  h << "<h1>CT colonography report</h1>\n";
  h << "<h2>Study</h2>\n<table class=\"identity\">\n";
  row("Scan", r.scanName);
  row("Modality", r.study.modality);
  row("Study", r.study.studyDescription);
  row("Study date", r.study.studyDate);
  row("Study UID", r.study.studyUid);
  row("Series",
      r.study.seriesNumber + (r.study.seriesDescription.empty() ? "" : " " + r.study.seriesDescription));
  row("Series UID", r.seriesUid);
  row("Patient position", r.patientPosition);
  std::ostringstream grid;
  grid << r.dims.x << " x " << r.dims.y << " x " << r.dims.z << " voxels of " << std::setprecision(3)
       << r.spacingMm.x << " x " << r.spacingMm.y << " x " << r.spacingMm.z << " mm";
  row("Volume", grid.str());
  row("Coordinates", "world mm in the scan's " + r.patientFrame + " frame (+x towards the patient's " +
                         (r.patientFrame == "RAS" ? "right, +y anterior" : "left, +y posterior") +
                         ", +z superior)");
  h << "</table>\n";

  h << "<h2>Assessment</h2>\n<p class=\"category\">Colonic: " << html(categoryMeaning(r.colonic)) << "</p>\n";
  if (r.colonicSource != "reader")
    h << "<p class=\"muted\">Suggested from the findings' sizes and morphology (C-RADS); the reader has not "
         "set "
         "it.</p>\n";
  h << "<p class=\"category\">Extracolonic: " << html(categoryMeaning(r.study.extracolonic)) << "</p>\n";

  h << "<h2>Colon path</h2>\n";
  if (r.colon) {
    h << "<p>Whole-colon path from the rectum to the cecum: " << html(mmText(r.colon->lengthMm, 0));
    if (!r.colon->gaps.empty())
      h << ", of which " << html(mmText(r.colon->gapsMm(), 0)) << " crossed in " << r.colon->gaps.size()
        << " collapsed or fluid-filled gap" << (r.colon->gaps.size() > 1 ? "s" : "");
    h << ". Landmarks:";
    for (const ColonLandmark& l : r.colon->landmarks)
      h << " " << html(landmarkName(l.kind)) << " " << html(mmText(l.arcMm, 0)) << ";";
    h << " distances are along this path from its rectal end.</p>\n";
  } else {
    h << "<p>No whole-colon path: " << html(r.colonNote) << ". Segments and distances are not given.</p>\n";
  }

  h << "<h2>Findings</h2>\n";
  if (r.findings.empty()) {
    h << "<p>No findings.</p>\n";
  } else {
    h << "<table>\n<tr><th>#</th><th>Segment</th><th>From rectum</th><th>Size</th><th>Morphology</th>"
         "<th>C-RADS</th><th>Note</th></tr>\n";
    for (const ReportedFinding& rf : r.findings) {
      const Finding& f = rf.finding;
      h << "<tr><td><a href=\"#finding-" << f.id << "\">" << f.id << "</a></td><td>"
        << html(f.segment.empty() ? "not known" : f.segment) << "</td><td>"
        << (f.distanceFromRectumMm >= 0 ? html(mmText(f.distanceFromRectumMm, 0)) : "not known")
        << "</td><td>";
      if (f.diameter2dMm > 0) h << html(mmText(f.diameter2dMm)) << " (2-D)";
      if (f.diameter2dMm > 0 && f.sizeMm > 0) h << "<br>";
      if (f.sizeMm > 0) h << html(mmText(f.sizeMm)) << " (3-D)";
      if (f.reportedSizeMm() <= 0) h << "not measured";
      h << "</td><td>" << html(morphologyName(f.morphology)) << "</td><td>"
        << html(rf.category.empty() ? "-" : rf.category) << "</td><td>" << html(f.note) << "</td></tr>\n";
    }
    h << "</table>\n";
    for (const ReportedFinding& rf : r.findings) {
      const Finding& f = rf.finding;
      h << "<div class=\"finding\" id=\"finding-" << f.id << "\">\n<h2>Finding " << f.id;
      if (!f.segment.empty()) h << ": " << html(f.segment);
      if (f.distanceFromRectumMm >= 0)
        h << ", " << html(mmText(f.distanceFromRectumMm, 0)) << " from the rectum";
      h << "</h2>\n<p>" << html(morphologyName(f.morphology)) << ", "
        << html(f.reportedSizeMm() > 0 ? mmText(f.reportedSizeMm()) : std::string("size not measured"))
        << "; C-RADS " << html(rf.category.empty() ? "not categorised" : rf.category)
        << (rf.categorySource == "size" ? " (from its size)" : "") << ". Position " << std::fixed
        << std::setprecision(1) << f.positionMm.x << ", " << f.positionMm.y << ", " << f.positionMm.z
        << " mm (" << html(r.patientFrame) << ").";
      if (!f.note.empty()) h << " " << html(f.note);
      h << "</p>\n<div class=\"figures\">\n";
      const std::string view = fs::path(findingImagePath(htmlPath, f.id, "3d")).filename().string();
      const std::string slice = fs::path(findingImagePath(htmlPath, f.id, "2d")).filename().string();
      h << "<figure><img src=\"" << html(view) << "\" alt=\"3-D view of finding " << f.id
        << "\"><figcaption>3-D endoluminal view from the finding's camera; the finding "
        << (rf.inView ? "ringed in red" : "lies outside this view") << ".</figcaption></figure>\n";
      h << "<figure><img src=\"" << html(slice) << "\" alt=\"axial slice through finding " << f.id
        << "\"><figcaption>Axial slice through the finding (" << html(mmText(r.sliceFieldMm, 0))
        << " field, window " << std::setprecision(0) << r.session.view.window.width << "/"
        << r.session.view.window.level
        << " HU); the finding ringed in red.</figcaption></figure>\n</div>\n</div>\n";
    }
  }
  h << "<h2>Bookmarks</h2>\n";
  if (r.session.bookmarks.empty()) {
    h << "<p>None.</p>\n";
  } else {
    h << "<ul>\n";
    for (const Bookmark& b : r.session.bookmarks)
      h << "<li>" << html(b.name) << " (camera at " << std::setprecision(1) << b.camera.position.x << ", "
        << b.camera.position.y << ", " << b.camera.position.z << " mm)</li>\n";
    h << "</ul>\n";
  }
  h << "<div class=\"sign\"><p>Reported by: <span></span></p><p>Date: <span></span></p></div>\n";
  h << "<p class=\"muted\">Made with Corridor from the reading session; sizes measured by the reader, "
       "segments "
       "named from the landmarks of the whole-colon path (docs/reading/findings_report.md).</p>\n";
  h << "</body>\n</html>\n";
  return h.str();
}

void writeFindingsReport(const FindingsReport& r, const std::string& htmlPath, const std::string& jsonPath) {
  std::vector<std::string> created;  // files this report added, removed again when a later write fails
  auto remember = [&](const std::string& path) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(path, ec))) created.push_back(path);
  };
  try {
    for (const ReportedFinding& rf : r.findings) {
      for (const auto& [kind, image] :
           {std::pair<const char*, const Image*>{"3d", &rf.view3d}, {"2d", &rf.slice2d}}) {
        const std::string path = findingImagePath(htmlPath, rf.finding.id, kind);
        remember(path);
        writePng(path, *image);
      }
    }
    // Both texts are staged before either is committed: a refused target leaves neither.
    std::optional<DurableWriter> json;
    if (!jsonPath.empty()) {
      remember(jsonPath);
      json.emplace(jsonPath);
      json->write(findingsReportJson(r, htmlPath));
    }
    remember(htmlPath);
    DurableWriter page(htmlPath);
    page.write(findingsReportHtml(r, htmlPath));
    if (json) json->commit();
    page.commit();
  } catch (...) {
    for (const std::string& path : created) {
      std::error_code ec;
      fs::remove(path, ec);
    }
    throw;
  }
}

std::string findingsMarkdown(const ReadingSession& session, const FindingScreenshot& screenshot) {
  std::ostringstream md;
  md << std::fixed << std::setprecision(1);
  md << "# Findings\n\n";
  md << "Scan: " << (session.scanPath.empty() ? "built-in phantom" : session.scanPath);
  if (!session.seriesUid.empty()) md << " (series " << session.seriesUid << ")";
  md << "\n\n";
  if (!session.patientFrame.empty())
    md << "Positions are world mm in the scan's patient frame, " << session.patientFrame
       << " (+x towards the patient's "
       << (session.patientFrame == "RAS" ? "right, +y anterior" : "left, +y posterior")
       << ", +z superior); patient position "
       << (session.patientPosition.empty() ? "unknown" : session.patientPosition) << ".\n\n";
  if (session.findings.empty()) {
    md << "No findings.\n";
    return md.str();
  }
  md << "| # | position (mm" << (session.patientFrame.empty() ? "" : ", " + session.patientFrame)
     << ") | voxel | size | note |\n|---|---|---|---|---|\n";
  for (const Finding& f : session.findings)
    md << "| " << f.id << " | " << f.positionMm.x << ", " << f.positionMm.y << ", " << f.positionMm.z << " | "
       << f.voxel.x << ", " << f.voxel.y << ", " << f.voxel.z << " | " << sizeText(f.sizeMm) << " | "
       << markdownCell(f.note) << " |\n";
  for (const Finding& f : session.findings) {
    const std::string image = screenshot ? screenshot(f) : std::string();
    if (image.empty()) continue;
    md << "\n## Finding " << f.id << "\n\n![finding " << f.id << "](" << image << ")\n";
  }
  return md.str();
}

std::string findingsCsv(const ReadingSession& session, const FindingScreenshot& screenshot) {
  std::ostringstream csv;
  csv << std::fixed << std::setprecision(2);
  csv << "id,x_mm,y_mm,z_mm,voxel_i,voxel_j,voxel_k,size_mm,note,screenshot\n";
  for (const Finding& f : session.findings)
    csv << f.id << ',' << f.positionMm.x << ',' << f.positionMm.y << ',' << f.positionMm.z << ',' << f.voxel.x
        << ',' << f.voxel.y << ',' << f.voxel.z << ',' << f.sizeMm << ',' << csvField(f.note) << ','
        << csvField(screenshot ? screenshot(f) : std::string()) << '\n';
  return csv.str();
}

void exportFindingsReport(const std::string& path, const ReadingSession& session,
                          const FindingScreenshot& screenshot) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string text;
  if (ext == ".md")
    text = findingsMarkdown(session, screenshot);
  else if (ext == ".csv")
    text = findingsCsv(session, screenshot);
  else
    throw std::runtime_error("report '" + path + "': the name must end in .md or .csv");
  writeFileDurably(path, text);
}

}  // namespace corridor::reading
