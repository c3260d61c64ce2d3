#pragma once
// What a reading keeps: findings, bookmarks, wall coverage, the camera, the transfer function and the
// view settings, for one scan. Plain data the viewer edits and session_file.h saves as JSON.
#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/transfer_function.h"
#include "ui/reading/slice_view.h"

namespace corridor::reading {

// The shape of a colonic lesion as a colonography report names it (C-RADS): sessile (broad-based),
// pedunculated (on a stalk), flat (height under about 3 mm), mass (a lesion of 3 cm or more, likely
// malignant). Unspecified until the reader says.
enum class Morphology { Unspecified, Sessile, Pedunculated, Flat, Mass };
const char* morphologyName(
    Morphology morphology);  // "unspecified", "sessile", "pedunculated", "flat", "mass"
std::optional<Morphology> morphologyFromName(const std::string& name);

// C-RADS categories as text: colonic "C0".."C4", extracolonic "E0".."E4"; "" not assessed.
bool isColonicCategory(const std::string& text);       // "C0".."C4"
bool isExtracolonicCategory(const std::string& text);  // "E0".."E4"

// A finding: a lesion the reader marked at a picked point.
struct Finding {
  int id = 0;                  // 1, 2, ... in the order marked; stable across save and load
  glm::dvec3 positionMm{0.0};  // world mm (the volume's frame)
  glm::ivec3 voxel{0};         // nearest voxel index of positionMm
  double sizeMm = 0;           // the 3-D measure: two points picked on the wall, mm; 0: not measured
  std::string note;
  Camera camera;  // the view that showed it: flying back restores this camera
  // Version 4:
  Morphology morphology = Morphology::Unspecified;
  double diameter2dMm = 0;  // largest 2-D diameter, the slice caliper, mm; 0: not measured
  // Where it lies on the whole-colon path (io/lumen/colon_segments.h), as last computed; "" and -1
  // when not known. The report computes them again from the scan.
  std::string segment;
  double distanceFromRectumMm = -1;
  std::string cRads;  // the reader's C-RADS category for this lesion ("C1".."C4"); "": from its size
  // The report's size: the largest 2-D diameter when measured, else the 3-D measure (0: neither).
  double reportedSizeMm() const { return diameter2dMm > 0 ? diameter2dMm : sizeMm; }
  bool operator==(const Finding&) const = default;
};

// A camera pose worth coming back to, without a lesion.
struct Bookmark {
  std::string name;
  Camera camera;
  bool operator==(const Bookmark&) const = default;
};

// Seen wall cells (coverage.h) as runs of cell indices over a cell grid of cellDims, so a session
// stays small and refuses to apply to another grid.
struct CoverageRecord {
  glm::ivec3 cellDims{0};
  std::vector<std::pair<uint64_t, uint64_t>> seenRuns;  // [first cell index, count], increasing
  bool operator==(const CoverageRecord&) const = default;
};

// The transfer function by the viewer's choice ("scene": the scan's own, from --tf or the automatic
// preset; "colon"; "bronchus") with the ramp shift of the panel. The scene's control points are kept
// too and restored as the scene's function, so a reading made with a --tf file looks the same when
// the session is opened without it.
struct TransferSetting {
  std::string name = "colon";
  std::string file;  // the --tf file the scene's function was read from; empty: a built-in preset
  double shiftHu = 0;
  std::vector<ControlPoint> points;
  bool operator==(const TransferSetting&) const = default;
};

struct ViewSettings {
  std::string renderMode = "auto";  // auto | preview | exact | basic
  bool shading = true;
  double renderScale = 0.5;  // the viewer's default
  WindowLevel window{2000, -600};
  std::string windowPreset = "colon";  // or "custom" after dragging
  bool showSlices = true;
  bool showCoverageTint = false;
  bool showPanel = true;
  double autopilotSpeedMmPerS = 15.0;  // AutopilotSettings::speedMmPerS
  // Flip and rotation of the axial, coronal and sagittal views ("slice_displays", optional in a file).
  std::array<SliceDisplay, 3> sliceDisplays{};
  // Where the slices are ("slices", optional in a file): the point they pass through (the last pick;
  // none: through the camera), the planes each view (axial, coronal, sagittal, oblique) is scrolled
  // from it, and whether the oblique fourth view is shown.
  std::optional<glm::dvec3> sliceCentreMm;
  std::array<int, 4> sliceOffsets{};
  bool showOblique = false;
  bool operator==(const ViewSettings&) const = default;
};

// The gas segment being flown (corridor segments, or seeded by a click on a slice): a voxel inside
// it; restoring finds its region and centerline again. Empty: the scan's own centerline.
struct SegmentChoice {
  bool chosen = false;
  glm::ivec3 voxel{0};
  bool operator==(const SegmentChoice&) const = default;
};

// Which scan a session belongs to: recorded when saved, compared when opened (another scan's
// findings would land on the wrong anatomy). voxelHash: FNV-1a 64 over dims, spacing, origin and
// 65536 voxels sampled evenly (scanIdentityOf), as 16 hex digits. Empty (dims 0): not recorded
// (sessions of version 1 and 2), nothing to compare.
struct ScanIdentity {
  glm::ivec3 dims{0};
  glm::dvec3 spacingMm{0.0}, originMm{0.0};
  std::string voxelHash;
  bool known() const { return dims.x > 0 && dims.y > 0 && dims.z > 0; }
  bool operator==(const ScanIdentity&) const = default;
};

// What the report says about the whole study: the reader's C-RADS categories and the identity of
// the scan as its reader gave it (LoadReport; DICOM fields are empty for other formats).
struct StudyReport {
  std::string colonic;       // "C0".."C4"; "": suggested from the findings (suggestedColonicCategory)
  std::string extracolonic;  // "E0".."E4"; "": not assessed
  std::string modality, studyUid, studyDate, studyDescription, seriesNumber, seriesDescription;
  bool operator==(const StudyReport&) const = default;
};

// C-RADS from sizes, when the reader gave no category: a mass C4; a polyp of 10 mm or more, or three
// or more of 6-9 mm, C3; one or two of 6-9 mm C2; otherwise (none, or all under 6 mm) C1. A finding
// with no size counts only by its morphology. The reader's category always wins.
std::string suggestedCategory(const Finding& finding);  // "" for an unmeasured non-mass
std::string suggestedColonicCategory(const std::vector<Finding>& findings);

struct ReadingSession {
  // Version 2 added transfer_function.file, view.show_panel, view.autopilot_speed_mm_s and segment;
  // version 3 added scan.identity and measurement; version 4 the findings' morphology, 2-D diameter,
  // segment, distance and category, and study. Versions 1 to 3 are still read (those fields take
  // their defaults).
  static constexpr int kVersion = 4;
  static constexpr int kOldestReadableVersion = 1;
  std::string scanPath;  // file or DICOM directory as given; empty for the built-in phantom
  std::string seriesUid;
  ScanIdentity identity;
  // The scan's patient frame ("LPS", "RAS") and position (e.g. "HFS", "unknown") from its reader
  // (LoadReport): what the findings' world mm mean. Empty in sessions written before them.
  std::string patientFrame, patientPosition;
  std::vector<Finding> findings;
  std::vector<Bookmark> bookmarks;
  CoverageRecord coverage;
  Camera camera;
  TransferSetting transfer;
  ViewSettings view;
  SegmentChoice segment;
  std::vector<glm::dvec3> measurement;  // the points of the measurement in progress (0 to 2), world mm
  StudyReport study;                    // version 4
  bool operator==(const ReadingSession&) const = default;

  // Adds a finding with the next id (one above the largest so far) and returns it.
  Finding& addFinding(Finding finding);
};

}  // namespace corridor::reading
