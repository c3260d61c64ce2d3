#pragma once
// The one scene opener for every command and the viewer: a SceneRequest (a scan file or the built-in
// phantom, a path file, a transfer-function file or preset, a camera) becomes one Scene, in stages:
//   1. readScene        the volume (or the phantom) and the path file
//   2. chooseSceneLook  the largest gas region (without a path) and the transfer function, with why
//   3. placeSceneCamera the start camera, with why
//   4. cleanseScene     tagged fluid cleansed (the cleansed volume is rendered from then on), and
//      findScenePath    without a path, the path every flight takes (io/scene/flight_path.h: the
//                       whole colon, rectum to cecum, or an airway's centerline) on that volume
//   5. trimScenePath    the path's ends outside space cells of the transfer function's classification
// openScene runs them all (render, bench, flythrough, report, coverage); the viewer's loader thread
// (ui/scene_loader.h) runs the same functions one by one on the same Scene, classifying for its renderer
// between stages 2 and 3, so its first image appears before the path is found.
//
// The transfer function and the start camera are decided in stages 2 and 3. A later stage refines them
// only where what it learns decides the rule better (the path of stage 4 over the gas region, the trimmed
// path of stage 5 over the untrimmed one), never what the user chose, and says every change of preset
// in Scene::notes, so a reader who saw the first image is told why the colours changed.
#include <atomic>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/lumen/colon_path.h"
#include "io/lumen/electronic_cleansing.h"
#include "io/scene/flight_path.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/scan_start.h"
#include "io/scene/transfer_choice.h"
#include "io/volume_io.h"
#include "renderer/camera.h"
#include "renderer/cell_grid.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

struct SceneRequest {
  std::string volumePath;       // DICOM directory or volume file; empty: the built-in colon phantom
  ColonPhantomOptions phantom;  // with volumePath empty
  std::string seriesUid;        // DICOM: series to load; empty: the largest
  std::string pathFile;         // waypoints, world mm; empty: the phantom's centerline, else found (stage 4)
  std::string tfPath;           // transfer-function file; empty: a preset
  std::string preset;           // "colon" | "bronchus"; empty (and no tfPath): the airway rule
  std::optional<CameraPose> startPose;  // the user's camera; none: chosen by the start rule
  std::optional<glm::dvec3> up;         // the user's up for a start on the path; none: defaultUpForPath
  Lens lens;                            // projection and field of view of the start camera
  bool cleansing = true;                // stage 4: cleanse tagged fluid when it is detected
  bool findPath = true;                 // stage 4: a scene without a path gets the path every flight takes
  double wallClearanceMm = kFlightWallClearanceMm;  // stage 4: the found path's ends keep this from the wall
};

// The scene, as far as the stages have got. Each field names the stage that fills it.
struct Scene {
  // 1. read
  // The volume to render: the scan as read (or the phantom), its cleansed copy after stage 4 when
  // tagged fluid was found (the viewer's U swaps the two). Null before stage 1.
  std::shared_ptr<const Volume> volume;
  std::vector<glm::dvec3> path;   // world mm: the phantom's centerline, a path file's, or stage 4's
  std::vector<PathGap> pathGaps;  // arc ranges of `path` the flight jumps (stage 4's whole-colon path)
  bool wholeColonPath = false;    // `path` is the whole-colon path, rectum to cecum: forward is antegrade
  std::vector<Polyp> polyps;      // the phantom's (its truth), none for a scan
  bool phantom = false;           // the built-in phantom, not a file
  std::string name;               // the file, or "phantom colon WxHxD"
  std::string seriesUid;          // DICOM: the series loaded; empty otherwise
  // The reader's report (io/volume_io.h): format, notes, the patient frame the slices and their letters
  // follow, patient position, modality, study and series. LPS with an empty format for the phantom.
  LoadReport report;
  double readS = 0;  // wall-clock seconds spent reading (and making the phantom)
  // 2. look
  ScanStart gas;              // the largest gas region, looked for only when there is no path
  TransferFunction tf;        // the scene's own (file or preset)
  std::string tfNote;         // why this transfer function, one line (TransferChoice::reason)
  std::string preset;         // "colon" | "bronchus"; empty when the function comes from a file
  bool tfUserChosen = false;  // --tf or --preset: no later stage changes it
  // 3. camera
  Camera startCamera;       // pose and lens to open with
  std::string startReason;  // which start rule gave it, one line
  // 4. cleansing: with tagged fluid, the scan as read (`volume` is then the cleansed copy), the cleansed
  // copy and its CleansedVoxel mask; all null otherwise.
  std::shared_ptr<const Volume> unsubtracted;
  std::shared_ptr<const Volume> cleansed;
  std::shared_ptr<const std::vector<uint8_t>> cleansedMask;
  CleansingReport cleansing;  // detected = false and reason when none (or cleansing off or failed)
  double cleansingS = 0;
  // 4. path: how the path was found (rule, landmarks, segments; trimmed by stage 5 with the path), or
  // none (the phantom's own, a path file, or no path found: pathError says why).
  std::optional<FlightPath> flight;
  std::string pathError;  // the path search's error; empty when it found one or did not run
  double pathS = 0;
  // 5. trim: mm dropped from the path's ends.
  double trimmedMm = 0;
  // What a later stage refined and the reader should be told (a preset change), one line each.
  std::vector<std::string> notes;
};

// Progress (0..1 within the stage, may be empty) and cancellation (polled; SearchCancelled is thrown
// when it turns true) of stage 4.
struct StageControl {
  std::function<void(double fraction)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

// 1. Reads the volume (or makes the phantom) and the path file. progress gets 0..1 while a file is read
// (may be empty). Throws std::runtime_error on a bad file, naming it, as io's loaders do; a path file
// none of whose waypoints lies in the volume is refused the same way.
Scene readScene(const SceneRequest& request, const LoadProgress& progress = {});
// 2. Without a path, the largest gas region (findScanStart); then chooseTransferFunction on what is
// known (the path, else the gas region). Throws std::runtime_error when the --tf file cannot be read.
void chooseSceneLook(Scene& scene, const SceneRequest& request);
// 3. The start rule: the user's pose; else the start of the path (startPoseOnPath: the flight's first
// pose); else the centre of the largest gas region looking along its longest line of sight; else the
// volume's centre looking along +y. Always seen through `request.lens`.
void placeSceneCamera(Scene& scene, const SceneRequest& request);
// 4. With request.cleansing, cleanseTaggedFluid on the scan: with tagging, `volume` becomes the cleansed
// copy (unsubtracted, cleansed, cleansedMask set). Invalid cleansing options leave the scan as read,
// with the reason in `cleansing`.
void cleanseScene(Scene& scene, const SceneRequest& request, const StageControl& control = {});
// 4. Without a path and with request.findPath, findFlightPath on `volume` (the cleansed lumen when
// there is one); a search that finds none leaves the path empty with pathError set. With a path found,
// the transfer function (unless the user chose it) is decided again on it, a change of preset said in
// notes, and the start camera (unless the user gave it) moves to the path's start.
void findScenePath(Scene& scene, const SceneRequest& request, const StageControl& control = {});
// 5. The path (found, a file's or the phantom's) loses its leading and trailing points outside space
// cells of `cells`, the classification of `volume` for `tf` (trimToSpaceCells), so a flight neither
// starts nor ends inside the wall; a start camera on the path moves with it (the rule decided again,
// a change of preset said in notes).
void trimScenePath(Scene& scene, const SceneRequest& request, const CellGrid& cells);

// The classification stage 5 needs, as the renderer makes it for `tf` at its default step.
CellGrid classifyForTrim(std::shared_ptr<const Volume> volume, const TransferFunction& tf, int threads = 0);

// Who watches openScene: the reading's progress (0..1 while a file is read) and the start of each
// later stage ("look", "camera", "cleansing", "path", "trim") with the scene so far. Either may be empty.
struct SceneProgress {
  LoadProgress reading;
  std::function<void(const char* stage, const Scene& scene)> begins;
};

// Every stage in order, stage 5 on classifyForTrim of the rendered volume when there is a path. Throws
// as the stages do, and std::runtime_error with pathError when request.findPath found no path.
Scene openScene(const SceneRequest& request, const SceneProgress& progress = {});

}  // namespace corridor
