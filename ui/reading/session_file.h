#pragma once
// Reading sessions as JSON files (nlohmann-json): a versioned format, written atomically (a
// temporary file renamed over the old one) and refused whole when not understood.
//
// Format (version 2): {"format": "corridor-reading-session", "version": 2, "scan": {"path", "series_uid"},
// "camera": CAMERA, "findings": [{"id", "position_mm": [x,y,z], "voxel": [i,j,k], "size_mm", "note",
// "camera"}], "bookmarks": [{"name", "camera"}], "coverage": {"cell_dims": [i,j,k], "seen_runs":
// [[first, count], ...]}, "transfer_function": {"name", "file", "shift_hu", "points": [[hu, opacity, r, g,
// b]]}, "view": {"render_mode", "shading", "render_scale", "window_width", "window_level", "window_preset",
// "show_slices", "show_coverage_tint", "show_panel", "autopilot_speed_mm_s"}, "segment": null | {"voxel":
// [i,j,k]}}; version 1 lacks transfer_function.file, view.show_panel, view.autopilot_speed_mm_s and
// segment (read as their defaults); version 3 adds scan.identity and "measurement"; version 4 adds to
// each finding "morphology" (unspecified|sessile|pedunculated|flat|mass), "diameter_2d_mm", "segment"
// ("" or a colon segment name), "distance_from_rectum_mm" (null or mm), "c_rads" ("" or C1..C4), and
// "study": {"c_rads" ("" or C0..C4), "e_rads" ("" or E0..E4), "modality", "study_uid", "study_date",
// "study_description", "series_number", "series_description"}; CAMERA = {"position", "forward", "up": [x,y,z]
// world mm, "projection": "perspective" | "parallel", "fov_deg", "view_width_mm"}.
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/durable_file.h"
#include "renderer/volume.h"
#include "ui/reading/reading_session.h"

namespace corridor::reading {

// What a session file may hold; a file beyond them is refused, not truncated.
struct SessionLimits {
  static constexpr size_t kMaxFileBytes = size_t(16) << 20;  // like event scripts and path files
  static constexpr size_t kMaxFindings = 10000, kMaxBookmarks = 10000, kMaxTransferPoints = 1024;
  static constexpr size_t kMaxTextChars = 4096;  // a note or a bookmark name
  static constexpr int kMaxNesting = 8;          // JSON depth (the format needs 5)
  static constexpr double kMaxCoordinateMm = 1e6;
  static constexpr int kMaxSliceOffset = 100000;  // planes a slice view is scrolled from its centre
};

std::string sessionToJson(const ReadingSession& session);
// Throws std::runtime_error with a one-line reason: malformed or truncated JSON, another format or
// version, a missing or mistyped field, a non-finite or out-of-range number, more than the limits.
ReadingSession sessionFromJson(const std::string& text);

// Written through io/durable_file.h (temporary file, fsync, rename; a symlinked session is written
// through to its target, a read-only one refused). expected: the stamp of the file as it was read;
// when the file changed on disk since, throws ChangedOnDiskError and writes nothing. Throws
// WriteError "PATH: reason" when it cannot write. Returns the stamp of the file written.
FileStamp saveSession(const std::string& path, const ReadingSession& session,
                      std::optional<FileStamp> expected = std::nullopt);
// Replaces `into` with the session in `path` only when the whole file is understood; otherwise
// throws std::runtime_error "session file 'PATH': <reason>" (one line) and `into` is unchanged.
// Regular files only (a directory, FIFO or device is refused without blocking), at most
// SessionLimits::kMaxFileBytes. stamp: what the file looked like when read.
void loadSession(const std::string& path, ReadingSession& into, FileStamp* stamp = nullptr);

// The identity of a loaded scan (ScanIdentity): dims, spacing, origin and a sampled voxel hash,
// a few ms even for a full CT.
ScanIdentity scanIdentityOf(const Volume& volume);
// Empty when `recorded` is unknown or names the same scan; otherwise one line saying how they
// differ, e.g. "recorded for a scan of 512x512x300 voxels, this one has 250x150x200".
std::string scanMismatch(const ScanIdentity& recorded, const ScanIdentity& current);
// Drops findings whose position or voxel is outside `volume` (and the measurement's points and a
// segment seed outside it); returns one note per kind dropped ("dropped 2 findings outside the
// scan: 3, 7"), empty when everything fits.
std::vector<std::string> dropOutsideVolume(ReadingSession& session, const Volume& volume);

// Where autosaves go: $XDG_STATE_HOME/corridor/ (an absolute XDG_STATE_HOME), else
// ~/.local/state/corridor/, with a trailing '/': ReadingOptions names the file for the scan inside it.
std::string defaultAutosaveDir();
// "<scan file stem>-<16 hex of the identity>.autosave.json", the stem cut to safe characters;
// "phantom" for an empty scan name.
std::string autosaveFileName(const std::string& scanName, const ScanIdentity& identity);

// Writes the autosave off the UI thread: request() hands over the newest session and returns at
// once; a worker writes it (only when it differs from the last written), requests arriving while it
// writes are coalesced into one. flush() waits until the newest request is on disk and returns the
// error of the last write ("" when it succeeded). The directory is created (0700) when missing.
class Autosaver {
 public:
  explicit Autosaver(std::string path);
  ~Autosaver();  // flushes
  Autosaver(const Autosaver&) = delete;
  Autosaver& operator=(const Autosaver&) = delete;
  const std::string& path() const { return path_; }
  void request(const ReadingSession& session);
  std::string flush();
  std::string lastError() const;
  // Synchronous: writes now when the session differs from the last written; returns true when it
  // wrote. Throws as saveSession does.
  bool save(const ReadingSession& session);

 private:
  void run();
  std::string path_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::optional<ReadingSession> pending_;
  ReadingSession last_;
  bool written_ = false, writing_ = false, stop_ = false;
  std::string error_;
  std::thread worker_;
};

}  // namespace corridor::reading
