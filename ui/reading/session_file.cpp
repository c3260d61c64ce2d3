#include "ui/reading/session_file.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/vector_relational.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "io/lumen/colon_segments.h"
#include "renderer/text_file.h"

namespace corridor::reading {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "corridor-reading-session";

json vec3(const glm::dvec3& v) {
  return json::array({v.x, v.y, v.z});
}
json ivec3(const glm::ivec3& v) {
  return json::array({v.x, v.y, v.z});
}

json cameraJson(const Camera& c) {
  return {{"position", vec3(c.position)},
          {"forward", vec3(c.forward)},
          {"up", vec3(c.up)},
          {"projection", c.projection == Projection::Parallel ? "parallel" : "perspective"},
          {"fov_deg", c.verticalFovDeg},
          {"view_width_mm", c.viewWidthMm}};
}

// Field access that names what is wrong in one line, instead of nlohmann's exception text.
struct Reader {
  const json& at(const json& object, const char* key, const std::string& where) const {
    if (!object.is_object()) throw std::runtime_error(where + " is not an object");
    auto it = object.find(key);
    if (it == object.end()) throw std::runtime_error(where + ": missing \"" + key + "\"");
    return *it;
  }
  double number(const json& object, const char* key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_number()) throw std::runtime_error(where + "." + key + " is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw std::runtime_error(where + "." + key + " is not finite");
    return d;
  }
  std::string text(const json& object, const char* key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_string()) throw std::runtime_error(where + "." + key + " is not a string");
    if (v.get_ref<const std::string&>().size() > SessionLimits::kMaxTextChars)
      throw std::runtime_error(where + "." + key + " is longer than " +
                               std::to_string(SessionLimits::kMaxTextChars) + " characters");
    return v.get<std::string>();
  }
  bool flag(const json& object, const char* key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_boolean()) throw std::runtime_error(where + "." + key + " is not true or false");
    return v.get<bool>();
  }
  const json& array(const json& object, const char* key, const std::string& where, size_t size = 0) const {
    const json& v = at(object, key, where);
    if (!v.is_array() || (size && v.size() != size))
      throw std::runtime_error(where + "." + key + " is not an array" +
                               (size ? " of " + std::to_string(size) : std::string()));
    return v;
  }
  glm::dvec3 vec(const json& object, const char* key, const std::string& where) const {
    const json& v = array(object, key, where, 3);
    glm::dvec3 out;
    for (int a = 0; a < 3; ++a) {
      if (!v[size_t(a)].is_number()) throw std::runtime_error(where + "." + key + " holds a non-number");
      out[a] = v[size_t(a)].get<double>();
      if (!std::isfinite(out[a])) throw std::runtime_error(where + "." + key + " is not finite");
      if (std::abs(out[a]) > SessionLimits::kMaxCoordinateMm)
        throw std::runtime_error(where + "." + key + " is beyond 1e6 mm");
    }
    return out;
  }
  glm::ivec3 ivec(const json& object, const char* key, const std::string& where) const {
    const json& v = array(object, key, where, 3);
    glm::ivec3 out;
    for (int a = 0; a < 3; ++a) {
      if (!v[size_t(a)].is_number_integer())
        throw std::runtime_error(where + "." + key + " holds a non-integer");
      const long long n = v[size_t(a)].is_number_unsigned() && v[size_t(a)].get<uint64_t>() > (1ull << 31)
                              ? (1ll << 31)
                              : v[size_t(a)].get<long long>();
      if (n < -(1ll << 30) || n > (1ll << 30))  // never wrapped into an int
        throw std::runtime_error(where + "." + key + " is out of range");
      out[a] = int(n);
    }
    return out;
  }
  Camera camera(const json& object, const char* key, const std::string& where) const {
    const std::string w = where + "." + key;
    const json& c = at(object, key, where);
    Camera cam;
    cam.position = vec(c, "position", w);
    cam.forward = vec(c, "forward", w);
    cam.up = vec(c, "up", w);
    const std::string projection = text(c, "projection", w);
    if (projection != "perspective" && projection != "parallel")
      throw std::runtime_error(w + ".projection must be perspective or parallel");
    cam.projection = projection == "parallel" ? Projection::Parallel : Projection::Perspective;
    cam.verticalFovDeg = number(c, "fov_deg", w);
    cam.viewWidthMm = number(c, "view_width_mm", w);
    if (!(cam.verticalFovDeg > 0 && cam.verticalFovDeg < 180))
      throw std::runtime_error(w + ".fov_deg outside (0, 180)");
    if (!(cam.viewWidthMm > 0)) throw std::runtime_error(w + ".view_width_mm must be positive");
    return cam;
  }
};

std::string hex64(uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

std::string dimsText(const glm::ivec3& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

std::string vecText(const glm::dvec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "%g, %g, %g", v.x, v.y, v.z);
  return text;
}

// "session file 'PATH': reason" from readTextFile's "PATH: reason".
std::string sessionMessage(const std::string& path, const std::string& what) {
  const std::string prefix = path + ": ";
  std::string reason = what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"cannot open session file", "cannot open it"},
        {"cannot read session file", "cannot read it"},
        {"session file is", "is"},
        {"session file over", "is over"}})
    if (reason.rfind(from, 0) == 0) reason = to + reason.substr(from.size());
  return "session file '" + path + "': " + reason;
}

}  // namespace

Finding& ReadingSession::addFinding(Finding finding) {
  int next = 1;
  for (const Finding& f : findings) next = std::max(next, f.id + 1);
  finding.id = next;
  findings.push_back(std::move(finding));
  return findings.back();
}

std::string sessionToJson(const ReadingSession& s) {
  json findings = json::array();
  for (const Finding& f : s.findings)
    findings.push_back({{"id", f.id},
                        {"position_mm", vec3(f.positionMm)},
                        {"voxel", ivec3(f.voxel)},
                        {"size_mm", f.sizeMm},
                        {"note", f.note},
                        {"camera", cameraJson(f.camera)}});
  json bookmarks = json::array();
  for (const Bookmark& b : s.bookmarks)
    bookmarks.push_back({{"name", b.name}, {"camera", cameraJson(b.camera)}});
  json runs = json::array();
  for (const auto& [first, count] : s.coverage.seenRuns) runs.push_back(json::array({first, count}));
  json points = json::array();
  for (const ControlPoint& p : s.transfer.points)
    points.push_back(json::array({p.hu, p.opacity, p.r, p.g, p.b}));
  json scan = {{"path", s.scanPath}, {"series_uid", s.seriesUid}};
  if (s.identity.known())
    scan["identity"] = {{"dims", ivec3(s.identity.dims)},
                        {"spacing_mm", vec3(s.identity.spacingMm)},
                        {"origin_mm", vec3(s.identity.originMm)},
                        {"voxel_hash", s.identity.voxelHash}};
  json measurement = json::array();
  for (const glm::dvec3& p : s.measurement) measurement.push_back(vec3(p));
  const json j = {{"format", kFormat},
                  {"version", ReadingSession::kVersion},
                  {"scan", scan},
                  {"camera", cameraJson(s.camera)},
                  {"findings", findings},
                  {"bookmarks", bookmarks},
                  {"coverage", {{"cell_dims", ivec3(s.coverage.cellDims)}, {"seen_runs", runs}}},
                  {"transfer_function",
                   {{"name", s.transfer.name},
                    {"file", s.transfer.file},
                    {"shift_hu", s.transfer.shiftHu},
                    {"points", points}}},
                  {"measurement", measurement},
                  {"segment", s.segment.chosen ? json{{"voxel", ivec3(s.segment.voxel)}} : json()},
                  {"view",
                   {{"render_mode", s.view.renderMode},
                    {"shading", s.view.shading},
                    {"render_scale", s.view.renderScale},
                    {"window_width", s.view.window.width},
                    {"window_level", s.view.window.level},
                    {"window_preset", s.view.windowPreset},
                    {"show_slices", s.view.showSlices},
                    {"show_coverage_tint", s.view.showCoverageTint},
                    {"show_panel", s.view.showPanel},
                    {"autopilot_speed_mm_s", s.view.autopilotSpeedMmPerS}}}};
  json displays = json::array();
  for (const SliceDisplay& d : s.view.sliceDisplays)
    displays.push_back({{"flip_horizontal", d.flipHorizontal},
                        {"flip_vertical", d.flipVertical},
                        {"quarter_turns", d.quarterTurns}});
  json out = j;
  // Version 4: each finding's report fields, and the study.
  for (size_t i = 0; i < s.findings.size(); ++i) {
    const Finding& f = s.findings[i];
    json& entry = out["findings"][i];
    entry["morphology"] = morphologyName(f.morphology);
    entry["diameter_2d_mm"] = f.diameter2dMm;
    entry["segment"] = f.segment;
    entry["distance_from_rectum_mm"] = f.distanceFromRectumMm >= 0 ? json(f.distanceFromRectumMm) : json();
    entry["c_rads"] = f.cRads;
  }
  out["study"] = {{"c_rads", s.study.colonic},
                  {"e_rads", s.study.extracolonic},
                  {"modality", s.study.modality},
                  {"study_uid", s.study.studyUid},
                  {"study_date", s.study.studyDate},
                  {"study_description", s.study.studyDescription},
                  {"series_number", s.study.seriesNumber},
                  {"series_description", s.study.seriesDescription}};
  out["scan"]["patient_frame"] = s.patientFrame;
  out["scan"]["patient_position"] = s.patientPosition;
  out["view"]["slice_displays"] = displays;  // axial, coronal, sagittal
  out["view"]["slices"] = {{"centre_mm", s.view.sliceCentreMm ? vec3(*s.view.sliceCentreMm) : json()},
                           {"offsets", s.view.sliceOffsets},
                           {"show_oblique", s.view.showOblique}};
  return out.dump(2) + "\n";
}

ReadingSession sessionFromJson(const std::string& text) {
  json j;
  // Depth is bounded before parsing (a scan of the text that skips strings): a file of nested brackets
  // is refused before it is built. nlohmann's callback parser would check it too, at 12x its time.
  int depth = 0;
  bool inString = false, escaped = false;
  for (char c : text) {
    if (inString) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > SessionLimits::kMaxNesting)
        throw std::runtime_error("JSON nested deeper than " + std::to_string(SessionLimits::kMaxNesting) +
                                 " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::string what = e.what();
    if (what.find("number overflow") != std::string::npos)
      throw std::runtime_error("a number out of range (beyond double) at byte " + std::to_string(e.byte));
    throw std::runtime_error("malformed or truncated JSON at byte " + std::to_string(e.byte));
  } catch (const json::out_of_range& e) {
    // "number overflow parsing '1e400'": the number, without the library's prefix.
    const std::string what = e.what();
    const size_t quote = what.find('\'');
    throw std::runtime_error("a number out of range" +
                             (quote == std::string::npos ? std::string() : " (" + what.substr(quote) + ")"));
  } catch (const json::exception& e) {
    throw std::runtime_error("malformed JSON");
  }
  const Reader r;
  const std::string top = "session";
  if (!j.is_object()) throw std::runtime_error("not a reading session (no JSON object)");
  if (!j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != kFormat)
    throw std::runtime_error(std::string("not a reading session (\"format\" is not \"") + kFormat + "\")");
  const json& version = r.at(j, "version", top);
  if (!version.is_number_integer() || version.get<long long>() < ReadingSession::kOldestReadableVersion ||
      version.get<long long>() > ReadingSession::kVersion)
    throw std::runtime_error("session version " + version.dump() +
                             " is not understood (this build reads versions " +
                             std::to_string(ReadingSession::kOldestReadableVersion) + " to " +
                             std::to_string(ReadingSession::kVersion) + ")");
  const bool v2 = version.get<long long>() >= 2;
  const bool v3 = version.get<long long>() >= 3;
  ReadingSession s;
  const json& scan = r.at(j, "scan", top);
  s.scanPath = r.text(scan, "path", "scan");
  s.seriesUid = r.text(scan, "series_uid", "scan");
  if (v3 && scan.contains("identity")) {
    const json& id = r.at(scan, "identity", "scan");
    s.identity.dims = r.ivec(id, "dims", "scan.identity");
    s.identity.spacingMm = r.vec(id, "spacing_mm", "scan.identity");
    s.identity.originMm = r.vec(id, "origin_mm", "scan.identity");
    s.identity.voxelHash = r.text(id, "voxel_hash", "scan.identity");
    if (!s.identity.known() || s.identity.dims.x > 100000 || s.identity.dims.y > 100000 ||
        s.identity.dims.z > 100000)
      throw std::runtime_error("scan.identity.dims are not positive voxel counts up to 100000");
  }
  if (scan.contains("patient_frame")) s.patientFrame = r.text(scan, "patient_frame", "scan");  // optional
  if (scan.contains("patient_position")) s.patientPosition = r.text(scan, "patient_position", "scan");
  s.camera = r.camera(j, "camera", top);
  const json& findings = r.array(j, "findings", top);
  if (findings.size() > SessionLimits::kMaxFindings)
    throw std::runtime_error("more than " + std::to_string(SessionLimits::kMaxFindings) + " findings");
  for (size_t i = 0; i < findings.size(); ++i) {
    const std::string w = "findings[" + std::to_string(i) + "]";
    Finding f;
    const double id = r.number(findings[i], "id", w);
    if (id != std::floor(id) || id < 1 || id > 1e9)
      throw std::runtime_error(w + ".id must be a positive integer");
    f.id = int(id);
    f.positionMm = r.vec(findings[i], "position_mm", w);
    f.voxel = r.ivec(findings[i], "voxel", w);
    f.sizeMm = r.number(findings[i], "size_mm", w);
    if (f.sizeMm < 0 || f.sizeMm > 1e4) throw std::runtime_error(w + ".size_mm outside [0, 10000] mm");
    f.note = r.text(findings[i], "note", w);
    f.camera = r.camera(findings[i], "camera", w);
    s.findings.push_back(std::move(f));
  }
  const json& bookmarks = r.array(j, "bookmarks", top);
  if (bookmarks.size() > SessionLimits::kMaxBookmarks)
    throw std::runtime_error("more than " + std::to_string(SessionLimits::kMaxBookmarks) + " bookmarks");
  for (size_t i = 0; i < bookmarks.size(); ++i) {
    const std::string w = "bookmarks[" + std::to_string(i) + "]";
    s.bookmarks.push_back({r.text(bookmarks[i], "name", w), r.camera(bookmarks[i], "camera", w)});
  }
  const json& coverage = r.at(j, "coverage", top);
  s.coverage.cellDims = r.ivec(coverage, "cell_dims", "coverage");
  const json& runs = r.array(coverage, "seen_runs", "coverage");
  uint64_t end = 0;
  for (const json& run : runs) {
    if (!run.is_array() || run.size() != 2 || !run[0].is_number_unsigned() || !run[1].is_number_unsigned())
      throw std::runtime_error("coverage.seen_runs holds an entry that is not [first, count]");
    const uint64_t first = run[0].get<uint64_t>(), count = run[1].get<uint64_t>();
    const uint64_t cells = uint64_t(std::max(0, s.coverage.cellDims.x)) *
                           uint64_t(std::max(0, s.coverage.cellDims.y)) *
                           uint64_t(std::max(0, s.coverage.cellDims.z));
    if (first < end || count == 0 || first > cells || count > cells - first)
      throw std::runtime_error("coverage.seen_runs are not increasing runs inside the cell grid");
    end = first + count;
    s.coverage.seenRuns.emplace_back(first, count);
  }
  const json& tf = r.at(j, "transfer_function", top);
  s.transfer.name = r.text(tf, "name", "transfer_function");
  if (v2) s.transfer.file = r.text(tf, "file", "transfer_function");
  s.transfer.shiftHu = r.number(tf, "shift_hu", "transfer_function");
  if (std::abs(s.transfer.shiftHu) > 1e5)
    throw std::runtime_error("transfer_function.shift_hu beyond 100000 HU");
  const json& tfPoints = r.array(tf, "points", "transfer_function");
  if (tfPoints.size() > SessionLimits::kMaxTransferPoints)
    throw std::runtime_error("transfer_function.points holds more than " +
                             std::to_string(SessionLimits::kMaxTransferPoints) + " points");
  for (const json& p : tfPoints) {
    if (!p.is_array() || p.size() != 5)
      throw std::runtime_error("transfer_function.points holds a non-[hu, opacity, r, g, b]");
    ControlPoint c;
    double* fields[] = {&c.hu, &c.opacity, &c.r, &c.g, &c.b};
    for (size_t k = 0; k < 5; ++k) {
      if (!p[k].is_number()) throw std::runtime_error("transfer_function.points holds a non-number");
      *fields[k] = p[k].get<double>();
      if (!std::isfinite(*fields[k]) || std::abs(*fields[k]) > 1e6)
        throw std::runtime_error("transfer_function.points holds a number that is not finite or beyond 1e6");
    }
    s.transfer.points.push_back(c);
  }
  if (!s.transfer.points.empty()) {
    try {
      TransferFunction check(s.transfer.points);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("transfer_function.points: ") + e.what());
    }
  }
  const json& view = r.at(j, "view", top);
  s.view.renderMode = r.text(view, "render_mode", "view");
  if (s.view.renderMode != "auto" && s.view.renderMode != "preview" && s.view.renderMode != "exact" &&
      s.view.renderMode != "basic")
    throw std::runtime_error("view.render_mode must be auto, preview, exact or basic");
  s.view.shading = r.flag(view, "shading", "view");
  s.view.renderScale = r.number(view, "render_scale", "view");
  if (!(s.view.renderScale > 0 && s.view.renderScale <= 4))
    throw std::runtime_error("view.render_scale outside (0, 4]");
  s.view.window.width = r.number(view, "window_width", "view");
  if (!(s.view.window.width >= 1)) throw std::runtime_error("view.window_width below 1 HU");
  if (s.view.window.width > 1e5) throw std::runtime_error("view.window_width above 100000 HU");
  s.view.window.level = r.number(view, "window_level", "view");
  if (std::abs(s.view.window.level) > 1e5) throw std::runtime_error("view.window_level beyond 100000 HU");
  s.view.windowPreset = r.text(view, "window_preset", "view");
  s.view.showSlices = r.flag(view, "show_slices", "view");
  s.view.showCoverageTint = r.flag(view, "show_coverage_tint", "view");
  if (view.contains("slice_displays")) {  // optional: sessions written before it have none
    const json& displays = r.array(view, "slice_displays", "view", 3);
    for (size_t i = 0; i < 3; ++i) {
      const std::string where = "view.slice_displays[" + std::to_string(i) + "]";
      SliceDisplay& d = s.view.sliceDisplays[i];
      d.flipHorizontal = r.flag(displays[i], "flip_horizontal", where);
      d.flipVertical = r.flag(displays[i], "flip_vertical", where);
      const double turns = r.number(displays[i], "quarter_turns", where);
      if (!(turns == 0 || turns == 1 || turns == 2 || turns == 3))
        throw std::runtime_error(where + ".quarter_turns must be 0, 1, 2 or 3");
      d.quarterTurns = int(turns);
    }
  }
  if (view.contains("slices")) {  // optional: sessions written before it have none
    const json& slices = r.at(view, "slices", "view");
    if (!r.at(slices, "centre_mm", "view.slices").is_null())
      s.view.sliceCentreMm = r.vec(slices, "centre_mm", "view.slices");
    const json& offsets = r.array(slices, "offsets", "view.slices", 4);
    for (size_t i = 0; i < 4; ++i) {
      if (!offsets[i].is_number_integer() ||
          std::abs(offsets[i].get<double>()) > SessionLimits::kMaxSliceOffset)
        throw std::runtime_error("view.slices.offsets[" + std::to_string(i) +
                                 "] is not a whole number within " +
                                 std::to_string(SessionLimits::kMaxSliceOffset));
      s.view.sliceOffsets[i] = offsets[i].get<int>();
    }
    s.view.showOblique = r.flag(slices, "show_oblique", "view.slices");
  }
  if (!v2) return s;
  s.view.showPanel = r.flag(view, "show_panel", "view");
  s.view.autopilotSpeedMmPerS = r.number(view, "autopilot_speed_mm_s", "view");
  if (!(s.view.autopilotSpeedMmPerS > 0 && s.view.autopilotSpeedMmPerS <= 1000))
    throw std::runtime_error("view.autopilot_speed_mm_s outside (0, 1000]");
  const json& segment = r.at(j, "segment", top);
  if (!segment.is_null()) {
    s.segment.chosen = true;
    s.segment.voxel = r.ivec(segment, "voxel", "segment");
  }
  if (!v3) return s;
  const json& measurement = r.array(j, "measurement", top);
  if (measurement.size() > 2) throw std::runtime_error("measurement holds more than 2 points");
  for (size_t i = 0; i < measurement.size(); ++i) {
    const json holder = {{"point", measurement[i]}};
    s.measurement.push_back(r.vec(holder, "point", "measurement[" + std::to_string(i) + "]"));
  }
  if (version.get<long long>() < 4) return s;
  for (size_t i = 0; i < findings.size(); ++i) {
    const std::string w = "findings[" + std::to_string(i) + "]";
    Finding& f = s.findings[i];
    const std::string morphology = r.text(findings[i], "morphology", w);
    const std::optional<Morphology> m = morphologyFromName(morphology);
    if (!m)
      throw std::runtime_error(w + ".morphology must be unspecified, sessile, pedunculated, flat or mass");
    f.morphology = *m;
    f.diameter2dMm = r.number(findings[i], "diameter_2d_mm", w);
    if (f.diameter2dMm < 0 || f.diameter2dMm > 1e4)
      throw std::runtime_error(w + ".diameter_2d_mm outside [0, 10000] mm");
    f.segment = r.text(findings[i], "segment", w);
    if (!f.segment.empty() && !colonSegmentFromName(f.segment))
      throw std::runtime_error(w + ".segment \"" + f.segment + "\" is not a colon segment");
    const json& distance = r.at(findings[i], "distance_from_rectum_mm", w);
    if (!distance.is_null()) {
      f.distanceFromRectumMm = r.number(findings[i], "distance_from_rectum_mm", w);
      if (f.distanceFromRectumMm < 0 || f.distanceFromRectumMm > SessionLimits::kMaxCoordinateMm)
        throw std::runtime_error(w + ".distance_from_rectum_mm outside [0, 1e6] mm");
    }
    f.cRads = r.text(findings[i], "c_rads", w);
    if (!f.cRads.empty() && (!isColonicCategory(f.cRads) || f.cRads == "C0"))
      throw std::runtime_error(w + ".c_rads must be empty or C1 to C4");
  }
  const json& study = r.at(j, "study", top);
  s.study.colonic = r.text(study, "c_rads", "study");
  if (!s.study.colonic.empty() && !isColonicCategory(s.study.colonic))
    throw std::runtime_error("study.c_rads must be empty or C0 to C4");
  s.study.extracolonic = r.text(study, "e_rads", "study");
  if (!s.study.extracolonic.empty() && !isExtracolonicCategory(s.study.extracolonic))
    throw std::runtime_error("study.e_rads must be empty or E0 to E4");
  s.study.modality = r.text(study, "modality", "study");
  s.study.studyUid = r.text(study, "study_uid", "study");
  s.study.studyDate = r.text(study, "study_date", "study");
  s.study.studyDescription = r.text(study, "study_description", "study");
  s.study.seriesNumber = r.text(study, "series_number", "study");
  s.study.seriesDescription = r.text(study, "series_description", "study");
  return s;
}

FileStamp saveSession(const std::string& path, const ReadingSession& session,
                      std::optional<FileStamp> expected) {
  const std::string text = sessionToJson(session);
  writeFileDurably(path, text, expected);
  return fileStamp(path).value_or(FileStamp{});
}

void loadSession(const std::string& path, ReadingSession& into, FileStamp* stamp) {
  std::string text;
  try {
    text = readTextFile(path, "session file", SessionLimits::kMaxFileBytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(sessionMessage(path, e.what()));
  }
  try {
    into = sessionFromJson(text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("session file '" + path + "': " + e.what());
  }
  if (stamp) {
    struct stat st {};
    *stamp = FileStamp{};
    if (::stat(path.c_str(), &st) == 0)
      stamp->mtimeNs = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
    stamp->size = text.size();
    stamp->hash = contentHash(text);
  }
}

ScanIdentity scanIdentityOf(const Volume& volume) {
  ScanIdentity id;
  id.dims = volume.dims;
  id.spacingMm = volume.spacing;
  id.originMm = volume.origin;
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, size_t bytes) {
    for (size_t i = 0; i < bytes; ++i) {
      h ^= static_cast<const unsigned char*>(data)[i];
      h *= 1099511628211ull;
    }
  };
  mix(&volume.dims, sizeof volume.dims);
  mix(&volume.spacing, sizeof volume.spacing);
  mix(&volume.origin, sizeof volume.origin);
  const size_t n = volume.hu.size();
  constexpr size_t kSamples = 65536;
  const size_t stride = std::max<size_t>(1, n / kSamples);
  for (size_t i = 0; i < n; i += stride) mix(&volume.hu[i], sizeof(int16_t));
  id.voxelHash = hex64(h);
  return id;
}

std::string scanMismatch(const ScanIdentity& recorded, const ScanIdentity& current) {
  if (!recorded.known()) return {};
  if (recorded.dims != current.dims)
    return "recorded for a scan of " + dimsText(recorded.dims) + " voxels, this one has " +
           dimsText(current.dims);
  auto near = [](const glm::dvec3& a, const glm::dvec3& b) {
    return glm::all(glm::lessThanEqual(glm::abs(a - b), glm::dvec3(1e-6) * (1.0 + glm::abs(b))));
  };
  if (!near(recorded.spacingMm, current.spacingMm))
    return "recorded for a scan of spacing " + vecText(recorded.spacingMm) + " mm, this one has " +
           vecText(current.spacingMm) + " mm";
  if (!near(recorded.originMm, current.originMm))
    return "recorded for a scan with origin " + vecText(recorded.originMm) + " mm, this one has " +
           vecText(current.originMm) + " mm";
  if (recorded.voxelHash != current.voxelHash)
    return "recorded for a scan with other voxels (hash " + recorded.voxelHash + ", this one " +
           current.voxelHash + ")";
  return {};
}

std::vector<std::string> dropOutsideVolume(ReadingSession& session, const Volume& volume) {
  std::vector<std::string> notes;
  const glm::dvec3 lo = glm::min(volume.worldMin(), volume.worldMax()) - 0.5 * glm::abs(volume.spacing);
  const glm::dvec3 hi = glm::max(volume.worldMin(), volume.worldMax()) + 0.5 * glm::abs(volume.spacing);
  auto insideWorld = [&](const glm::dvec3& p) {
    return glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi));
  };
  auto insideGrid = [&](const glm::ivec3& v) {
    return glm::all(glm::greaterThanEqual(v, glm::ivec3(0))) && glm::all(glm::lessThan(v, volume.dims));
  };
  std::string dropped;
  size_t count = 0;
  std::vector<Finding> kept;
  for (const Finding& f : session.findings) {
    if (insideWorld(f.positionMm) && insideGrid(f.voxel)) {
      kept.push_back(f);
      continue;
    }
    dropped += (count++ ? ", " : "") + std::to_string(f.id);
  }
  if (count) {
    session.findings = std::move(kept);
    notes.push_back("dropped " + std::to_string(count) + (count == 1 ? " finding" : " findings") +
                    " outside the scan: " + dropped);
  }
  const size_t points = session.measurement.size();
  std::erase_if(session.measurement, [&](const glm::dvec3& p) { return !insideWorld(p); });
  if (session.measurement.size() != points) {
    session.measurement.clear();
    notes.push_back("dropped the measurement: a point is outside the scan");
  }
  if (session.view.sliceCentreMm && !insideWorld(*session.view.sliceCentreMm)) {
    session.view.sliceCentreMm.reset();
    notes.push_back("the slices pass through the camera: their centre is outside the scan");
  }
  if (session.segment.chosen && !insideGrid(session.segment.voxel)) {
    session.segment = {};
    notes.push_back("dropped the segment: its voxel is outside the scan");
  }
  return notes;
}

std::string defaultAutosaveDir() {
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && state[0] == '/') return std::string(state) + "/corridor/";
  const char* home = std::getenv("HOME");
  if (home && home[0] == '/') return std::string(home) + "/.local/state/corridor/";
  return (std::filesystem::temp_directory_path() / "corridor-state/").string();
}

std::string autosaveFileName(const std::string& scanName, const ScanIdentity& identity) {
  std::string stem = std::filesystem::path(scanName).filename().string();
  for (const char* ext : {".gz", ".nii", ".mha", ".mhd", ".nrrd", ".nhdr", ".vti"})
    if (stem.size() > std::strlen(ext) &&
        stem.compare(stem.size() - std::strlen(ext), std::string::npos, ext) == 0)
      stem.resize(stem.size() - std::strlen(ext));
  std::string safe;
  for (char c : stem)
    if (safe.size() < 64)
      safe += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  if (safe.empty()) safe = "phantom";
  uint64_t h = contentHash(identity.voxelHash);
  h ^= contentHash(dimsText(identity.dims) + vecText(identity.spacingMm) + vecText(identity.originMm));
  return safe + "-" + hex64(h) + ".autosave.json";
}

Autosaver::Autosaver(std::string path) : path_(std::move(path)) {
  worker_ = std::thread([this] { run(); });
}

Autosaver::~Autosaver() {
  flush();
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void Autosaver::request(const ReadingSession& session) {
  {
    std::lock_guard lock(mutex_);
    pending_ = session;
  }
  wake_.notify_all();
}

std::string Autosaver::flush() {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return !pending_ && !writing_; });
  return error_;
}

std::string Autosaver::lastError() const {
  std::lock_guard lock(mutex_);
  return error_;
}

namespace {
void ensureDirectoryOf(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteError(path + ": cannot create the folder " + dir.string() + " (" + ec.message() + ")");
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all, ec);
}
}  // namespace

bool Autosaver::save(const ReadingSession& session) {
  {
    std::lock_guard lock(mutex_);
    if (written_ && session == last_) return false;
  }
  ensureDirectoryOf(path_);
  saveSession(path_, session);
  std::lock_guard lock(mutex_);
  last_ = session;
  written_ = true;
  error_.clear();
  return true;
}

void Autosaver::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    if (!pending_) {
      if (stop_) return;
      continue;
    }
    ReadingSession next = std::move(*pending_);
    pending_.reset();
    if (written_ && next == last_) {
      done_.notify_all();
      continue;
    }
    writing_ = true;
    lock.unlock();
    std::string error;
    try {
      ensureDirectoryOf(path_);
      saveSession(path_, next);
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    writing_ = false;
    if (error.empty()) {
      last_ = std::move(next);
      written_ = true;
    }
    error_ = error;
    done_.notify_all();
  }
}

}  // namespace corridor::reading
