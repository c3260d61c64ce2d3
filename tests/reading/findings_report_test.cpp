// The findings report (ui/reading/findings_report.h) on the built-in phantom: each polyp marked as a
// finding is placed on the whole-colon path (the segment and distance locateOnColon gives), its key
// images show it ringed, the JSON holds every key with image paths that exist, the HTML links them,
// and a report that cannot be written leaves nothing behind.
#include "ui/reading/findings_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/durable_file.h"
#include "io/lumen/colon_segments.h"
#include "io/png_image.h"
#include "io/scene/phantom_colon.h"

namespace corridor::reading {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path =
        fs::temp_directory_path() /
        ("corridor_findings_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// Pixels close to the finding ring's red.
int redPixels(const Image& image) {
  int n = 0;
  for (size_t i = 0; i + 3 < image.rgba.size(); i += 4)
    n += image.rgba[i] > 230 && image.rgba[i + 1] < 90 && image.rgba[i + 2] < 90;
  return n;
}

// The phantom at half the voxels per axis (its extent and anatomy unchanged): the path search and the
// key images in about a second.
ColonPhantomOptions halfResolution() {
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  return o;
}

struct PhantomReading {
  ColonPhantom phantom = makeColonPhantom(halfResolution());
  ReadingSession session;
  ReportScan scan;
  PhantomReading() {
    scan.volume = std::make_shared<Volume>(phantom.volume);
    scan.colon = findColonPath(phantom.volume);
    scan.name = "built-in phantom";
    // Each polyp as a reader marks it: seen from the centerline point nearest it, 15 mm back along it.
    for (size_t p = 0; p < phantom.polyps.size(); ++p) {
      const Polyp& polyp = phantom.polyps[p];
      const PathProjection at = projectOntoPath(phantom.centerline, polyp.centre);
      size_t i = 0;
      for (size_t k = 1; k < phantom.centerline.size(); ++k)
        if (glm::distance(phantom.centerline[k], at.nearestMm) <
            glm::distance(phantom.centerline[i], at.nearestMm))
          i = k;
      const glm::dvec3 eye = phantom.centerline[i >= 6 ? i - 6 : 0];
      Finding f;
      f.positionMm = polyp.centre;
      f.voxel = glm::ivec3(glm::round(phantom.volume.voxelOf(polyp.centre)));
      f.camera = Camera::lookAt(eye, polyp.centre, {0, 0, 1});
      f.camera.verticalFovDeg = 75;
      f.diameter2dMm = p % 2 ? polyp.diameterMm : 0.0;
      f.sizeMm = polyp.diameterMm + 0.5;
      f.morphology = p == 0 ? Morphology::Pedunculated : Morphology::Sessile;
      f.note = p == 1 ? "on a fold <check>" : "";
      session.addFinding(f);
    }
    session.study.extracolonic = "E1";
    session.bookmarks.push_back({"start", session.findings[0].camera});
  }
};

// Built once (the phantom and its whole-colon path take seconds); tests copy what they change.
const PhantomReading& phantomReading() {
  static const PhantomReading reading;
  return reading;
}

TEST(FindingsReport, PhantomPolypsAreLocatedMarkedAndWritten) {
  const PhantomReading& reading = phantomReading();
  ReportOptions options;
  options.imageSize = 128;
  const FindingsReport report = buildFindingsReport(reading.session, reading.scan, options);
  ASSERT_EQ(report.findings.size(), reading.phantom.polyps.size());
  for (const ReportedFinding& rf : report.findings) {
    const ColonLocation expected = locateOnColon(*reading.scan.colon, rf.finding.positionMm);
    EXPECT_EQ(rf.finding.segment, colonSegmentName(expected.segment));
    EXPECT_DOUBLE_EQ(rf.finding.distanceFromRectumMm, expected.distanceFromRectumMm);
    EXPECT_TRUE(rf.inView) << "finding " << rf.finding.id;
    EXPECT_GT(redPixels(rf.view3d), 30) << "finding " << rf.finding.id << " is ringed in its 3-D view";
    EXPECT_GT(redPixels(rf.slice2d), 30) << "finding " << rf.finding.id << " is ringed on its slice";
    EXPECT_EQ(rf.category, suggestedCategory(rf.finding));
    EXPECT_EQ(rf.categorySource, "size");
  }
  // Distances increase along the colon as the phantom placed its polyps (rectum first).
  for (size_t i = 1; i < report.findings.size(); ++i)
    EXPECT_GT(report.findings[i].finding.distanceFromRectumMm,
              report.findings[i - 1].finding.distanceFromRectumMm);
  // The phantom's 10 mm polyp makes the study C3 when the reader sets nothing.
  EXPECT_EQ(report.colonic, suggestedColonicCategory(reading.session.findings));
  EXPECT_EQ(report.colonic, "C3");
  EXPECT_EQ(report.colonicSource, "findings");

  // A point far from the colon (a corner of the volume) gets no segment and no distance.
  ReadingSession far = reading.session;
  far.findings.resize(1);
  far.findings[0].positionMm = reading.phantom.volume.worldMin();
  ReportOptions small;
  small.imageSize = 32;
  const FindingsReport farReport = buildFindingsReport(far, reading.scan, small);
  EXPECT_GT(farReport.findings[0].offPathMm, 50.0);
  EXPECT_EQ(farReport.findings[0].finding.segment, "undetermined");
  EXPECT_LT(farReport.findings[0].finding.distanceFromRectumMm, 0.0);

  TempDir dir;
  const std::string htmlPath = dir.file("report.html"), jsonPath = dir.file("report.json");
  writeFindingsReport(report, htmlPath, jsonPath);
  std::ifstream in(jsonPath);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["findings"].size(), report.findings.size());
  for (const auto& f : j["findings"]) {
    for (const char* key :
         {"segment", "distance_from_rectum_mm", "size_mm", "morphology", "c_rads", "images"})
      EXPECT_TRUE(f.contains(key)) << key;
    EXPECT_TRUE(f["segment"].is_string());
    EXPECT_TRUE(f["distance_from_rectum_mm"].is_number());
    for (const char* image : {"view_3d", "slice_2d"}) {
      const std::string path = f["images"][image].get<std::string>();
      EXPECT_TRUE(fs::path(path).is_absolute()) << path;
      EXPECT_TRUE(fs::is_regular_file(path)) << path;
    }
  }
  EXPECT_EQ(j["study"]["c_rads"], "C3");
  EXPECT_EQ(j["study"]["e_rads"], "E1");
  EXPECT_EQ(j["study"]["patient_frame"], "LPS");
  EXPECT_EQ(j["bookmarks"].size(), 1u);
  std::ifstream page(htmlPath);
  std::stringstream text;
  text << page.rdbuf();
  const std::string htmlText = text.str();
  EXPECT_NE(htmlText.find("@media print"), std::string::npos);
  EXPECT_NE(htmlText.find("src=\"report-finding-1-3d.png\""), std::string::npos);
  EXPECT_NE(htmlText.find("src=\"report-finding-5-2d.png\""), std::string::npos);
  EXPECT_NE(htmlText.find("on a fold &lt;check&gt;"), std::string::npos) << "notes are escaped";
  EXPECT_EQ(htmlText.find("<check>"), std::string::npos);
  EXPECT_NE(htmlText.find("C3: polyp, possibly advanced adenoma"), std::string::npos);
}

TEST(FindingsReport, AReportThatCannotBeWrittenLeavesNothing) {
  ReadingSession session = phantomReading().session;
  session.findings.resize(1);
  ReportOptions options;
  options.imageSize = 64;
  const FindingsReport report = buildFindingsReport(session, phantomReading().scan, options);
  TempDir dir;
  // The HTML's target is a directory: refused after the images and the JSON were staged.
  fs::create_directories(dir.file("report.html"));
  EXPECT_THROW(writeFindingsReport(report, dir.file("report.html"), dir.file("report.json")), WriteError);
  EXPECT_FALSE(fs::exists(dir.file("report.json")));
  EXPECT_FALSE(fs::exists(dir.file("report-finding-1-3d.png")));
  EXPECT_FALSE(fs::exists(dir.file("report-finding-1-2d.png")));
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
  EXPECT_EQ(entries, 1u) << "only the directory that was in the way";
}

// The page in a real browser: headless Chromium screenshots it, and the screenshot shows the key
// images (their red rings), so the HTML parses, lays out and finds its images beside it.
TEST(FindingsReport, ThePageRendersInHeadlessChromium) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP()
        << "chromium is not installed (apt-get install chromium); the page is not checked in a browser";
  ReadingSession session = phantomReading().session;
  session.findings.resize(2);
  ReportOptions options;
  options.imageSize = 128;
  const FindingsReport report = buildFindingsReport(session, phantomReading().scan, options);
  TempDir dir;
  writeFindingsReport(report, dir.file("report.html"), "");
  const std::string shot = dir.file("page.png");
  const std::string command = "cd '" + dir.path.string() +
                              "' && chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
                              "--user-data-dir=chromium-profile --window-size=900,1600 --screenshot=page.png "
                              "report.html >chromium.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "see " << dir.file("chromium.log");
  const Rgba8Image page = readPng(shot);
  ASSERT_EQ(page.width, 900);
  Image asImage;
  asImage.width = page.width;
  asImage.height = page.height;
  asImage.rgba = page.rgba;
  EXPECT_GT(redPixels(asImage), 200) << "the key images with their rings are on the page";
}

}  // namespace
}  // namespace corridor::reading
