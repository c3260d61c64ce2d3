#pragma once
// The findings report a radiologist signs: each finding on the whole-colon path (segment, distance
// from the rectum), its size, morphology and C-RADS category, two key images (the 3-D view from the
// finding's camera and an axial slice through it, each with the finding marked), the study's identity
// and categories, and the bookmarks. `corridor findings` and the viewer's Export both call
// buildFindingsReport and writeFindingsReport, so they write the same report.
// docs/reading/findings_report.md describes the files and the rules.
//
// Files: the HTML page (self-contained: inline CSS, a print style for A4), its images beside it as
// <html stem>-finding-<id>-3d.png and -2d.png, and optionally the JSON (format
// "corridor-findings-report", version 1) whose image paths are absolute.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/lumen/colon_path.h"
#include "io/lumen/colon_segments.h"
#include "io/volume_io.h"
#include "renderer/image.h"
#include "renderer/render_settings.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"
#include "ui/reading/reading_session.h"

namespace corridor::reading {

// The scan the session was read on, as opened again for the report.
struct ReportScan {
  std::shared_ptr<const Volume> volume;  // as rendered (the cleansed scan when it has tagging)
  TransferFunction transfer = TransferFunction::colonoscopyPreset();
  std::optional<ColonPath> colon;  // the whole-colon path; none: segments and distances are not known
  std::string colonNote;           // why there is none (one line)
  PatientFrame frame = PatientFrame::LPS;
  std::string patientPosition = "unknown";
  std::string name;       // the scan's path, or "built-in phantom"
  std::string seriesUid;  // DICOM
  StudyReport identity;   // modality, study and series fields from the reader (its categories unused)
};

struct ReportOptions {
  int imageSize = 384;       // each key image is imageSize x imageSize pixels
  double sliceFieldMm = 80;  // the 2-D image shows this many mm around the finding
  int threads = 0;           // render threads, 0: all
  RenderMode mode = RenderMode::Exact;
};

// One finding as reported: the session's finding with segment and distance from the path.
struct ReportedFinding {
  Finding finding;  // segment and distanceFromRectumMm recomputed (kept from the session without a path)
  double offPathMm = -1;       // distance of the finding from the path; -1 without a path
  std::string category;        // C-RADS, the reader's or suggested from its size; "" not categorised
  std::string categorySource;  // "reader", "size" or ""
  Image view3d, slice2d;       // the key images, finding marked
  bool inView = false;         // the finding projects into its 3-D view
};

struct FindingsReport {
  ReadingSession session;
  std::string scanName, seriesUid, patientFrame, patientPosition;
  StudyReport study;                   // identity from the scan, categories from the session
  std::string colonic, colonicSource;  // C-RADS colonic: the reader's ("reader") or suggested ("findings")
  std::optional<ColonPath> colon;
  std::string colonNote;
  glm::ivec3 dims{0};
  glm::dvec3 spacingMm{0.0};
  double sliceFieldMm = 80;  // ReportOptions::sliceFieldMm the 2-D images were made with
  std::vector<ReportedFinding> findings;
};

// Locates every finding on the path and renders its key images. Throws std::runtime_error when
// the scan has no volume.
FindingsReport buildFindingsReport(const ReadingSession& session, const ReportScan& scan,
                                   const ReportOptions& options = {});

// The image files of a finding beside htmlPath: "<dir>/<stem>-finding-<id>-3d.png" and "-2d.png".
std::string findingImagePath(const std::string& htmlPath, int findingId, const char* kind);
std::string findingsReportJson(const FindingsReport& report, const std::string& htmlPath);
std::string findingsReportHtml(const FindingsReport& report, const std::string& htmlPath);
// Writes the images, the JSON (when jsonPath is not empty) and then the HTML, each through
// io/durable_file.h. On a failed write it throws WriteError "PATH: reason" and removes the files of
// this report it had written already, so no half report is left (a file it replaced is gone).
void writeFindingsReport(const FindingsReport& report, const std::string& htmlPath,
                         const std::string& jsonPath);

// The scan as opened, for the report: the whole-colon path found on `volume` in the patient frame of
// its reader's `report` (none, with colonNote saying why, when no gas segment looks like colon), and
// the identity fields of `report`. Takes seconds (the path search).
ReportScan reportScanOf(std::shared_ptr<const Volume> volume, const TransferFunction& transfer,
                        const LoadReport& report, const std::string& name);
// buildFindingsReport, then writeFindingsReport: what `corridor findings` and the viewer's Export do.
FindingsReport writeReportOfSession(const ReadingSession& session, const ReportScan& scan,
                                    const std::string& htmlPath, const std::string& jsonPath,
                                    const ReportOptions& options = {});

// C-RADS category meanings, one line each: "C2: intermediate polyp or indeterminate finding", ...
std::string categoryMeaning(const std::string& category);

// The older table exports (Markdown or CSV by extension), without images of the slices.
using FindingScreenshot = std::function<std::string(const Finding& finding)>;
std::string findingsMarkdown(const ReadingSession& session, const FindingScreenshot& screenshot = {});
// Header: id,x_mm,y_mm,z_mm,voxel_i,voxel_j,voxel_k,size_mm,note,screenshot; notes quoted as CSV needs.
std::string findingsCsv(const ReadingSession& session, const FindingScreenshot& screenshot = {});
// By extension: .md or .csv. Throws std::runtime_error "report 'PATH': ..." for another extension or
// a write failure.
void exportFindingsReport(const std::string& path, const ReadingSession& session,
                          const FindingScreenshot& screenshot = {});

}  // namespace corridor::reading
