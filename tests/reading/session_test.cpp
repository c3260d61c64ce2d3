// Sessions: written and read back equal; other versions, truncated and malformed files refused with
// one line and nothing changed; atomic saves and the autosaver; the findings report.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ui/reading/findings_report.h"
#include "ui/reading/session_file.h"

namespace corridor::reading {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("corridor_reading_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

ReadingSession sampleSession() {
  ReadingSession s;
  s.scanPath = "../shared/data/ct colon/series 1";
  s.seriesUid = "1.2.840.113619.2.55.3";
  s.camera = Camera::lookAt({88.125, 55.5, 22.0}, {88.0, 50.0, 42.0}, {0, 0, 1});
  s.camera.verticalFovDeg = 75.5;
  Finding f;
  f.positionMm = {101.37, 48.2, 64.0009};
  f.voxel = {145, 69, 64};
  f.sizeMm = 7.35;
  f.note = "sessile, \"flat\", 2nd fold; caecum → check";
  f.camera = Camera::lookAt({98, 50, 60}, f.positionMm, {0, 0, 1});
  s.addFinding(f);
  f.note = "pedunculated";
  f.sizeMm = 0;
  f.camera.projection = Projection::Parallel;
  f.camera.viewWidthMm = 42.5;
  s.addFinding(f);
  s.bookmarks.push_back({"splenic flexure", Camera::lookAt({130, 50, 128}, {128, 45, 156}, {0, -1, 0})});
  s.coverage.cellDims = {249, 149, 199};
  s.coverage.seenRuns = {{12, 4}, {300, 1}, {7000000, 250}};
  s.transfer.name = "scene";
  s.transfer.file = "../shared/tf/colon soft.txt";
  s.transfer.shiftHu = -35.5;
  s.transfer.points = TransferFunction::colonoscopyPreset().points();
  s.view.renderMode = "exact";
  s.view.shading = false;
  s.view.renderScale = 0.5;
  s.view.window = {1234.5, -321};
  s.view.windowPreset = "custom";
  s.view.showCoverageTint = true;
  s.view.showPanel = false;
  s.view.autopilotSpeedMmPerS = 22.5;
  s.segment = {true, {140, 60, 71}};
  s.identity = {{250, 150, 200}, {0.7, 0.7, 1.0}, {-87.5, -52.5, 0.0}, "0123456789abcdef"};
  s.measurement = {{100, 48, 64}, {104.5, 48, 64}};
  s.findings[0].morphology = Morphology::Pedunculated;
  s.findings[0].diameter2dMm = 8.25;
  s.findings[0].segment = "splenic flexure";
  s.findings[0].distanceFromRectumMm = 612.5;
  s.findings[0].cRads = "C3";
  s.study = {"C2", "E1", "CT", "1.2.3.4", "20261224", "CT colonography", "3", "supine 1 mm"};
  return s;
}

TEST(SessionFile, WrittenAndReadBackIsEqual) {
  TempDir dir;
  const ReadingSession s = sampleSession();
  ASSERT_EQ(s.findings[0].id, 1);
  ASSERT_EQ(s.findings[1].id, 2);
  saveSession(dir.file("reading.json"), s);
  EXPECT_FALSE(fs::exists(dir.file("reading.json.tmp")));
  ReadingSession back;
  loadSession(dir.file("reading.json"), back);
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.findings[0].note, s.findings[0].note);
  EXPECT_EQ(back.coverage.seenRuns[2].first, 7000000u);
  // Saving over an existing file replaces it.
  ReadingSession changed = s;
  changed.findings.pop_back();
  saveSession(dir.file("reading.json"), changed);
  loadSession(dir.file("reading.json"), back);
  EXPECT_EQ(back, changed);
  // An empty session round-trips too.
  saveSession(dir.file("empty.json"), ReadingSession{});
  loadSession(dir.file("empty.json"), back);
  EXPECT_EQ(back, ReadingSession{});
}

TEST(SessionFile, OtherVersionsTruncatedAndMalformedFilesAreRefusedWithOneLineAndChangeNothing) {
  TempDir dir;
  const ReadingSession original = sampleSession();
  const std::string good = sessionToJson(original);
  std::string otherVersion = good;
  otherVersion.replace(otherVersion.find("\"version\": 4"), 12, "\"version\": 5");
  std::string wrongType = good;
  wrongType.replace(wrongType.find("\"size_mm\": 7.35"), 15, "\"size_mm\": \"7\"");
  std::string missing = good;
  missing.replace(missing.find("\"bookmarks\""), 11, "\"bookmarkz\"");
  std::string badRuns = good;
  badRuns.replace(badRuns.find("300,"), 4, "10,");  // overlaps the run before it
  const struct {
    const char* name;
    std::string text;
    const char* reason;  // part of the message
  } cases[] = {
      {"version5.json", otherVersion, "version 5 is not understood"},
      {"truncated.json", good.substr(0, good.size() / 2), "truncated"},
      {"malformed.json", "{\"format\": \"corridor-reading-session\", version: 1}", "malformed"},
      {"empty.json", "", "malformed or truncated"},
      {"other.json", "{\"type\": \"FeatureCollection\"}", "not a reading session"},
      {"wrongtype.json", wrongType, "findings[0].size_mm is not a number"},
      {"missing.json", missing, "missing \"bookmarks\""},
      {"runs.json", badRuns, "seen_runs"},
  };
  ReadingSession into = sampleSession();
  into.findings[0].note = "what the reader has now";
  const ReadingSession before = into;
  for (const auto& c : cases) {
    const std::string path = dir.file(c.name);
    writeText(path, c.text);
    try {
      loadSession(path, into);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(c.reason), std::string::npos) << c.name << ": " << message;
    }
    EXPECT_EQ(into, before) << c.name;
    EXPECT_EQ(readText(path), c.text) << c.name;
  }
  EXPECT_THROW(loadSession(dir.file("absent.json"), into), std::runtime_error);
  EXPECT_EQ(into, before);
}

// A version-1 file (before the transfer-function file, panel, autopilot speed and segment were kept)
// is still read: those fields take their defaults, everything else is as written.
TEST(SessionFile, VersionOneFilesAreReadWithDefaultsForLaterFields) {
  ReadingSession s = sampleSession();
  nlohmann::json j = nlohmann::json::parse(sessionToJson(s));
  j["version"] = 1;
  j["transfer_function"].erase("file");
  j["view"].erase("show_panel");
  j["view"].erase("autopilot_speed_mm_s");
  j.erase("segment");
  j.erase("measurement");
  j["scan"].erase("identity");
  j.erase("study");
  for (auto& f : j["findings"])
    for (const char* key : {"morphology", "diameter_2d_mm", "segment", "distance_from_rectum_mm", "c_rads"})
      f.erase(key);
  const ReadingSession back = sessionFromJson(j.dump());
  ReadingSession expected = s;
  expected.study = {};
  for (Finding& f : expected.findings) {
    const Finding defaults;
    f.morphology = defaults.morphology;
    f.diameter2dMm = defaults.diameter2dMm;
    f.segment = defaults.segment;
    f.distanceFromRectumMm = defaults.distanceFromRectumMm;
    f.cRads = defaults.cRads;
  }
  expected.transfer.file.clear();
  expected.view.showPanel = ViewSettings{}.showPanel;
  expected.view.autopilotSpeedMmPerS = ViewSettings{}.autopilotSpeedMmPerS;
  expected.segment = {};
  expected.identity = {};
  expected.measurement.clear();
  EXPECT_EQ(back, expected);
  EXPECT_EQ(back.transfer.points, s.transfer.points);
  // Version 2 needs them: a file that says 2 without the segment is refused.
  j["version"] = 2;
  EXPECT_THROW(sessionFromJson(j.dump()), std::runtime_error);
}

// Version 4's report fields: a version-3 file reads them as not given; in a version-4 file each is
// required and checked, and a damaged one is refused by name.
TEST(SessionFile, FindingReportFieldsAreCheckedAndOlderFilesReadWithout) {
  const ReadingSession s = sampleSession();
  const nlohmann::json good = nlohmann::json::parse(sessionToJson(s));
  EXPECT_EQ(good["findings"][0]["morphology"], "pedunculated");
  EXPECT_TRUE(good["findings"][1]["distance_from_rectum_mm"].is_null());
  nlohmann::json v3 = good;
  v3["version"] = 3;
  v3.erase("study");
  for (auto& f : v3["findings"]) f.erase("morphology");
  const ReadingSession old = sessionFromJson(v3.dump());
  EXPECT_EQ(old.findings[0].morphology, Morphology::Unspecified);
  EXPECT_EQ(old.study, StudyReport{});
  EXPECT_EQ(old.findings[0].sizeMm, s.findings[0].sizeMm);
  const struct {
    const char* field;
    nlohmann::json value;
    const char* reason;
  } damaged[] = {
      {"morphology", "polypoid", "findings[0].morphology must be"},
      {"morphology", 3, "findings[0].morphology is not a string"},
      {"diameter_2d_mm", -1, "findings[0].diameter_2d_mm outside"},
      {"segment", "caecum", "findings[0].segment \"caecum\" is not a colon segment"},
      {"distance_from_rectum_mm", -3, "findings[0].distance_from_rectum_mm outside"},
      {"c_rads", "C5", "findings[0].c_rads must be empty or C1 to C4"},
      {"c_rads", "C0", "findings[0].c_rads must be empty or C1 to C4"},
  };
  for (const auto& d : damaged) {
    nlohmann::json j = good;
    j["findings"][0][d.field] = d.value;
    try {
      sessionFromJson(j.dump());
      ADD_FAILURE() << d.field << " = " << d.value.dump() << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(d.reason), std::string::npos) << e.what();
    }
  }
  nlohmann::json noStudy = good;
  noStudy.erase("study");
  EXPECT_THROW(sessionFromJson(noStudy.dump()), std::runtime_error);
  nlohmann::json badCategory = good;
  badCategory["study"]["e_rads"] = "C1";
  try {
    sessionFromJson(badCategory.dump());
    ADD_FAILURE() << "e_rads C1 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("study.e_rads must be empty or E0 to E4"), std::string::npos)
        << e.what();
  }
}

// C-RADS from sizes: the thresholds of the C-RADS table (6 and 10 mm, three intermediate polyps, a mass).
TEST(SessionFile, CategoriesAreSuggestedFromSizesAndTheReadersWin) {
  auto polyp = [](double size2d, double size3d, Morphology m = Morphology::Sessile) {
    Finding f;
    f.diameter2dMm = size2d;
    f.sizeMm = size3d;
    f.morphology = m;
    return f;
  };
  EXPECT_EQ(suggestedCategory(polyp(0, 0)), "");
  EXPECT_EQ(suggestedCategory(polyp(0, 5.9)), "C1");
  EXPECT_EQ(suggestedCategory(polyp(6, 12)), "C2");  // the 2-D diameter is the reported size
  EXPECT_EQ(suggestedCategory(polyp(0, 10)), "C3");
  EXPECT_EQ(suggestedCategory(polyp(0, 0, Morphology::Mass)), "C4");
  EXPECT_EQ(suggestedColonicCategory({}), "C1");
  EXPECT_EQ(suggestedColonicCategory({polyp(4, 0), polyp(7, 0)}), "C2");
  EXPECT_EQ(suggestedColonicCategory({polyp(7, 0), polyp(8, 0)}), "C2");
  EXPECT_EQ(suggestedColonicCategory({polyp(7, 0), polyp(8, 0), polyp(9, 0)}), "C3");
  Finding read = polyp(4, 0);
  read.cRads = "C4";
  EXPECT_EQ(suggestedColonicCategory({polyp(7, 0), read}), "C4");
  EXPECT_EQ(morphologyFromName("flat"), Morphology::Flat);
  EXPECT_FALSE(morphologyFromName("Flat"));
  EXPECT_TRUE(isExtracolonicCategory("E4"));
  EXPECT_FALSE(isExtracolonicCategory("E5"));
}

TEST(SessionFile, SliceFlipsAndTurnsAreKeptAndOptional) {
  ReadingSession s;
  s.view.sliceDisplays[1] = SliceDisplay{}.rotatedClockwise().flippedOnScreenHorizontally();
  s.view.sliceDisplays[2].flipVertical = true;
  s.patientFrame = "RAS";
  s.patientPosition = "HFP";
  const std::string text = sessionToJson(s);
  EXPECT_EQ(sessionFromJson(text).view.sliceDisplays, s.view.sliceDisplays);
  EXPECT_EQ(sessionFromJson(text).patientFrame, "RAS");
  EXPECT_EQ(sessionFromJson(text).patientPosition, "HFP");
  // The report says what its millimetres mean.
  Finding f;
  f.positionMm = {1, 2, 3};
  s.addFinding(f);
  const std::string md = findingsMarkdown(s);
  EXPECT_NE(md.find("position (mm, RAS)"), std::string::npos) << md;
  EXPECT_NE(md.find("+x towards the patient's right"), std::string::npos) << md;
  EXPECT_NE(md.find("patient position HFP"), std::string::npos) << md;
  // A session written before the field existed reads with the conventional views.
  nlohmann::json j = nlohmann::json::parse(text);
  j["view"].erase("slice_displays");
  EXPECT_EQ(sessionFromJson(j.dump()).view.sliceDisplays, (std::array<SliceDisplay, 3>{}));
  j["view"]["slice_displays"] =
      nlohmann::json::array({{{"flip_horizontal", false}, {"flip_vertical", false}, {"quarter_turns", 5}},
                             nlohmann::json::object(),
                             nlohmann::json::object()});
  try {
    sessionFromJson(j.dump());
    ADD_FAILURE() << "5 quarter turns accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("quarter_turns"), std::string::npos) << e.what();
  }
}

// Where the slices pass, how far each view is scrolled and the oblique view: kept, optional (a session
// written before them reads with the slices through the camera), refused when out of range.
TEST(SessionFile, SlicePlacesAndTheObliqueViewAreKeptAndOptional) {
  ReadingSession s;
  s.view.sliceCentreMm = glm::dvec3(12.5, -3.25, 40);
  s.view.sliceOffsets = {2, 0, -7, 1};
  s.view.showOblique = true;
  const std::string text = sessionToJson(s);
  EXPECT_EQ(sessionFromJson(text).view, s.view);
  s.view.sliceCentreMm.reset();  // through the camera
  EXPECT_EQ(sessionFromJson(sessionToJson(s)).view, s.view);
  nlohmann::json j = nlohmann::json::parse(text);
  j["view"].erase("slices");
  const ViewSettings before = sessionFromJson(j.dump()).view;
  EXPECT_FALSE(before.sliceCentreMm);
  EXPECT_EQ(before.sliceOffsets, (std::array<int, 4>{}));
  EXPECT_FALSE(before.showOblique);
  for (const nlohmann::json& offsets :
       {nlohmann::json::array({0, 0, 0}), nlohmann::json::array({0, 0, 0, 1.5}),
        nlohmann::json::array({0, 0, 0, 1000000000})}) {
    j = nlohmann::json::parse(text);
    j["view"]["slices"]["offsets"] = offsets;
    try {
      sessionFromJson(j.dump());
      ADD_FAILURE() << "offsets " << offsets.dump() << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("view.slices.offsets"), std::string::npos) << e.what();
    }
  }
  // A centre outside the scan is dropped with a note; the slices then pass through the camera.
  ReadingSession outside;
  outside.view.sliceCentreMm = glm::dvec3(1e5, 0, 0);
  Volume v;
  v.dims = {4, 4, 4};
  v.hu.assign(64, 0);
  const std::vector<std::string> notes = dropOutsideVolume(outside, v);
  EXPECT_FALSE(outside.view.sliceCentreMm);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("centre"), std::string::npos) << notes[0];
}

TEST(SessionFile, AutosaverWritesEachChangeOnce) {
  TempDir dir;
  Autosaver autosave(dir.file("auto.json"));
  ReadingSession s = sampleSession();
  EXPECT_TRUE(autosave.save(s));
  EXPECT_FALSE(autosave.save(s));
  s.bookmarks.push_back({"rectum", s.camera});
  EXPECT_TRUE(autosave.save(s));
  ReadingSession back;
  loadSession(autosave.path(), back);
  EXPECT_EQ(back, s);
  EXPECT_FALSE(fs::exists(dir.file("auto.json.tmp")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);
}

TEST(FindingsReport, MarkdownAndCsvListEveryFindingWithItsScreenshot) {
  TempDir dir;
  const ReadingSession s = sampleSession();
  auto shot = [](const Finding& f) { return f.id == 1 ? "finding_1.png" : ""; };
  const std::string md = findingsMarkdown(s, shot);
  EXPECT_NE(md.find("| 1 | 101.4, 48.2, 64.0 | 145, 69, 64 | 7.3 mm |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 |"), std::string::npos);
  EXPECT_NE(md.find("not measured"), std::string::npos);
  EXPECT_NE(md.find("![finding 1](finding_1.png)"), std::string::npos);
  EXPECT_EQ(md.find("## Finding 2"), std::string::npos);
  const std::string csv = findingsCsv(s, shot);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,x_mm,y_mm,z_mm,voxel_i,voxel_j,voxel_k,size_mm,note,screenshot");
  EXPECT_NE(csv.find("1,101.37,48.20,64.00,145,69,64,7.35,\"sessile, \"\"flat\"\", 2nd fold; caecum → "
                     "check\",finding_1.png\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("2,101.37,48.20,64.00,145,69,64,0.00,pedunculated,\n"), std::string::npos) << csv;
  exportFindingsReport(dir.file("report.md"), s, shot);
  EXPECT_EQ(readText(dir.file("report.md")), md);
  exportFindingsReport(dir.file("report.csv"), s);
  EXPECT_EQ(readText(dir.file("report.csv")), findingsCsv(s));
  EXPECT_THROW(exportFindingsReport(dir.file("report.pdf"), s), std::runtime_error);
  EXPECT_NE(findingsMarkdown(ReadingSession{}).find("No findings."), std::string::npos);
}

}  // namespace
}  // namespace corridor::reading

namespace corridor::reading {
namespace {

struct FaultReset {
  ~FaultReset() { clearWriteFaultsForTesting(); }
};

// The message of what loadSession throws for `path` (empty when it was accepted).
std::string refusal(const std::string& path) {
  ReadingSession into;
  try {
    loadSession(path, into);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

std::string findingJson(int id, const std::string& voxel = "[1, 2, 3]",
                        const std::string& position = "[1, 2, 3]") {
  return "{\"id\": " + std::to_string(id) + ", \"position_mm\": " + position + ", \"voxel\": " + voxel +
         ", \"size_mm\": 0, \"note\": \"\", \"camera\": {\"position\": [0,0,0], \"forward\": [0,1,0], "
         "\"up\": "
         "[0,0,1], \"projection\": \"perspective\", \"fov_deg\": 60, \"view_width_mm\": 100}}";
}

// sampleSession's file with its findings array replaced.
std::string withFindings(const std::string& findings) {
  nlohmann::json j = nlohmann::json::parse(sessionToJson(ReadingSession{}));
  std::string text = j.dump();
  const std::string key = "\"findings\":[]";
  text.replace(text.find(key), key.size(), "\"findings\":" + findings);
  return text;
}

TEST(SessionFile, HostileFilesAreRefusedByNameWithoutBlockingOrHugeAllocations) {
  TempDir dir;
  const std::string fifo = dir.file("fifo.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(refusal(fifo).find("not a regular file"), std::string::npos) << refusal(fifo);
  EXPECT_NE(refusal("/dev/zero").find("not a regular file"), std::string::npos) << refusal("/dev/zero");
  EXPECT_NE(refusal(dir.path.string()).find("is a directory"), std::string::npos)
      << refusal(dir.path.string());
  const std::string big = dir.file("big.json");
  writeText(big, std::string((size_t(16) << 20) + 1, ' '));
  EXPECT_NE(refusal(big).find("over 16 MiB"), std::string::npos) << refusal(big);
  const std::string deep = dir.file("deep.json");
  writeText(deep, std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_NE(refusal(deep).find("nested deeper than"), std::string::npos) << refusal(deep);
  const std::string overflow = dir.file("overflow.json");
  std::string text = sessionToJson(ReadingSession{});
  text.replace(text.find("\"shift_hu\": 0.0"), 15, "\"shift_hu\": 1e400");
  writeText(overflow, text);
  EXPECT_NE(refusal(overflow).find("out of range"), std::string::npos) << refusal(overflow);
  std::string many = "[";
  for (int i = 1; i <= int(SessionLimits::kMaxFindings) + 1; ++i) {
    if (i > 1) many += ',';
    many += findingJson(i);
  }
  writeText(dir.file("many.json"), withFindings(many + "]"));
  EXPECT_NE(refusal(dir.file("many.json")).find("more than 10000 findings"), std::string::npos);
  writeText(dir.file("wrap.json"), withFindings("[" + findingJson(1, "[4294967297, 0, 0]") + "]"));
  EXPECT_NE(refusal(dir.file("wrap.json")).find("findings[0].voxel is out of range"), std::string::npos)
      << refusal(dir.file("wrap.json"));
  writeText(dir.file("far.json"), withFindings("[" + findingJson(1, "[1, 2, 3]", "[1e300, 0, 0]") + "]"));
  EXPECT_NE(refusal(dir.file("far.json")).find("beyond 1e6 mm"), std::string::npos);
  for (const char* name : {"fifo.json", "big.json", "deep.json", "overflow.json", "many.json", "wrap.json"}) {
    const std::string message = refusal(dir.file(name));
    EXPECT_EQ(message.rfind("session file '" + dir.file(name) + "': ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

Volume smallVolume(int16_t fill) {
  Volume v;
  v.dims = {8, 6, 4};
  v.spacing = {0.5, 0.5, 1.0};
  v.origin = {10, 20, 30};
  v.hu.assign(v.voxelCount(), fill);
  return v;
}

TEST(SessionFile, ScanIdentityTellsAnotherScanApart) {
  const Volume a = smallVolume(-1000);
  Volume b = a;
  EXPECT_EQ(scanIdentityOf(a), scanIdentityOf(b));
  EXPECT_EQ(scanMismatch(scanIdentityOf(a), scanIdentityOf(b)), "");
  EXPECT_EQ(scanMismatch(ScanIdentity{}, scanIdentityOf(b)), "");  // not recorded: nothing to compare
  b.hu[5] = 40;
  EXPECT_NE(scanMismatch(scanIdentityOf(a), scanIdentityOf(b)).find("other voxels"), std::string::npos);
  b = a;
  b.origin.x += 1;
  EXPECT_NE(scanMismatch(scanIdentityOf(a), scanIdentityOf(b)).find("origin"), std::string::npos);
  Volume c = smallVolume(-1000);
  c.dims = {8, 6, 2};
  c.hu.resize(c.voxelCount());
  EXPECT_EQ(scanMismatch(scanIdentityOf(a), scanIdentityOf(c)),
            "recorded for a scan of 8x6x4 voxels, this one has 8x6x2");
  // Named for the scan, not the folder it is opened from.
  EXPECT_EQ(autosaveFileName("/data/ct/colon.nii.gz", scanIdentityOf(a)),
            autosaveFileName("colon.nii.gz", scanIdentityOf(a)));
  EXPECT_NE(autosaveFileName("colon.nii.gz", scanIdentityOf(a)),
            autosaveFileName("colon.nii.gz", scanIdentityOf(c)));
  EXPECT_EQ(autosaveFileName("colon.nii.gz", scanIdentityOf(a)).rfind("colon-", 0), 0u);
}

TEST(SessionFile, FindingsOutsideTheScanAreDroppedWithANote) {
  const Volume v = smallVolume(-1000);  // x 10..13.5, y 20..22.5, z 30..33 mm
  ReadingSession s;
  Finding inside;
  inside.positionMm = {11, 21, 31};
  inside.voxel = {2, 2, 1};
  s.addFinding(inside);
  Finding outside = inside;
  outside.positionMm = {500, 21, 31};
  s.addFinding(outside);
  Finding badVoxel = inside;
  badVoxel.voxel = {2, 2, 40};
  s.addFinding(badVoxel);
  s.measurement = {{11, 21, 31}, {11, 21, -300}};
  const std::vector<std::string> notes = dropOutsideVolume(s, v);
  ASSERT_EQ(s.findings.size(), 1u);
  EXPECT_EQ(s.findings[0].id, 1);
  EXPECT_TRUE(s.measurement.empty());
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0], "dropped 2 findings outside the scan: 2, 3");
}

TEST(SessionFile, AFailedSaveKeepsTheOldSessionAndSaysWhy) {
  FaultReset reset;
  TempDir dir;
  const std::string path = dir.file("s.json");
  ReadingSession s = sampleSession();
  saveSession(path, s);
  const std::string before = readText(path);
  s.findings.pop_back();
  for (int step = 0; step < 3; ++step) {
    WriteFaults f;
    f.failOnWrite = step == 0 ? 1 : 0;
    f.failOnClose = step == 1;
    f.failOnRename = step == 2;
    setWriteFaultsForTesting(f);
    try {
      saveSession(path, s);
      ADD_FAILURE() << "step " << step << " saved";
    } catch (const WriteError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
    }
    EXPECT_EQ(readText(path), before);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);
  }
}

TEST(SessionFile, ASessionEditedOnDiskIsNotOverwrittenWithoutAsking) {
  TempDir dir;
  const std::string path = dir.file("s.json");
  saveSession(path, sampleSession());
  ReadingSession s;
  FileStamp stamp;
  loadSession(path, s, &stamp);
  std::string edited = readText(path);
  edited.replace(edited.find("pedunculated"), 12, "PEDUNCULATED");
  writeText(path, edited);
  s.bookmarks.clear();
  EXPECT_THROW(saveSession(path, s, stamp), ChangedOnDiskError);
  EXPECT_EQ(readText(path), edited);
  const FileStamp written = saveSession(path, s);  // the reader said "overwrite"
  EXPECT_EQ(fileStamp(path), written);
  EXPECT_NO_THROW(saveSession(path, s, written));
}

TEST(SessionFile, AutosavesGoToTheStateFolder) {
  const char* state = std::getenv("XDG_STATE_HOME");
  const char* home = std::getenv("HOME");
  const std::string savedState = state ? state : "", savedHome = home ? home : "";
  ::setenv("XDG_STATE_HOME", "/srv/state", 1);
  EXPECT_EQ(defaultAutosaveDir(), "/srv/state/corridor/");
  ::setenv("XDG_STATE_HOME", "relative/ignored", 1);  // the XDG spec wants an absolute path
  ::setenv("HOME", "/home/reader", 1);
  EXPECT_EQ(defaultAutosaveDir(), "/home/reader/.local/state/corridor/");
  if (state)
    ::setenv("XDG_STATE_HOME", savedState.c_str(), 1);
  else
    ::unsetenv("XDG_STATE_HOME");
  if (home)
    ::setenv("HOME", savedHome.c_str(), 1);
  else
    ::unsetenv("HOME");
}

TEST(SessionFile, AutosaverWritesOffTheCallersThreadAndReportsFailures) {
  FaultReset reset;
  TempDir dir;
  const std::string path = dir.file("state/corridor/a.autosave.json");  // folders created
  Autosaver autosave(path);
  ReadingSession s = sampleSession();
  autosave.request(s);
  EXPECT_EQ(autosave.flush(), "");
  ReadingSession back;
  loadSession(path, back);
  EXPECT_EQ(back, s);
  WriteFaults f;
  f.failOnWrite = 1;
  setWriteFaultsForTesting(f);
  s.findings.pop_back();
  autosave.request(s);
  const std::string error = autosave.flush();
  EXPECT_NE(error.find(path + ": cannot write it (No space left on device)"), std::string::npos) << error;
  loadSession(path, back);
  EXPECT_EQ(back.findings.size(), 2u);  // the last good autosave is intact
  clearWriteFaultsForTesting();
  autosave.request(s);
  EXPECT_EQ(autosave.flush(), "");
  loadSession(path, back);
  EXPECT_EQ(back, s);
}

}  // namespace
}  // namespace corridor::reading
